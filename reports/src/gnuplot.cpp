#include "gnuplot.hpp"

#include <fmt/format.h>

#include <cmath>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

extern char** environ;

namespace certnav {
namespace fs = std::filesystem;

namespace {
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<unsigned> counter{0};
    path_ = fs::temp_directory_path() / fmt::format("certnav-plot-{}-{}", getpid(), counter++);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};
}  // namespace

std::string gnuplot_svg(const PlotSpec& spec) {
  const ScratchDir dir;
  std::string script =
      fmt::format("set terminal svg size {},{} dynamic enhanced font 'sans,11' background rgb 'white'\n", spec.width_px,
                  spec.height_px);
  script += fmt::format("set output {}\n", quoted((dir.path() / "plot.svg").string()));
  script += fmt::format(
      "set title {} noenhanced\nset xlabel {} noenhanced\nset ylabel {} noenhanced\nset grid\nset key outside right "
      "top noenhanced\n",
      quoted(spec.title), quoted(spec.x_label), quoted(spec.y_label));
  if (spec.log_x) script += "set logscale x\nset format x '10^{%L}'\n";
  if (spec.log_y) script += "set logscale y\nset format y '10^{%L}'\n";
  script += spec.extra + "\n";
  std::string plot;
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    const fs::path data = dir.path() / fmt::format("series-{}.dat", k);
    std::ofstream out(data);
    // (a point with y = NaN ends a line: gnuplot breaks lines at a blank line)
    for (const auto& [x, y] : s.points)
      out << (std::isnan(y) ? std::string("\n") : fmt::format("{:.17g} {:.17g}\n", x, y));
    if (s.points.empty()) out << "NaN NaN\n";
    plot += fmt::format("{}{} using 1:2 with {} title {}", plot.empty() ? "plot " : ", ", quoted(data.string()),
                        s.style, quoted(s.title));
  }
  if (plot.empty()) plot = "plot NaN notitle";
  script += plot + "\n";
  const fs::path script_file = dir.path() / "plot.gp";
  std::ofstream(script_file) << script;
  const fs::path log = dir.path() / "gnuplot.log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string program = "gnuplot", argument = script_file.string();
  char* argv[] = {program.data(), argument.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw std::runtime_error("cannot run gnuplot (install Debian's gnuplot-nox: bash scripts/install-deps.sh)");
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream svg(dir.path() / "plot.svg");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !svg) {
    std::ifstream err(log);
    throw std::runtime_error("gnuplot failed: " +
                             std::string(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>()));
  }
  return {std::istreambuf_iterator<char>(svg), std::istreambuf_iterator<char>()};
}

}  // namespace certnav
