#include "certnav/lib/occupancy_map.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <stb/stb_image.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

namespace certnav {
namespace {

std::vector<std::uint8_t> read_bytes(const std::string& path, const std::string& referrer,
                                     const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (referrer.empty()) throw InputError(path, "(file)", "a readable image file", "it cannot be opened");
    throw InputError(referrer, field, "an existing, readable image file", "'" + path + "' cannot be opened");
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void check_size(const std::string& path, long width, long height, const MapLimits& limits) {
  if (width <= 0 || height <= 0) {
    throw InputError(path, "(image header)", "a positive width and height",
                     std::to_string(width) + " x " + std::to_string(height));
  }
  if (width > limits.max_side_px || height > limits.max_side_px || width * height > limits.max_pixels) {
    throw InputError(path, "(image header)",
                     "at most " + std::to_string(limits.max_side_px) + " pixels a side and " +
                         std::to_string(limits.max_pixels) + " pixels in all",
                     std::to_string(width) + " x " + std::to_string(height));
  }
}

// Netpbm greymap (P2 ascii, P5 binary). Written here because stb_image ignores truncation of PNM data.
class PgmParser {
 public:
  PgmParser(const std::vector<std::uint8_t>& bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}

  GreyImage parse(const MapLimits& limits) {
    const bool binary = bytes_[1] == '5';
    pos_ = 2;
    const long width = header_number("width");
    const long height = header_number("height");
    check_size(path_, width, height, limits);
    const long maxval = header_number("maxval");
    if (maxval < 1 || maxval > 65535) {
      throw InputError(path_, "(PGM header) maxval", "an integer in [1, 65535]", std::to_string(maxval));
    }
    GreyImage image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    const auto count = static_cast<std::size_t>(width * height);
    if (binary) {
      ++pos_;  // exactly one whitespace byte separates the header from the raster
      const std::size_t bytes_per_value = maxval < 256 ? 1 : 2;
      const std::size_t need = count * bytes_per_value;
      // Checked before allocating, so a lying header costs nothing.
      if (bytes_.size() < pos_ || bytes_.size() - pos_ < need) {
        throw InputError(path_, "(PGM raster)",
                         std::to_string(need) + " bytes of pixel data for " + std::to_string(width) +
                             " x " + std::to_string(height),
                         std::to_string(bytes_.size() > pos_ ? bytes_.size() - pos_ : 0) +
                             " bytes (truncated file)");
      }
      image.values.resize(count);
      for (std::size_t i = 0; i < count; ++i) {
        const unsigned v = bytes_per_value == 1
                               ? bytes_[pos_ + i]
                               : (static_cast<unsigned>(bytes_[pos_ + 2 * i]) << 8U) | bytes_[pos_ + 2 * i + 1];
        image.values[i] = scale(v, maxval);
      }
    } else {
      if (bytes_.size() - pos_ < count) {  // each ascii value needs at least a digit and a separator
        throw InputError(path_, "(PGM raster)", std::to_string(count) + " ascii pixel values", "fewer bytes (truncated file)");
      }
      image.values.resize(count);
      for (std::size_t i = 0; i < count; ++i) {
        const long v = header_number("pixel " + std::to_string(i));
        if (v > maxval) throw InputError(path_, "(PGM raster) pixel " + std::to_string(i), "a value <= maxval");
        image.values[i] = scale(static_cast<unsigned>(v), maxval);
      }
    }
    return image;
  }

 private:
  static std::uint8_t scale(unsigned v, long maxval) {
    return static_cast<std::uint8_t>(std::lround(255.0 * static_cast<double>(v) / static_cast<double>(maxval)));
  }

  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (std::isspace(bytes_[pos_]) != 0) {
        ++pos_;
      } else {
        break;
      }
    }
  }

  long header_number(const std::string& what) {
    skip_space_and_comments();
    long value = 0;
    std::size_t digits = 0;
    while (pos_ < bytes_.size() && std::isdigit(bytes_[pos_]) != 0) {
      value = value * 10 + (bytes_[pos_] - '0');
      ++pos_;
      if (++digits > 9) throw InputError(path_, "(PGM header) " + what, "a number below 10^9");
    }
    if (digits == 0) throw InputError(path_, "(PGM header) " + what, "a decimal integer", "end of data or junk");
    return value;
  }

  const std::vector<std::uint8_t>& bytes_;
  std::string path_;
  std::size_t pos_ = 0;
};

GreyImage read_png(const std::vector<std::uint8_t>& bytes, const std::string& path, const MapLimits& limits) {
  int width = 0;
  int height = 0;
  int channels = 0;
  const auto size = static_cast<int>(bytes.size());
  if (stbi_info_from_memory(bytes.data(), size, &width, &height, &channels) == 0) {
    throw InputError(path, "(image)", "a PGM or PNG image", stbi_failure_reason());
  }
  check_size(path, width, height, limits);
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load_from_memory(bytes.data(), size, &width, &height, &channels, 0), stbi_image_free);
  if (!pixels) throw InputError(path, "(PNG data)", "a complete, uncorrupted PNG", stbi_failure_reason());
  GreyImage image;
  image.width = width;
  image.height = height;
  const auto count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  image.values.resize(count);
  const auto n = static_cast<std::size_t>(channels);
  const std::size_t colour = (n >= 3) ? 3 : 1;  // average R, G, B; ignore alpha
  for (std::size_t i = 0; i < count; ++i) {
    unsigned sum = 0;
    for (std::size_t c = 0; c < colour; ++c) sum += pixels.get()[i * n + c];
    image.values[i] = static_cast<std::uint8_t>((sum + static_cast<unsigned>(colour) / 2) / colour);
  }
  return image;
}

double yaml_number(const YAML::Node& node, const std::string& file, const std::string& field) {
  try {
    const double x = node.as<double>();
    if (!std::isfinite(x)) throw InputError(file, field, "a finite number", node.as<std::string>());
    return x;
  } catch (const YAML::Exception&) {
    throw InputError(file, field, "a number", YAML::Dump(node));
  }
}

std::string yaml_string(const YAML::Node& node, const std::string& file, const std::string& field, const std::string& expected) {
  try {
    return node.as<std::string>();
  } catch (const YAML::Exception&) {  // a list or a mapping where a scalar belongs
    throw InputError(file, field, expected, YAML::Dump(node));
  }
}

const YAML::Node required(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node node = root[key];
  if (!node) throw InputError(file, key, "a value (the field is missing)");
  return node;
}

}  // namespace

GreyImage read_grey_image(const std::string& path, const MapLimits& limits) {
  const std::vector<std::uint8_t> bytes = read_bytes(path, {}, {});
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    return PgmParser(bytes, path).parse(limits);
  }
  return read_png(bytes, path, limits);
}

double grid_line(double origin, double resolution, long index) {
  return std::fma(static_cast<double>(index), resolution, origin);
}

RosMapHeader read_ros_map_header(const std::string& yaml_path) {
  YAML::Node root;
  std::ifstream in(yaml_path, std::ios::binary);
  if (!in) throw InputError(yaml_path, "(file)", "a readable ROS map YAML file", "it cannot be opened");
  std::error_code ec;
  const auto size = std::filesystem::file_size(yaml_path, ec);
  constexpr std::size_t kMaxYamlBytes = 1UL << 20;  // a map_server header is a few hundred bytes
  if (!ec && size > kMaxYamlBytes) {
    throw InputError(yaml_path, "(size)", "at most " + std::to_string(kMaxYamlBytes) + " bytes", std::to_string(size) + " bytes");
  }
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  check_nesting(text, yaml_path, kMaxYamlBytes, false);  // yaml-cpp recurses once per level too
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path, "(syntax) line " + std::to_string(e.mark.line + 1), "well-formed YAML", e.msg);
  }
  if (!root.IsMap()) throw InputError(yaml_path, "(document)", "a YAML mapping of map_server fields");

  RosMapHeader h;
  h.yaml_file = yaml_path;
  h.image_field = yaml_string(required(root, "image", yaml_path), yaml_path, "image", "a file name");
  const std::filesystem::path image(h.image_field);
  h.image_file = image.is_absolute() ? image.string()
                                     : (std::filesystem::path(yaml_path).parent_path() / image).string();
  h.resolution_m = yaml_number(required(root, "resolution", yaml_path), yaml_path, "resolution");
  if (!(h.resolution_m > 0.0)) throw InputError(yaml_path, "resolution", "a number > 0 (metres per cell)");
  const YAML::Node origin = required(root, "origin", yaml_path);
  if (!origin.IsSequence() || origin.size() != 3) {
    throw InputError(yaml_path, "origin", "a list [x, y, yaw]", YAML::Dump(origin));
  }
  h.origin = {yaml_number(origin[0], yaml_path, "origin[0]"), yaml_number(origin[1], yaml_path, "origin[1]")};
  h.origin_yaw_rad = yaml_number(origin[2], yaml_path, "origin[2]");
  if (root["negate"]) {
    const double negate = yaml_number(root["negate"], yaml_path, "negate");
    if (negate != 0.0 && negate != 1.0) throw InputError(yaml_path, "negate", "0 or 1");
    h.negate = negate == 1.0;
  }
  h.occupied_thresh = yaml_number(required(root, "occupied_thresh", yaml_path), yaml_path, "occupied_thresh");
  h.free_thresh = yaml_number(required(root, "free_thresh", yaml_path), yaml_path, "free_thresh");
  if (h.occupied_thresh < 0.0 || h.occupied_thresh > 1.0) {
    throw InputError(yaml_path, "occupied_thresh", "a number in [0, 1]");
  }
  if (h.free_thresh < 0.0 || h.free_thresh > h.occupied_thresh) {
    throw InputError(yaml_path, "free_thresh", "a number in [0, occupied_thresh]");
  }
  if (root["mode"]) {
    // Fuzzing found a mapping here: as<std::string>() threw YAML's bad conversion past the importer.
    h.mode = yaml_string(root["mode"], yaml_path, "mode", "\"trinary\" or \"scale\"");
    if (h.mode != "trinary" && h.mode != "scale") {
      throw InputError(yaml_path, "mode", "\"trinary\" or \"scale\" (\"raw\" is not supported)", h.mode);
    }
  }
  return h;
}

OccupancyMap load_ros_map(const std::string& yaml_path, const MapLimits& limits) {
  OccupancyMap map;
  map.header = read_ros_map_header(yaml_path);
  // The error_code overload: a name the file system refuses (a fuzzed 300-byte name: "File name too
  // long") is bad input, not a filesystem_error escaping the importer.
  std::error_code error;
  if (!std::filesystem::is_regular_file(map.header.image_file, error)) {
    throw InputError(yaml_path, "image", "an existing image file",
                     "'" + map.header.image_field + "' (" + map.header.image_file + ") " +
                         (error ? "cannot be opened: " + error.message() : "does not exist"));
  }
  const GreyImage image = read_grey_image(map.header.image_file, limits);
  map.width = image.width;
  map.height = image.height;
  map.cells.resize(image.values.size());
  for (int row = 0; row < image.height; ++row) {
    // Image row 0 is the top of the map; our row 0 is the bottom (world y grows upward).
    const auto src = static_cast<std::size_t>(image.height - 1 - row) * static_cast<std::size_t>(image.width);
    const auto dst = static_cast<std::size_t>(row) * static_cast<std::size_t>(image.width);
    for (int col = 0; col < image.width; ++col) {
      const double value = image.values[src + static_cast<std::size_t>(col)];
      const double p = map.header.negate ? value / 255.0 : (255.0 - value) / 255.0;
      CellState state = CellState::kUnknown;
      if (p > map.header.occupied_thresh) {
        state = CellState::kOccupied;
      } else if (p < map.header.free_thresh) {
        state = CellState::kFree;
      }
      map.cells[dst + static_cast<std::size_t>(col)] = state;
    }
  }
  return map;
}

}  // namespace certnav
