#pragma once
// Shared fixtures: a fresh temporary folder per test, small file writers, tiny PGM maps.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace certnav::test {

/// \brief A whole file as bytes (empty when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// \brief A temporary folder removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("certnav-test-" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  std::filesystem::path write(const std::string& name, std::string_view content) const {
    const auto file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }

 private:
  std::filesystem::path path_;
};

/// \brief A binary PGM (P5) from rows given top row first, one character per cell:
/// '#' occupied (0), '.' free (254), '?' unknown (205).
inline std::string pgm_from_rows(const std::vector<std::string>& rows) {
  std::string out = "P5\n" + std::to_string(rows.front().size()) + " " + std::to_string(rows.size()) + "\n255\n";
  for (const auto& row : rows) {
    for (char c : row) out += static_cast<char>(c == '#' ? 0 : (c == '.' ? 254 : 205));
  }
  return out;
}

/// \brief A ROS map_server YAML for `image` with the given resolution and origin.
inline std::string map_yaml(const std::string& image, double resolution = 1.0, double ox = 0.0, double oy = 0.0) {
  return "image: " + image + "\nresolution: " + std::to_string(resolution) + "\norigin: [" + std::to_string(ox) + ", " +
         std::to_string(oy) + ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

}  // namespace certnav::test
