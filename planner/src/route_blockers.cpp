#include "certnav/planner/route_blockers.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace certnav {

namespace {
double cells_along(double length_m, double cell_m) { return std::max(1.0, std::ceil(length_m / cell_m)); }
}  // namespace

RouteGrid::RouteGrid(const ObstacleGeometry& geometry, const Box& workspace, double reach_m, double cell_m,
                     RouteSearch search)
    : geometry_(&geometry), workspace_(workspace), reach_m_(reach_m), cell_m_(cell_m), search_(search) {
  width_ = static_cast<int>(cells_along(workspace.size().x(), cell_m));
  height_ = static_cast<int>(cells_along(workspace.size().y(), cell_m));
  free_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), -1);
}

double RouteGrid::cell_count(const Box& workspace, double cell_m) {
  return cells_along(workspace.size().x(), cell_m) * cells_along(workspace.size().y(), cell_m);
}

bool RouteGrid::free(int i, int j) const {
  std::int8_t& state = free_[static_cast<std::size_t>(index(i, j))];
  if (state < 0) {
    const Vec2 c = centre(index(i, j));
    const bool inside = workspace_.contains(c, reach_m_);
    state = inside && geometry_->disc_clear(c, reach_m_) ? 1 : 0;
    ++tested_;
  }
  return state == 1;
}

int RouteGrid::cell_of(const Vec2& p) const {
  const Vec2 f = (p - workspace_.min) / cell_m_;
  return index(std::clamp(static_cast<int>(std::floor(f.x())), 0, width_ - 1),
               std::clamp(static_cast<int>(std::floor(f.y())), 0, height_ - 1));
}

Vec2 RouteGrid::centre(int k) const { return workspace_.min + cell_m_ * Vec2(k % width_ + 0.5, k / width_ + 0.5); }

bool RouteGrid::in_toll(int k, const RouteObstacles& others, std::size_t r) const {
  return (centre(k) - others.centres[r]).norm() < others.reach_m[r] + (others.spare_m < 0.0 ? cell_m_ : others.spare_m);
}

// The scratch of the last search and toll map is reset where it was written, not over the whole grid:
// a goal-directed search on a large floor touches a small part of it (allocating and clearing the whole
// grid per search was most of a route search's time on Willow Garage).
const std::vector<std::uint8_t>& RouteGrid::tolls(const RouteObstacles& others) const {
  if (toll_.empty()) toll_.assign(free_.size(), 0);
  for (int k : toll_cells_) toll_[static_cast<std::size_t>(k)] = 0;
  toll_cells_.clear();
  for (std::size_t r = 0; r < others.centres.size(); ++r) {
    const Vec2 grow = Vec2::Constant(others.reach_m[r] + (others.spare_m < 0.0 ? cell_m_ : others.spare_m));
    const int lo = cell_of(others.centres[r] - grow), hi = cell_of(others.centres[r] + grow);
    for (int j = lo / width_; j <= hi / width_; ++j) {
      for (int i = lo % width_; i <= hi % width_; ++i) {
        const int k = index(i, j);
        if (toll_[static_cast<std::size_t>(k)] == 0 && in_toll(k, others, r)) {
          toll_[static_cast<std::size_t>(k)] = 1;
          toll_cells_.push_back(k);
        }
      }
    }
  }
  return toll_;
}

RouteGrid::Search RouteGrid::search(int source, int target, const std::vector<std::uint8_t>& toll,
                                    const std::function<bool(int)>& stop) const {
  // A toll larger than any toll-free route: a route passes a robot only where it cannot go around.
  const double toll_m = 4.0 * (workspace_.size().x() + workspace_.size().y());
  if (cost_.empty()) {
    cost_.assign(free_.size(), std::numeric_limits<double>::infinity());
    parent_.assign(free_.size(), -1);
  }
  for (int k : touched_) {
    cost_[static_cast<std::size_t>(k)] = std::numeric_limits<double>::infinity();
    parent_[static_cast<std::size_t>(k)] = -1;
  }
  touched_.clear();
  Search s{cost_, parent_};
  // A*'s estimate of the rest of the way: the octile distance to the target's cell, the length of the
  // cheapest 8-connected way on an empty grid. It never exceeds a step's cost plus the estimate after it
  // (consistent), so the first time the target is settled its cost is the least, as with Dijkstra.
  const bool guided = search_ == RouteSearch::kAStar && target >= 0;
  const int ti = target % width_, tj = target / width_;
  const auto estimate = [&](int k) {
    if (!guided) return 0.0;
    const double dx = std::abs(k % width_ - ti), dy = std::abs(k / width_ - tj);
    return cell_m_ * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  struct Entry {
    double priority, cost;  // cost + estimate, cost
    int cell;
    bool operator>(const Entry& o) const { return priority > o.priority || (priority == o.priority && cell > o.cell); }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost_[static_cast<std::size_t>(source)] = 0.0;
  touched_.push_back(source);
  open.push({estimate(source), 0.0, source});
  // The source and target cells count as free (their centres may sit nearer a wall than the robot does).
  const auto passable = [&](int i, int j) { return index(i, j) == target || index(i, j) == source || free(i, j); };
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    const double c = e.cost;
    const int k = e.cell;
    if (c > cost_[static_cast<std::size_t>(k)]) continue;
    if (k == target) break;
    if (stop && stop(k)) {
      s.stopped = k;
      break;
    }
    const int i = k % width_, j = k / width_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ni = i + di, nj = j + dj;
        if ((di == 0 && dj == 0) || ni < 0 || nj < 0 || ni >= width_ || nj >= height_ || !passable(ni, nj)) continue;
        // Diagonal steps only between passable side cells (no corner cutting through a wall).
        if (di != 0 && dj != 0 && (!passable(i + di, j) || !passable(i, j + dj))) continue;
        const int nk = index(ni, nj);
        const double next = c + cell_m_ * (di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0) +
                            (toll[static_cast<std::size_t>(nk)] != 0 ? toll_m : 0.0);
        if (next < cost_[static_cast<std::size_t>(nk)]) {
          if (std::isinf(cost_[static_cast<std::size_t>(nk)])) touched_.push_back(nk);
          cost_[static_cast<std::size_t>(nk)] = next;
          parent_[static_cast<std::size_t>(nk)] = k;
          open.push({next + estimate(nk), next, nk});
        }
      }
    }
  }
  return s;
}

std::vector<int> RouteGrid::blockers(const Vec2& start, const Vec2& goal, const RouteObstacles& others) const {
  const std::vector<std::uint8_t>& toll = tolls(others);
  const int source = cell_of(start), target = cell_of(goal);
  const Search s = search(source, target, toll);
  if (!std::isfinite(s.cost[static_cast<std::size_t>(target)])) return {};
  std::vector<int> route;
  for (int k = target; k != -1; k = s.parent[static_cast<std::size_t>(k)]) route.push_back(k);
  std::reverse(route.begin(), route.end());
  std::vector<int> passed;
  for (int k : route) {
    if (toll[static_cast<std::size_t>(k)] == 0) continue;
    for (std::size_t r = 0; r < others.centres.size(); ++r) {
      const int robot = static_cast<int>(r);
      if (in_toll(k, others, r) && std::find(passed.begin(), passed.end(), robot) == passed.end())
        passed.push_back(robot);
    }
  }
  return passed;
}

std::vector<Vec2> RouteGrid::route(const Vec2& start, const Vec2& goal, const RouteObstacles& others) const {
  const std::vector<std::uint8_t>& toll = tolls(others);
  const int source = cell_of(start), target = cell_of(goal);
  const Search s = search(source, target, toll);
  if (!std::isfinite(s.cost[static_cast<std::size_t>(target)])) return {};
  std::vector<Vec2> way{goal};
  for (int k = s.parent[static_cast<std::size_t>(target)]; k != -1 && k != source;
       k = s.parent[static_cast<std::size_t>(k)]) {
    if (toll[static_cast<std::size_t>(k)] != 0) return {};
    way.push_back(centre(k));
  }
  way.push_back(start);
  std::reverse(way.begin(), way.end());
  return way;
}

std::optional<Vec2> RouteGrid::aside(const Vec2& from, const std::vector<Vec2>& way, double clearance,
                                     const RouteObstacles& others, double max_route_m) const {
  const std::vector<std::uint8_t>& toll = tolls(others);
  const auto off_the_way = [&](int k) {
    if (toll[static_cast<std::size_t>(k)] != 0 || !free(k % width_, k / width_)) return false;
    const Vec2 c = centre(k);
    return std::all_of(way.begin(), way.end(), [&](const Vec2& p) { return (c - p).norm() >= clearance; });
  };
  const Search s = search(cell_of(from), -1, toll, off_the_way);
  if (s.stopped < 0 || !(s.cost[static_cast<std::size_t>(s.stopped)] <= max_route_m)) return std::nullopt;
  return centre(s.stopped);
}

RouteDistance RouteGrid::distance_field(const Vec2& goal, const RouteObstacles& others) const {
  const Search s = search(cell_of(goal), -1, tolls(others));
  RouteDistance field;
  field.workspace_ = workspace_;
  field.cell_m_ = cell_m_;
  field.width_ = width_;
  field.height_ = height_;
  field.cost_.assign(s.cost.begin(), s.cost.end());  // float: half the memory, centimetres are plenty here
  return field;
}

double RouteDistance::at(const Vec2& p) const {
  const Vec2 f = (p - workspace_.min) / cell_m_;
  const int ci = static_cast<int>(std::floor(f.x())), cj = static_cast<int>(std::floor(f.y()));
  double best = std::numeric_limits<double>::infinity();
  for (int j = std::max(0, cj - 1); j <= std::min(height_ - 1, cj + 1); ++j) {
    for (int i = std::max(0, ci - 1); i <= std::min(width_ - 1, ci + 1); ++i) {
      const double c = static_cast<double>(cost_[static_cast<std::size_t>(j * width_ + i)]);
      if (std::isfinite(c)) best = std::min(best, c + (p - workspace_.min - cell_m_ * Vec2(i + 0.5, j + 0.5)).norm());
    }
  }
  return best;
}

}  // namespace certnav
