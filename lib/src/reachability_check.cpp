// The robot check built on ReachabilityGrid, and the witness of a refusal: the narrowest passage of the
// widest way (header: "the witness").
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/reachability.hpp"
#include "certnav/lib/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <utility>

namespace certnav {
namespace {

constexpr double kMaxWitnessCells = 2e6;

// The grid of the bottleneck search: cell centres, their clearance κ computed when first reached.
class ClearanceGrid {
 public:
  ClearanceGrid(const ObstacleGeometry& geometry, const Box& workspace, double cell_m)
      : geometry_(geometry), workspace_(workspace) {
    const Vec2 size = workspace.size();
    cell_m_ = std::max(cell_m, std::sqrt(size.x() * size.y() / kMaxWitnessCells));
    width_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_m_)));
    height_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_m_)));
    kappa_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), -1.0F);
  }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::size_t cells() const { return kappa_.size(); }
  [[nodiscard]] double cell_m() const { return cell_m_; }
  [[nodiscard]] Vec2 centre(int k) const {
    return workspace_.min + cell_m_ * Vec2((k % width_) + 0.5, (k / width_) + 0.5);
  }
  [[nodiscard]] int cell_of(const Vec2& p) const {
    const int i = std::clamp(static_cast<int>(std::floor((p.x() - workspace_.min.x()) / cell_m_)), 0, width_ - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y() - workspace_.min.y()) / cell_m_)), 0, height_ - 1);
    return j * width_ + i;
  }
  // κ(p) = min(dist(p, O), dist(p, ∂W)), 0 in O (a heuristic: the fast boundary distance).
  [[nodiscard]] double kappa_at(const Vec2& p) const {
    const double edge = std::min({p.x() - workspace_.min.x(), workspace_.max.x() - p.x(), p.y() - workspace_.min.y(),
                                  workspace_.max.y() - p.y()});
    if (edge <= 0.0 || geometry_.contains(p)) return 0.0;
    return std::min(edge, geometry_.approx_boundary_distance(p));
  }
  float kappa(int k) {
    float& v = kappa_[static_cast<std::size_t>(k)];
    if (v < 0.0F) v = static_cast<float>(kappa_at(centre(k)));
    return v;
  }

 private:
  const ObstacleGeometry& geometry_;
  Box workspace_;
  double cell_m_ = 1.0;
  int width_ = 1, height_ = 1;
  std::vector<float> kappa_;
};

// The widest way from cell s to cell g (max over 8-connected cell paths of the least κ): Dijkstra with
// the bottleneck in place of the length. Returns the parent of every reached cell (−1 elsewhere).
std::vector<int> widest_way(ClearanceGrid& grid, int s, int g) {
  std::vector<float> best(grid.cells(), -1.0F);
  std::vector<int> parent(grid.cells(), -1);
  std::priority_queue<std::pair<float, int>> open;
  best[static_cast<std::size_t>(s)] = grid.kappa(s);
  open.emplace(best[static_cast<std::size_t>(s)], s);
  while (!open.empty()) {
    const auto [b, k] = open.top();
    open.pop();
    if (k == g) break;
    if (b < best[static_cast<std::size_t>(k)]) continue;  // a stale entry
    const int i = k % grid.width();
    const int j = k / grid.width();
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ni = i + di;
        const int nj = j + dj;
        if ((di == 0 && dj == 0) || ni < 0 || nj < 0 || ni >= grid.width() || nj >= grid.height()) continue;
        const int n = nj * grid.width() + ni;
        const float nb = std::min(b, grid.kappa(n));
        if (nb <= best[static_cast<std::size_t>(n)]) continue;
        best[static_cast<std::size_t>(n)] = nb;
        parent[static_cast<std::size_t>(n)] = k;
        open.emplace(nb, n);
      }
    }
  }
  return parent;
}

// The widest point of the cross-section through `at` (perpendicular to `along`, one cell either side).
NarrowestPassage refine_across(const ClearanceGrid& grid, const Vec2& at, const Vec2& along) {
  NarrowestPassage best{at, 2.0 * grid.kappa_at(at)};
  if (best.width_m <= 0.0 || along.norm() == 0.0) return best;
  const Vec2 across = Vec2(-along.y(), along.x()).normalized() * grid.cell_m();
  constexpr int kSteps = 40;
  for (int k = -kSteps; k <= kSteps; ++k) {
    const Vec2 p = at + (static_cast<double>(k) / kSteps) * across;
    const double width = 2.0 * grid.kappa_at(p);
    if (width > best.width_m) best = {p, width};
  }
  return best;
}

std::string robot_name(const RobotSpec& robot, std::size_t i) {
  return robot.label.empty() ? fmt::format("robot {}", i) : fmt::format("robot {} (\"{}\")", i, robot.label);
}

}  // namespace

NarrowestPassage narrowest_passage(const ObstacleGeometry& geometry, const Box& workspace, const Vec2& a, const Vec2& b,
                                   double cell_m) {
  ClearanceGrid grid(geometry, workspace, cell_m);
  const int s = grid.cell_of(a);
  const int g = grid.cell_of(b);
  const std::vector<int> parent = widest_way(grid, s, g);
  // The least κ along the way (the first such cell from the start), measured there more precisely.
  int narrowest = g;
  for (int k = g; k != s && parent[static_cast<std::size_t>(k)] >= 0; k = parent[static_cast<std::size_t>(k)]) {
    if (grid.kappa(k) <= grid.kappa(narrowest)) narrowest = k;
  }
  if (grid.kappa(s) <= grid.kappa(narrowest)) narrowest = s;
  // A cell centre sits up to half a cell off the passage's middle: search across the way there (the
  // widest point of the cross-section is the passage's width).
  const int before = parent[static_cast<std::size_t>(narrowest)];
  const Vec2 along = grid.centre(narrowest) - grid.centre(before >= 0 ? before : g);
  return refine_across(grid, grid.centre(narrowest), along);
}

void check_goals_reachable(const Scene& scene, const World& world) {
  std::map<double, std::unique_ptr<ReachabilityGrid>> grids;  // one per distinct radius, built when first needed
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    auto& grid = grids[robot.radius_m];
    if (!grid) {
      grid = std::make_unique<ReachabilityGrid>(world.geometry, world.workspace, robot.radius_m,
                                                ReachabilityGrid::reachability_cell_m(world.workspace, robot.radius_m));
    }
    if (grid->may_connect(robot.start, robot.goal)) continue;
    const NarrowestPassage narrow =
        narrowest_passage(world.geometry, world.workspace, robot.start, robot.goal, grid->cell_m());
    const std::string where =
        narrow.width_m > 0.0
            ? fmt::format(
                  "the widest way from start to goal narrows to {:.3g} m at ({:.3f}, {:.3f}), the robot needs "
                  "2r = {:.3g} m",
                  narrow.width_m, narrow.at.x(), narrow.at.y(), 2.0 * robot.radius_m)
            : fmt::format(
                  "the goal lies in a free pocket enclosed by obstacles (every way from the start crosses one, "
                  "e.g. at ({:.3f}, {:.3f}))",
                  narrow.at.x(), narrow.at.y());
    throw InputError(
        scene.file, fmt::format("robots[{}].goal", i),
        fmt::format("a goal that {} (radius {:.6g} m) can reach from its start [{}, {}] through the "
                    "free space",
                    robot_name(robot, i), robot.radius_m, robot.start.x(), robot.start.y()),
        fmt::format("[{}, {}], which no path of its disc joins to the start (proven on a {:.3g} m grid): {}",
                    robot.goal.x(), robot.goal.y(), grid->cell_m(), where));
  }
}

}  // namespace certnav
