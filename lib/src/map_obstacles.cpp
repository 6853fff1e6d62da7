#include "certnav/lib/map_obstacles.hpp"

#include "certnav/lib/input_error.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

namespace certnav {
namespace {

// Unit directions on the vertex lattice, in counter-clockwise order.
constexpr std::array<std::array<int, 2>, 4> kDir{{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};  // E N W S
constexpr int kEast = 0, kNorth = 1, kWest = 2, kSouth = 3;
int right_of(int dir) { return (dir + 3) % 4; }

struct Window {
  int col0 = 0, row0 = 0, width = 0, height = 0;
};

Window window_of(const OccupancyMap& map, const std::optional<Box>& crop, const std::string& scene_file) {
  if (!crop) return {0, 0, map.width, map.height};
  const auto& h = map.header;
  const auto cell = [&](double v, double origin) { return (v - origin) / h.resolution_m; };
  // Clamped to the map before the conversion: a crop a kilometre off a fine map is 10⁹ cells away, past int.
  const auto within = [](double cells, int size) {
    return static_cast<int>(std::clamp(cells, 0.0, static_cast<double>(size)));
  };
  const int c0 = within(std::floor(cell(crop->min.x(), h.origin.x())), map.width);
  const int r0 = within(std::floor(cell(crop->min.y(), h.origin.y())), map.height);
  const int c1 = within(std::ceil(cell(crop->max.x(), h.origin.x())), map.width);
  const int r1 = within(std::ceil(cell(crop->max.y(), h.origin.y())), map.height);
  if (c1 - c0 < 3 || r1 - r0 < 3) {
    throw InputError(scene_file, "map.crop", "a window overlapping the map by at least 3 x 3 cells",
                     fmt::format("{} x {} cells", std::max(0, c1 - c0), std::max(0, r1 - r0)));
  }
  return {c0, r0, c1 - c0, r1 - r0};
}

const char* state_name(CellState s) {
  switch (s) {
    case CellState::kFree:
      return "free";
    case CellState::kOccupied:
      return "occupied";
    case CellState::kUnknown:
      return "unknown";
  }
  return "?";
}

// Boundary tracer on the (W+1) × (H+1) vertex lattice. Each directed unit edge has the obstacle on
// its left; at a saddle vertex (two obstacle cells touching at a corner) it turns right, which keeps
// obstacles 8-connected and the free space 4-connected, matching the flood fill.
class BoundaryTracer {
 public:
  explicit BoundaryTracer(const RasterMask& mask) : mask_(mask), stride_(mask.width + 1) {
    out_.assign(static_cast<std::size_t>(stride_) * static_cast<std::size_t>(mask.height + 1), {-1, -1});
    for (int j = 0; j < mask.height; ++j) {
      for (int i = 0; i < mask.width; ++i) {
        if (mask.obstacle_at(i, j)) continue;
        if (is_obstacle(i, j - 1)) add(i + 1, j, kWest);
        if (is_obstacle(i, j + 1)) add(i, j + 1, kEast);
        if (is_obstacle(i + 1, j)) add(i + 1, j + 1, kSouth);
        if (is_obstacle(i - 1, j)) add(i, j, kNorth);
      }
    }
  }

  [[nodiscard]] long unit_edges() const { return static_cast<long>(edges_.size()); }

  // Every closed loop as its corner vertices (lattice coordinates), in walking order.
  std::vector<std::vector<std::array<int, 2>>> loops() {
    std::vector<std::vector<std::array<int, 2>>> result;
    std::vector<bool> used(edges_.size(), false);
    for (std::size_t start = 0; start < edges_.size(); ++start) {
      if (used[start]) continue;
      std::vector<std::array<int, 2>> corners;
      std::size_t e = start;
      do {
        used[e] = true;
        const Edge& edge = edges_[e];
        const int x = edge.x + kDir[static_cast<std::size_t>(edge.dir)][0];
        const int y = edge.y + kDir[static_cast<std::size_t>(edge.dir)][1];
        const std::size_t next = choose(x, y, edge.dir);
        if (edges_[next].dir != edge.dir) corners.push_back({x, y});
        e = next;
      } while (e != start);
      result.push_back(std::move(corners));
    }
    return result;
  }

 private:
  struct Edge {
    int x, y, dir;
  };

  [[nodiscard]] bool is_obstacle(int i, int j) const {
    return i < 0 || j < 0 || i >= mask_.width || j >= mask_.height || mask_.obstacle_at(i, j);
  }

  void add(int x, int y, int dir) {
    auto& slots = out_[static_cast<std::size_t>(y) * static_cast<std::size_t>(stride_) + static_cast<std::size_t>(x)];
    (slots[0] < 0 ? slots[0] : slots[1]) = static_cast<int>(edges_.size());
    edges_.push_back({x, y, dir});
  }

  [[nodiscard]] std::size_t choose(int x, int y, int incoming_dir) const {
    const auto& slots =
        out_[static_cast<std::size_t>(y) * static_cast<std::size_t>(stride_) + static_cast<std::size_t>(x)];
    if (slots[1] < 0) return static_cast<std::size_t>(slots[0]);
    const int right = right_of(incoming_dir);
    return static_cast<std::size_t>(edges_[static_cast<std::size_t>(slots[0])].dir == right ? slots[0] : slots[1]);
  }

  const RasterMask& mask_;
  int stride_;
  std::vector<Edge> edges_;
  std::vector<std::array<int, 2>> out_;  // per vertex: up to two outgoing edge indices
};

long long twice_signed_area(const std::vector<std::array<int, 2>>& ring) {
  long long area = 0;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const auto& p = ring[k];
    const auto& q = ring[(k + 1) % ring.size()];
    area += static_cast<long long>(p[0]) * q[1] - static_cast<long long>(q[0]) * p[1];
  }
  return area;
}

using CellQueue = std::deque<std::array<int, 2>>;

// Cell (i, j) of the window in row-major order, the layout of RasterMask::obstacle and window_states.
std::size_t cell_index(const Window& w, int i, int j) {
  return static_cast<std::size_t>(j) * static_cast<std::size_t>(w.width) + static_cast<std::size_t>(i);
}

// The mask's size and grid lines: the window's, in world coordinates from grid_line(), so that every
// consumer of the mask computes the same doubles for the same pixel edges.
void set_mask_grid(RasterMask& mask, const OccupancyMap& map, const Window& w) {
  const auto& h = map.header;
  mask.width = w.width;
  mask.height = w.height;
  for (int i = 0; i <= w.width; ++i) mask.xs.push_back(grid_line(h.origin.x(), h.resolution_m, w.col0 + i));
  for (int j = 0; j <= w.height; ++j) mask.ys.push_back(grid_line(h.origin.y(), h.resolution_m, w.row0 + j));
}

// The window and the map's classification inside it, cell by cell and counted, for the reports (the
// import's statistics describe what the scan said before the flood decided what is free space).
void record_window(const OccupancyMap& map, const Window& w, MapObstacles& out) {
  MapImportStats& stats = out.stats;
  stats.window_col0 = w.col0;
  stats.window_row0 = w.row0;
  stats.window_width = w.width;
  stats.window_height = w.height;
  out.window_states.reserve(static_cast<std::size_t>(w.width) * static_cast<std::size_t>(w.height));
  for (int j = 0; j < w.height; ++j) {
    for (int i = 0; i < w.width; ++i) {
      out.window_states.push_back(map.at(w.col0 + i, w.row0 + j));
      switch (map.at(w.col0 + i, w.row0 + j)) {
        case CellState::kFree:
          ++stats.cells_free;
          break;
        case CellState::kOccupied:
          ++stats.cells_occupied;
          break;
        case CellState::kUnknown:
          ++stats.cells_unknown;
          break;
      }
    }
  }
}

// The 4-connected flood over the window's FREE cells that defines the free space; it never enters the
// window's one-cell border, which therefore stays obstacle and closes every boundary loop.
class WindowFlood {
 public:
  WindowFlood(const OccupancyMap& map, const Window& w) : map_(map), w_(w) {}

  // Marks the 4-connected free cells reachable from the queue with `label`; returns how many.
  long flood(CellQueue& q, std::vector<std::uint8_t>& marks, std::uint8_t label) const {
    long cells = 0;
    while (!q.empty()) {
      const auto [i, j] = q.front();
      q.pop_front();
      ++cells;
      for (const auto& d : kDir) {
        const int a = i + d[0];
        const int b = j + d[1];
        if (a < 1 || b < 1 || a >= w_.width - 1 || b >= w_.height - 1) continue;
        if (marks[cell_index(w_, a, b)] == label || map_.at(w_.col0 + a, w_.row0 + b) != CellState::kFree) continue;
        marks[cell_index(w_, a, b)] = label;
        q.push_back({a, b});
      }
    }
    return cells;
  }

 private:
  const OccupancyMap& map_;
  Window w_;
};

// Starts the flood at the seeds' cells (cleared in the mask). A seed outside the window's interior or in
// a cell that is not FREE is an error of the scene, named by the seed's field, not a silent drop.
void queue_seeds(const OccupancyMap& map, const Window& w, const std::vector<MapSeed>& seeds,
                 const std::string& scene_file, RasterMask& mask, CellQueue& queue) {
  const auto& h = map.header;
  // The map column or row of a coordinate, clamped to one cell beyond the map before the conversion (a point
  // a kilometre off a fine map is 10⁹ cells away, past int): outside the window either way.
  const auto cell = [&](double v, double origin, int size) {
    return static_cast<int>(std::clamp(std::floor((v - origin) / h.resolution_m), -1.0, static_cast<double>(size)));
  };
  for (const MapSeed& seed : seeds) {
    const int i = cell(seed.point.x(), h.origin.x(), map.width) - w.col0;
    const int j = cell(seed.point.y(), h.origin.y(), map.height) - w.row0;
    if (i < 1 || j < 1 || i >= w.width - 1 || j >= w.height - 1) {
      throw InputError(scene_file, seed.field, "a point inside the map's crop window",
                       fmt::format("[{}, {}] lies outside it", seed.point.x(), seed.point.y()));
    }
    const CellState state = map.at(w.col0 + i, w.row0 + j);
    if (state != CellState::kFree) {
      throw InputError(
          scene_file, seed.field, "a point in a free cell of the map",
          fmt::format("[{}, {}] is in a cell classified {}", seed.point.x(), seed.point.y(), state_name(state)));
    }
    if (mask.obstacle[cell_index(w, i, j)] != 0) {
      mask.obstacle[cell_index(w, i, j)] = 0;
      queue.push_back({i, j});
    }
  }
}

// No seeds (a bare map): the free space is the largest free component of the window (the first one
// found in scan order among equals); queues one of its cells, cleared in the mask, as the seed.
void queue_largest_component(const OccupancyMap& map, const Window& w, const WindowFlood& region,
                             const std::string& scene_file, RasterMask& mask, CellQueue& queue) {
  std::vector<std::uint8_t> seen(mask.obstacle.size(), 1);
  long best = 0;
  std::array<int, 2> best_cell{-1, -1};
  for (int j = 1; j < w.height - 1; ++j) {
    for (int i = 1; i < w.width - 1; ++i) {
      if (seen[cell_index(w, i, j)] == 0 || map.at(w.col0 + i, w.row0 + j) != CellState::kFree) continue;
      seen[cell_index(w, i, j)] = 0;
      queue.push_back({i, j});
      const long cells = region.flood(queue, seen, 0);
      if (cells > best) {
        best = cells;
        best_cell = {i, j};
      }
    }
  }
  if (best == 0) throw InputError(scene_file, "map", "a map with at least one free cell inside the window");
  mask.obstacle[cell_index(w, best_cell[0], best_cell[1])] = 0;
  queue.push_back(best_cell);
}

// Traces the mask's boundary and turns each loop into world-coordinate segments and rings: a loop
// around obstacle is an island polygon, one around free space a hole of the window frame, which becomes
// the first polygon (the frame with holes is what makes everything outside the free region obstacle).
void trace_boundary(const Window& w, MapObstacles& out) {
  const RasterMask& mask = out.mask;
  MapImportStats& stats = out.stats;
  BoundaryTracer tracer(mask);
  stats.boundary_unit_edges = tracer.unit_edges();
  const auto to_world = [&](const std::array<int, 2>& v) {
    return Vec2{mask.xs[static_cast<std::size_t>(v[0])], mask.ys[static_cast<std::size_t>(v[1])]};
  };
  Polygon frame;
  frame.outer = {to_world({0, 0}), to_world({w.width, 0}), to_world({w.width, w.height}), to_world({0, w.height})};
  for (const auto& loop : tracer.loops()) {
    ++stats.boundary_loops;
    Ring ring;
    ring.reserve(loop.size());
    for (const auto& v : loop) ring.push_back(to_world(v));
    for (std::size_t k = 0; k < ring.size(); ++k) out.segments.push_back({ring[k], ring[(k + 1) % ring.size()]});
    if (twice_signed_area(loop) > 0) {
      out.polygons.push_back(Polygon{std::move(ring), {}});  // an island: obstacle inside the loop
    } else {
      frame.holes.push_back(std::move(ring));  // the free region's outer boundary
    }
  }
  out.polygons.insert(out.polygons.begin(), std::move(frame));
  stats.boundary_segments = static_cast<long>(out.segments.size());
}

}  // namespace

MapObstacles extract_map_obstacles(const OccupancyMap& map, const std::optional<Box>& crop,
                                   const std::vector<MapSeed>& seeds, const std::string& scene_file) {
  const Window w = window_of(map, crop, scene_file);
  const auto& h = map.header;
  MapObstacles out;
  RasterMask& mask = out.mask;
  set_mask_grid(mask, map, w);
  record_window(map, w, out);
  MapImportStats& stats = out.stats;

  // Flood the free region from the seeds (4-connected, never onto the window's border cells).
  mask.obstacle.assign(static_cast<std::size_t>(w.width) * static_cast<std::size_t>(w.height), 1);
  CellQueue queue;
  queue_seeds(map, w, seeds, scene_file, mask, queue);
  const WindowFlood region(map, w);
  if (seeds.empty()) queue_largest_component(map, w, region, scene_file, mask, queue);
  stats.free_region_cells = region.flood(queue, mask.obstacle, 0);
  stats.free_cells_dropped = stats.cells_free - stats.free_region_cells;
  stats.free_area_m2 = static_cast<double>(stats.free_region_cells) * h.resolution_m * h.resolution_m;

  // Trace the boundary and turn each loop into world-coordinate segments and rings.
  trace_boundary(w, out);
  return out;
}

}  // namespace certnav
