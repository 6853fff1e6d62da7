#pragma once
// From a classified occupancy grid to exact obstacles (the import of real scans):
//  * the free space is the 4-connected region of FREE cells that contains the seeds (the robots'
//    starts, or a given seed point; with no seed, the largest free component) inside the crop window; every other cell
//    — occupied, unknown, free specks not connected to the seeds, and the window's one-cell border — is obstacle;
//  * the obstacle boundary is traced exactly along pixel edges (obstacles 8-connected, free space
//    4-connected), collinear unit edges merged into maximal segments. Nothing is simplified, so
//    no obstacle shrinks; coordinates are the doubles of grid_line().

#include "certnav/lib/occupancy_map.hpp"
#include "certnav/lib/types.hpp"

#include <optional>
#include <string>
#include <vector>

namespace certnav {

/// \brief A point the free region must contain, and the scene field it came from (for errors).
struct MapSeed {
  Vec2 point;
  std::string field;
};

/// \brief The obstacle cells of the crop window; cell (i, j) is [xs[i], xs[i+1]] × [ys[j], ys[j+1]].
struct RasterMask {
  int width = 0;
  int height = 0;
  std::vector<double> xs;              ///< width + 1 grid lines (strictly increasing)
  std::vector<double> ys;              ///< height + 1 grid lines
  std::vector<std::uint8_t> obstacle;  ///< 1 = obstacle, index j * width + i

  [[nodiscard]] bool obstacle_at(int i, int j) const {
    return obstacle[static_cast<std::size_t>(j) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i)] != 0;
  }
  [[nodiscard]] Box bounds() const { return {{xs.front(), ys.front()}, {xs.back(), ys.back()}}; }
};

/// \brief What the import did, for the reports.
struct MapImportStats {
  int window_col0 = 0, window_row0 = 0, window_width = 0, window_height = 0;
  long cells_free = 0, cells_occupied = 0, cells_unknown = 0;  ///< in the window, as classified
  long free_region_cells = 0;    ///< cells of the connected free region kept as free space
  long free_cells_dropped = 0;   ///< free cells outside that region (specks, other rooms) → obstacle
  long boundary_unit_edges = 0;  ///< pixel edges between free space and obstacle
  long boundary_segments = 0;    ///< after merging collinear unit edges
  long boundary_loops = 0;
  double free_area_m2 = 0.0;
};

struct MapObstacles {
  RasterMask mask;
  std::vector<CellState> window_states;  ///< the map's classification inside the window, mask order
  std::vector<Polygon> polygons;  ///< the window frame with the free region's outer boundary as a hole, and islands
  std::vector<Segment> segments;  ///< every boundary segment, obstacle on the left
  MapImportStats stats;
};

/// \brief Builds the exact obstacles of `map` inside `crop` (whole map when absent).
/// \param scene_file names the file the seeds come from, for error messages.
MapObstacles extract_map_obstacles(const OccupancyMap& map, const std::optional<Box>& crop,
                                   const std::vector<MapSeed>& seeds, const std::string& scene_file);

}  // namespace certnav
