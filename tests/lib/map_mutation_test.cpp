// Seeded mutations of valid PGM/PNG maps and YAML headers: loading either succeeds or throws an
// InputError — never a crash, a hang or another exception (fuzzing proper: tests/fuzz).
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

#include <fstream>
#include <random>

namespace certnav {
namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Flips bytes, truncates or duplicates a slice, from a seeded generator.
std::string mutate(std::string data, std::mt19937_64& rng) {
  switch (rng() % 3) {
    case 0:
      for (int k = 0; k < 1 + static_cast<int>(rng() % 4); ++k) data[rng() % data.size()] = static_cast<char>(rng());
      break;
    case 1:
      data.resize(rng() % data.size());
      break;
    default: {
      const std::size_t at = rng() % data.size();
      data.insert(at, data.substr(at, rng() % 64));
    }
  }
  return data.empty() ? std::string("P") : data;
}

void expect_only_input_errors(const test::TempDir& dir, const std::string& image, const std::string& original) {
  std::mt19937_64 rng(20261212);
  const auto yaml = dir.write("m.yaml", test::map_yaml(image, 0.05));
  int accepted = 0;
  for (int round = 0; round < 300; ++round) {
    dir.write(image, mutate(original, rng));
    try {
      const OccupancyMap map = load_ros_map(yaml.string());
      EXPECT_EQ(map.cells.size(), static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height));
      ++accepted;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(image), std::string::npos) << e.what();
    }
  }
  ::testing::Test::RecordProperty("accepted", accepted);
  EXPECT_LT(accepted, 300);  // the mutations must reach the error paths
}

TEST(MapMutation, PgmLoadsOrFailsCleanly) {
  test::TempDir dir;
  std::vector<std::string> rows(30, std::string(40, '.'));
  rows[3] = std::string(40, '#');
  rows[17][9] = '?';
  expect_only_input_errors(dir, "m.pgm", test::pgm_from_rows(rows));
}

TEST(MapMutation, PngLoadsOrFailsCleanly) {
  test::TempDir dir;
  std::vector<unsigned char> pixels(40 * 30);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = (i % 7 == 0) ? 0 : 254;
  const auto png = dir / "source.png";
  ASSERT_NE(stbi_write_png(png.c_str(), 40, 30, 1, pixels.data(), 40), 0);
  expect_only_input_errors(dir, "m.png", read_file(png));
}

TEST(MapMutation, YamlHeaderLoadsOrFailsCleanly) {
  test::TempDir dir;
  dir.write("m.pgm", test::pgm_from_rows({"#####", "#...#", "#####"}));
  const std::string original = test::map_yaml("m.pgm", 0.05) + "mode: trinary\n";
  std::mt19937_64 rng(7);
  for (int round = 0; round < 300; ++round) {
    const auto yaml = dir.write("m.yaml", mutate(original, rng));
    try {
      load_ros_map(yaml.string());
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m."), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace certnav
