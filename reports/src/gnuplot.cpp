#include "gnuplot.hpp"

#include <fmt/format.h>

#include <cmath>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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

namespace {

// One plot's commands: its labels, scales and extra commands, then `plot` of its series, whose data go
// to DIR/series-P-K.dat.
std::string plot_commands(const PlotSpec& spec, const fs::path& dir, std::size_t panel) {
  std::string script = fmt::format(
      "set title {} noenhanced\nset xlabel {} noenhanced\nset ylabel {} noenhanced\nset grid\nset key outside right "
      "top noenhanced\n",
      quoted(spec.title), quoted(spec.x_label), quoted(spec.y_label));
  if (spec.log_x) script += "set logscale x\nset format x '10^{%L}'\n";
  if (spec.log_y) script += "set logscale y\nset format y '10^{%L}'\n";
  script += spec.extra + "\n";
  std::string plot;
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    const fs::path data = dir / fmt::format("series-{}-{}.dat", panel, k);
    std::ofstream out(data);
    // (a point with y = NaN ends a line: gnuplot breaks lines at a blank line)
    for (const auto& [x, y] : s.points)
      out << (std::isnan(y) ? std::string("\n") : fmt::format("{:.17g} {:.17g}\n", x, y));
    for (const std::vector<double>& row : s.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) out << fmt::format("{}{:.17g}", c == 0 ? "" : " ", row[c]);
      out << '\n';
    }
    if (s.points.empty() && s.rows.empty()) out << "NaN NaN\n";
    plot += fmt::format("{}{} using {} with {} {}", plot.empty() ? "plot " : ", ", quoted(data.string()), s.columns,
                        s.style, s.title.empty() ? std::string("notitle") : "title " + quoted(s.title));
  }
  if (plot.empty()) plot = "plot NaN notitle";
  return script + plot + "\n";
}

// Runs gnuplot on `script` (which writes DIR/plot.svg) and returns the SVG.
std::string run_gnuplot(const std::string& script, const fs::path& dir) {
  const fs::path script_file = dir / "plot.gp";
  std::ofstream(script_file) << script;
  const fs::path log = dir / "gnuplot.log";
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
  std::ifstream svg(dir / "plot.svg");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !svg) {
    std::ifstream err(log);
    throw std::runtime_error("gnuplot failed: " +
                             std::string(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>()));
  }
  return {std::istreambuf_iterator<char>(svg), std::istreambuf_iterator<char>()};
}

std::string terminal(int width_px, int height_px, const fs::path& dir) {
  return fmt::format("set terminal svg size {},{} dynamic enhanced font 'sans,11' background rgb 'white'\n", width_px,
                     height_px) +
         fmt::format("set output {}\n", quoted((dir / "plot.svg").string()));
}

}  // namespace

std::string gnuplot_svg(const PlotSpec& spec) {
  const ScratchDir dir;
  return run_gnuplot(terminal(spec.width_px, spec.height_px, dir.path()) + plot_commands(spec, dir.path(), 0),
                     dir.path());
}

std::string gnuplot_panels_svg(const std::string& title, const std::vector<PlotSpec>& panels, std::size_t columns) {
  if (panels.empty()) throw std::logic_error("gnuplot_panels_svg: no panel");
  columns = std::clamp<std::size_t>(columns, 1, panels.size());
  const std::size_t rows = (panels.size() + columns - 1) / columns;
  const int title_px = 30;
  const ScratchDir dir;
  std::string script = terminal(panels.front().width_px * static_cast<int>(columns),
                                panels.front().height_px * static_cast<int>(rows) + title_px, dir.path());
  script += fmt::format("set multiplot layout {},{} title {} noenhanced font ',12'\n", rows, columns, quoted(title));
  for (std::size_t p = 0; p < panels.size(); ++p) {
    // (what one panel set must not reach the next)
    if (p > 0) script += "unset arrow\nunset label\nunset logscale\nset autoscale\nset format\n";
    script += plot_commands(panels[p], dir.path(), p);
  }
  script += "unset multiplot\n";
  return run_gnuplot(script, dir.path());
}

}  // namespace certnav
