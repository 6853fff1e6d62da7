#include "commands.hpp"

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

}  // namespace certnav::cli
