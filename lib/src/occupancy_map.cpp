#include "certnav/lib/occupancy_map.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/map_ranges.hpp"

#include <fmt/format.h>
#include <stb/stb_image.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

namespace certnav {
namespace {

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(path, "(file)", "a readable image file", "it " + cannot_be_opened(error));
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

  MapImage parse(const MapLimits& limits) {
    const bool binary = bytes_[1] == '5';
    pos_ = 2;
    const long width = header_number("width");
    const long height = header_number("height");
    check_size(path_, width, height, limits);
    const long maxval = header_number("maxval");
    if (maxval < 1 || maxval > 65535) {
      throw InputError(path_, "(PGM header) maxval", "an integer in [1, 65535]", std::to_string(maxval));
    }
    MapImage image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    const auto count = static_cast<std::size_t>(width * height);
    if (binary) {
      ++pos_;  // exactly one whitespace byte separates the header from the raster
      const std::size_t bytes_per_value = maxval < 256 ? 1 : 2;
      const std::size_t need = count * bytes_per_value;
      // Checked before allocating, so a lying header costs nothing.
      if (bytes_.size() < pos_ || bytes_.size() - pos_ < need) {
        throw InputError(
            path_, "(PGM raster)",
            std::to_string(need) + " bytes of pixel data for " + std::to_string(width) + " x " + std::to_string(height),
            std::to_string(bytes_.size() > pos_ ? bytes_.size() - pos_ : 0) + " bytes (truncated file)");
      }
      image.samples.resize(count);
      for (std::size_t i = 0; i < count; ++i) {
        const unsigned v = bytes_per_value == 1
                               ? bytes_[pos_ + i]
                               : (static_cast<unsigned>(bytes_[pos_ + 2 * i]) << 8U) | bytes_[pos_ + 2 * i + 1];
        image.samples[i] = scale(v, maxval);
      }
    } else {
      if (bytes_.size() - pos_ < count) {  // each ascii value needs at least a digit and a separator
        throw InputError(path_, "(PGM raster)", std::to_string(count) + " ascii pixel values",
                         "fewer bytes (truncated file)");
      }
      image.samples.resize(count);
      for (std::size_t i = 0; i < count; ++i) {
        const long v = header_number("pixel " + std::to_string(i));
        if (v > maxval) throw InputError(path_, "(PGM raster) pixel " + std::to_string(i), "a value <= maxval");
        image.samples[i] = scale(static_cast<unsigned>(v), maxval);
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

MapImage read_png(const std::vector<std::uint8_t>& bytes, const std::string& path, const MapLimits& limits) {
  int width = 0;
  int height = 0;
  int channels = 0;
  const auto size = static_cast<int>(bytes.size());
  if (stbi_info_from_memory(bytes.data(), size, &width, &height, &channels) == 0) {
    throw InputError(path, "(image)", "a PGM or PNG image", stbi_failure_reason());
  }
  check_size(path, width, height, limits);
  // The file's own channels (no conversion), alpha included. The count is the load's, not stbi_info's:
  // a grey or RGB PNG with a tRNS chunk gains its alpha channel only when its pixels are decoded.
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load_from_memory(bytes.data(), size, &width, &height, &channels, 0), stbi_image_free);
  if (!pixels) throw InputError(path, "(PNG data)", "a complete, uncorrupted PNG", stbi_failure_reason());
  MapImage image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  const std::size_t count =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels);
  image.samples.assign(pixels.get(), pixels.get() + count);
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

std::string yaml_string(const YAML::Node& node, const std::string& file, const std::string& field,
                        const std::string& expected) {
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

// nav2 reads negate as an integer, else as a boolean, so maps in the wild carry 0, 1, true or false.
// Numbers equal to 0 or 1 (0.0, 1.0) keep meaning what they did; the YAML 1.2 spellings of the two
// booleans are accepted, and nothing else: a "negate: 2" typo must not quietly mean true.
bool read_negate(const YAML::Node& node, const std::string& file) {
  constexpr const char* kExpected = "0, 1, true or false";
  if (!node.IsScalar()) throw InputError(file, "negate", kExpected, YAML::Dump(node));
  const std::string& text = node.Scalar();
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  double value = -1.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(file, "negate", kExpected, text);
  }
  if (value != 0.0 && value != 1.0) throw InputError(file, "negate", kExpected, text);
  return value == 1.0;
}

std::string read_mode(const YAML::Node& node, const std::string& file) {
  constexpr const char* kExpected = "\"trinary\", \"scale\" or \"raw\"";
  // Fuzzing found a mapping here: as<std::string>() threw YAML's bad conversion past the importer.
  const std::string mode = yaml_string(node, file, "mode", kExpected);
  if (mode != "trinary" && mode != "scale" && mode != "raw") throw InputError(file, "mode", kExpected, mode);
  return mode;
}

void read_origin(const YAML::Node& root, const std::string& file, RosMapHeader& h) {
  const YAML::Node origin = required(root, "origin", file);
  if (!origin.IsSequence() || origin.size() != 3) {
    throw InputError(file, "origin", "a list [x, y, yaw]", YAML::Dump(origin));
  }
  h.origin = {yaml_number(origin[0], file, "origin[0]"), yaml_number(origin[1], file, "origin[1]")};
  h.origin_yaw_rad = yaml_number(origin[2], file, "origin[2]");
}

void read_thresholds(const YAML::Node& root, const std::string& file, RosMapHeader& h) {
  h.occupied_thresh = yaml_number(required(root, "occupied_thresh", file), file, "occupied_thresh");
  h.free_thresh = yaml_number(required(root, "free_thresh", file), file, "free_thresh");
  if (h.occupied_thresh < 0.0 || h.occupied_thresh > 1.0) {
    throw InputError(file, "occupied_thresh", "a number in [0, 1]");
  }
  if (h.free_thresh < 0.0 || h.free_thresh > h.occupied_thresh) {
    throw InputError(file, "free_thresh", "a number in [0, occupied_thresh]");
  }
}

// What the header says that the import does not apply. Said loudly because the map still loads and
// looks right in certnav's own figures, while RViz (which applies the yaw) shows it turned.
std::vector<std::string> header_warnings(const RosMapHeader& h) {
  std::vector<std::string> warnings;
  if (h.origin_yaw_rad != 0.0) {
    warnings.push_back(
        fmt::format("origin yaw {} rad ignored: certnav uses the map unrotated, as nav2's costmap does; RViz draws it "
                    "rotated, so pick starts and goals in the unrotated frame (x right, y up from origin [{}, {}])",
                    h.origin_yaw_rad, h.origin.x(), h.origin.y()));
  }
  if (h.mode == "raw" && h.negate) {
    warnings.emplace_back(
        "negate ignored in raw mode, as nav2's map_server ignores it: pixel values are occupancy percentages");
  }
  return warnings;
}

YAML::Node parse_yaml_file(const std::string& yaml_path) {
  errno = 0;
  std::ifstream in(yaml_path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(yaml_path, "(file)", "a readable ROS map YAML file", "it " + cannot_be_opened(error));
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(yaml_path, ec);
  constexpr std::size_t kMaxYamlBytes = 1UL << 20;  // a map_server header is a few hundred bytes
  if (!ec && size > kMaxYamlBytes) {
    throw InputError(yaml_path, "(size)", "at most " + std::to_string(kMaxYamlBytes) + " bytes",
                     std::to_string(size) + " bytes");
  }
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  check_nesting(text, yaml_path, kMaxYamlBytes, false);  // yaml-cpp recurses once per level too
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path, "(syntax) line " + std::to_string(e.mark.line + 1), "well-formed YAML", e.msg);
  }
  if (!root.IsMap()) throw InputError(yaml_path, "(document)", "a YAML mapping of map_server fields");
  return root;
}

enum class MapMode : std::uint8_t { kTrinary, kScale, kRaw };

MapMode map_mode(const std::string& mode) {
  if (mode == "scale") return MapMode::kScale;
  return mode == "raw" ? MapMode::kRaw : MapMode::kTrinary;
}

// nav2 map_io's shade on 0..255: the mean of R, G, B (a grey pixel counts as R = G = B), with alpha
// as a fourth channel when asked (trinary mode keeps that old map_server behaviour). Not rounded: a
// mean of 205.33 is free where 205 is not. For grey pixels it is the grey value exactly (3g/3).
double shade(const std::uint8_t* px, int channels, bool with_alpha) {
  const double rgb = channels >= 3 ? static_cast<double>(px[0]) + px[1] + px[2] : 3.0 * px[0];
  if (!with_alpha) return rgb / 3.0;
  return (rgb + px[channels - 1]) / 4.0;
}

CellState threshold(double occupancy, const RosMapHeader& h) {
  if (occupancy > h.occupied_thresh) return CellState::kOccupied;
  if (occupancy < h.free_thresh) return CellState::kFree;
  return CellState::kUnknown;
}

CellState classify(const std::uint8_t* px, int channels, const RosMapHeader& h, MapMode mode) {
  const bool alpha = channels == 2 || channels == 4;
  switch (mode) {
    case MapMode::kTrinary:
      break;
    case MapMode::kScale:
      // nav2: any pixel not fully opaque is unknown. Between the thresholds nav2 scales the occupancy
      // to 0..100; that is not certainly free either, so threshold's middle case, unknown, serves here.
      if (alpha && px[channels - 1] != 255) return CellState::kUnknown;
      break;
    case MapMode::kRaw: {
      // nav2: the value is the occupancy in percent, over 100 unknown; alpha and negate play no part.
      const double percent = std::round(shade(px, channels, false));
      return percent <= 100.0 ? threshold(percent / 100.0, h) : CellState::kUnknown;
    }
  }
  const double v = shade(px, channels, alpha && mode == MapMode::kTrinary);
  return threshold(h.negate ? v / 255.0 : (255.0 - v) / 255.0, h);
}

}  // namespace

MapImage read_map_image(const std::string& path, const MapLimits& limits) {
  const std::vector<std::uint8_t> bytes = read_bytes(path);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    return PgmParser(bytes, path).parse(limits);
  }
  return read_png(bytes, path, limits);
}

double grid_line(double origin, double resolution, long index) {
  return std::fma(static_cast<double>(index), resolution, origin);
}

RosMapHeader read_ros_map_header(const std::string& yaml_path) {
  const YAML::Node root = parse_yaml_file(yaml_path);
  RosMapHeader h;
  h.yaml_file = yaml_path;
  h.image_field = yaml_string(required(root, "image", yaml_path), yaml_path, "image", "a file name");
  const std::filesystem::path image(h.image_field);
  h.image_file =
      image.is_absolute() ? image.string() : (std::filesystem::path(yaml_path).parent_path() / image).string();
  h.resolution_m = yaml_number(required(root, "resolution", yaml_path), yaml_path, "resolution");
  if (!(h.resolution_m > 0.0)) throw InputError(yaml_path, "resolution", "a number > 0 (metres per cell)");
  read_origin(root, yaml_path, h);
  check_map_header_ranges(h);
  if (root["negate"]) h.negate = read_negate(root["negate"], yaml_path);
  read_thresholds(root, yaml_path, h);
  if (root["mode"]) h.mode = read_mode(root["mode"], yaml_path);
  h.warnings = header_warnings(h);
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
  const MapImage image = read_map_image(map.header.image_file, limits);
  check_map_extent(map.header, image.width, image.height);
  const MapMode mode = map_mode(map.header.mode);
  map.width = image.width;
  map.height = image.height;
  map.cells.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  for (int row = 0; row < image.height; ++row) {
    // Image row 0 is the top of the map; our row 0 is the bottom (world y grows upward).
    const auto src = static_cast<std::size_t>(image.height - 1 - row) * static_cast<std::size_t>(image.width);
    const auto dst = static_cast<std::size_t>(row) * static_cast<std::size_t>(image.width);
    for (int col = 0; col < image.width; ++col) {
      const auto c = static_cast<std::size_t>(col);
      map.cells[dst + c] = classify(image.pixel(src + c), image.channels, map.header, mode);
    }
  }
  return map;
}

}  // namespace certnav
