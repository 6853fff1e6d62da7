#include "commands.hpp"
#include "warnings.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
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

std::vector<std::string> bundled_scene_names() {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(scenes_dir(), error)) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path scene_argument(const std::string& argument) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path given(argument);
  if (!argument.empty() && fs::exists(given, error)) return fs::absolute(given).lexically_normal();
  // Not a file here: a bundled scene by its name, or by the path it has in the source tree
  // ("scenes/scene1.json" typed outside the checkout, as the README's examples are written).
  const std::string name = given.extension() == ".json" ? given.stem().string() : given.filename().string();
  const fs::path bundled = fs::path(scenes_dir()) / (name + ".json");
  if (!name.empty() && fs::is_regular_file(bundled, error)) {
    if (given.has_parent_path() || given.extension() == ".json") {
      progress(fmt::format("{}: no such file; using the bundled scene '{}' ({})", argument, name, bundled.string()));
    }
    return fs::absolute(bundled).lexically_normal();
  }
  std::string names;
  for (const std::string& n : bundled_scene_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError(argument, "(file)", fmt::format("a scene .json file or a bundled scene's name ({})", names),
                   "no such file");
}

bool is_map_yaml(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

std::string scene_argument_as_given(const std::string& argument) {
  std::error_code error;
  if (!argument.empty() && std::filesystem::exists(argument, error)) return argument;
  return scene_argument(argument).string();
}

void progress(const std::string& line) {
  if (!g_quiet) std::cerr << "certnav: " << line << std::endl;
}

void set_quiet(bool quiet) { g_quiet = quiet; }

void print_scene_warnings(const Scene& scene) {
  if (scene.map) {
    // (the header alone: importing the map's free space would need the robots' starts as its seeds)
    for (const std::string& warning : read_ros_map_header(scene.map->yaml_path).warnings) print_warning(warning);
    return;
  }
  Scene walls_only = scene;
  walls_only.robots.clear();
  (void)build_world(walls_only, {}, print_warning);
}

std::string read_text_file(const std::string& path) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(path, "(file)", "a readable file", "it " + cannot_be_opened(error));
  }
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
