// Fuzz target: the ROS map importer (map_server YAML + PGM or PNG image). The input is the YAML text,
// a NUL byte, then the image bytes; both go to files in a private scratch folder (the importer reads
// files), the image under the name "img" that the seed corpus's YAML refers to. An accepted map goes on
// as a bare map does in `certnav approx`: its cell checked against the default ε, its free region and
// boundary extracted (the cover itself, exact and slow, is left to the tests).
#include "fuzz_target.hpp"

#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/map_obstacles.hpp"
#include "certnav/lib/map_ranges.hpp"
#include "certnav/lib/occupancy_map.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace {
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("certnav-fuzz-map-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}
}  // namespace

std::size_t g_accepted_inputs = 0;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* begin = reinterpret_cast<const char*>(data);
  const auto* split = std::find(begin, begin + size, '\0');
  {
    std::ofstream(scratch() / "map.yaml", std::ios::binary).write(begin, split - begin);
    std::ofstream image(scratch() / "img", std::ios::binary);
    if (split != begin + size) image.write(split + 1, begin + size - split - 1);
  }
  try {
    // Small limits: the fuzzer must not spend its time (or memory) on legitimately huge images.
    const certnav::OccupancyMap map = certnav::load_ros_map((scratch() / "map.yaml").string(), {512, 65536});
    ++g_accepted_inputs;  // (the importer's verdict: a map too small for a window is still a map)
    certnav::check_map_cell_for_cover(map.header, certnav::DiscCoverOptions{}.epsilon_m);
    (void)certnav::extract_map_obstacles(map, std::nullopt, {}, "fuzz.json");
  } catch (const certnav::InputError&) {
  }
  return 0;
}
