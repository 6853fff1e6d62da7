#include "commands.hpp"

#include <cstdlib>
#include <iostream>

namespace certnav::cli {
namespace {
bool g_quiet = false;
}

std::string scenes_dir() {
  if (const char* env = std::getenv("CERTNAV_SCENES"); env != nullptr && *env != '\0') return env;
  return CERTNAV_DEFAULT_SCENES_DIR;
}

void progress(const std::string& line) {
  if (!g_quiet) std::cerr << "certnav: " << line << std::endl;
}

void set_quiet(bool quiet) { g_quiet = quiet; }

}  // namespace certnav::cli
