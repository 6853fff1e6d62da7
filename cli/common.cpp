#include "commands.hpp"

#include "certnav/lib/input_error.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>

namespace certnav::cli {
namespace {
bool g_quiet = false;
}

std::string scenes_dir() {
  if (const char* env = std::getenv("CERTNAV_SCENES"); env != nullptr && *env != '\0') return env;
  // An installed certnav (cmake --install) has its scenes in PREFIX/share/certnav/scenes beside
  // PREFIX/bin/certnav; a binary in the build tree uses the source tree's.
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = self.parent_path().parent_path() / "share" / "certnav" / "scenes";
    if (std::filesystem::is_directory(installed, error)) return installed.string();
  }
  return CERTNAV_DEFAULT_SCENES_DIR;
}

std::filesystem::path scene_argument(const std::string& argument) {
  namespace fs = std::filesystem;
  const fs::path file = argument.size() > 5 && argument.ends_with(".json")
                            ? fs::path(argument)
                            : fs::path(scenes_dir()) / (argument + ".json");
  return fs::absolute(file).lexically_normal();
}

void progress(const std::string& line) {
  if (!g_quiet) std::cerr << "certnav: " << line << std::endl;
}

void set_quiet(bool quiet) { g_quiet = quiet; }

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "(file)", "a readable file");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void die_with_parent_if_asked() {
  const char* parent = std::getenv(kParentVariable);
  if (parent == nullptr) return;
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  // The parent may have died before the request: then it is no longer our parent.
  if (std::to_string(getppid()) != parent) _exit(128 + SIGKILL);
}

namespace {

CLI::Validator number_check(const std::string& what, bool (*admits)(double)) {
  return CLI::Validator(
      [what, admits](std::string& text) -> std::string {
        std::size_t used = 0;
        double value = 0.0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || used == 0 || !std::isfinite(value) || !admits(value))
          return "expected " + what + ", got " + text;
        return {};
      },
      what);
}

}  // namespace

CLI::Validator positive_number() {
  return number_check("a number > 0", [](double v) { return v > 0.0; });
}
CLI::Validator non_negative_number() {
  return number_check("a number >= 0", [](double v) { return v >= 0.0; });
}
CLI::Validator at_least_one() {
  return number_check("a whole number >= 1", [](double v) { return v >= 1.0 && v == std::floor(v) && v < 1e15; });
}

}  // namespace certnav::cli
