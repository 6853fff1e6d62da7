#include "commands.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include "certnav/lib/input_error.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>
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

}  // namespace certnav::cli
