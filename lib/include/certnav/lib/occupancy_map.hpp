#pragma once
// ROS map_server maps (a YAML header plus a PGM or PNG image), classified as nav2's map_io does.
// The shade v is the mean of R, G, B on 0..255 (a grey pixel counts as R = G = B), not rounded; in
// trinary mode an alpha channel is averaged in as a fourth channel. p = (255 − v)/255 (v/255 with
// negate); occupied if p > occupied_thresh, free if p < free_thresh, unknown otherwise. "scale" makes
// every pixel that is not fully opaque unknown, and leaves alpha out of v; where nav2 gives the values
// between the thresholds an intermediate occupancy, certnav calls them unknown, as trinary does: they
// are not certainly free. "raw" reads round(v) as the occupancy in percent (over 100: unknown), alpha
// and negate ignored as in nav2, and thresholds it like the others. Unknown cells become obstacle
// (map_obstacles): certnav has only free space and obstacle.

#include "certnav/lib/types.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace certnav {

enum class CellState : std::uint8_t { kFree, kOccupied, kUnknown };

/// \brief The map_server YAML header, with the image path resolved against the YAML's folder.
struct RosMapHeader {
  std::string yaml_file;
  std::string image_file;       ///< as resolved (absolute or relative to the working directory)
  std::string image_field;      ///< as written in the YAML
  double resolution_m = 0.0;    ///< metres per cell
  Vec2 origin{0.0, 0.0};        ///< world position of the lower-left corner of the lower-left cell
  double origin_yaw_rad = 0.0;  ///< recorded but not applied, as nav2's costmap does (warned)
  bool negate = false;          ///< 0, 1, true or false in the YAML
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  ///< "trinary", "scale" or "raw"
  /// What the import reads but does not apply (a non-zero yaw, negate in raw mode), one line each for
  /// a person; the commands print them and the outputs record them.
  std::vector<std::string> warnings;
};

/// \brief Guards against absurd headers (a 100000 × 100000 map) before any pixel is allocated.
struct MapLimits {
  long max_side_px = 32768;
  long max_pixels = 200'000'000;
};

/// \brief A map image at 8 bits a channel, row 0 at the top (as stored in the file), with its alpha
/// channel when the file has one (an alpha channel or a PNG tRNS chunk).
struct MapImage {
  int width = 0;
  int height = 0;
  int channels = 1;                   ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  std::vector<std::uint8_t> samples;  ///< `channels` per pixel, interleaved

  [[nodiscard]] bool has_alpha() const { return channels == 2 || channels == 4; }
  [[nodiscard]] const std::uint8_t* pixel(std::size_t index) const {
    return samples.data() + index * static_cast<std::size_t>(channels);
  }
};

/// \brief Reads a PGM (P2/P5, maxval ≤ 65535, scaled to 8 bits) or PNG (grey, grey+alpha, RGB,
/// RGBA, palette) image. Truncated or corrupt files and sizes over `limits` are InputErrors naming
/// the file.
MapImage read_map_image(const std::string& path, const MapLimits& limits = {});

/// \brief A classified occupancy grid. Cell (col, row) covers
/// [x(col), x(col+1)] × [y(row), y(row+1)] with row 0 at the BOTTOM of the image (world y up).
struct OccupancyMap {
  RosMapHeader header;
  int width = 0;
  int height = 0;
  std::vector<CellState> cells;  ///< index row * width + col

  [[nodiscard]] CellState at(int col, int row) const {
    return cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
};

/// \brief World coordinate of grid line `index` of a map: origin + index·resolution, rounded once
/// (fma) to the nearest double. These doubles ARE the exact obstacle coordinates certnav uses.
double grid_line(double origin, double resolution, long index);

/// \brief Reads the YAML header only.
RosMapHeader read_ros_map_header(const std::string& yaml_path);

/// \brief Reads and classifies a whole map.
OccupancyMap load_ros_map(const std::string& yaml_path, const MapLimits& limits = {});

}  // namespace certnav
