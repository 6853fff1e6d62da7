#pragma once
// ROS map_server maps (a YAML header plus a PGM or PNG image), read as map_server reads them:
// p = (255 − value)/255 (or value/255 with negate), occupied if p > occupied_thresh, free if
// p < free_thresh, unknown otherwise (trinary mode; "scale" classifies the same way).

#include "certnav/lib/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace certnav {

enum class CellState : std::uint8_t { kFree, kOccupied, kUnknown };

/// \brief The map_server YAML header, with the image path resolved against the YAML's folder.
struct RosMapHeader {
  std::string yaml_file;
  std::string image_file;        ///< as resolved (absolute or relative to the working directory)
  std::string image_field;       ///< as written in the YAML
  double resolution_m = 0.0;     ///< metres per cell
  Vec2 origin{0.0, 0.0};         ///< world position of the lower-left corner of the lower-left cell
  double origin_yaw_rad = 0.0;   ///< recorded but not applied, as ROS's costmap_2d does
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
};

/// \brief Guards against absurd headers (a 100000 × 100000 map) before any pixel is allocated.
struct MapLimits {
  long max_side_px = 32768;
  long max_pixels = 200'000'000;
};

/// \brief An 8-bit grey image, row 0 at the top (as stored in the file).
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> values;
};

/// \brief Reads a PGM (P2/P5, maxval ≤ 65535) or PNG (grey, grey+alpha, RGB, RGBA) image.
/// Colour is averaged over R, G, B as map_server does; alpha is ignored. Truncated or corrupt
/// files and sizes over `limits` are InputErrors naming the file.
GreyImage read_grey_image(const std::string& path, const MapLimits& limits = {});

/// \brief A classified occupancy grid. Cell (col, row) covers
/// [x(col), x(col+1)] × [y(row), y(row+1)] with row 0 at the BOTTOM of the image (world y up).
struct OccupancyMap {
  RosMapHeader header;
  int width = 0;
  int height = 0;
  std::vector<CellState> cells;  ///< index row * width + col

  [[nodiscard]] CellState at(int col, int row) const {
    return cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(col)];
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
