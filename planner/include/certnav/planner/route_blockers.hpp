#pragma once
// Routes on a grid of the floor plan, for the escapes (never part of a certificate): two heuristics, and
// the route itself as the draft of a plan (route_escape.hpp):
//
// 1. Which arrived robots stand in a stuck robot's way (the "nearest arrived robots" of the paper's
//    subset heuristic, §II-B, measured along the way the stuck robot has to go rather than as the crow
//    flies). A floor plan's corridors make Euclidean nearness a poor guide: on Willow Garage a robot
//    parked 0.4 m off a 1.2 m corridor's centre line blocks everyone who has to pass it, while a robot
//    3 m away in a wide hall blocks no one, and the planner spent most of its time on pairs with robots
//    of the second kind (measured: 646 of 1021 s of a 20-seed sweep with 10 robots went to refused
//    pairs). The cheapest route, paying its length plus a prohibitive toll for every cell inside
//    another robot's disc (grown by the clearance the planner requires), passes robots only where no
//    way around them exists; the robots it passes, in order along it, are the blockers.
// 2. How far a robot still is from its goal along such a route (the route distance): what "closer to
//    the goals" means for an approximate escape. As the crow flies, a robot in a pocket beside its goal
//    (a parallel corridor, a room across a wall) is nearer than anywhere on the long way round, so an
//    approximate plan that went part of that way was refused or, worse, one that squeezed towards the
//    goal from the wrong side was taken.
//
// Free cells are decided by ObstacleGeometry::disc_clear at the cell centres (lazily, remembered), so
// a gap narrower than the grid can resolve may be missed: the blockers then keep the Euclidean order,
// and the route distance is infinite where no route exists (callers fall back to Euclidean).

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/types.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace certnav {

/// \brief The other robots a route must not pass: centres and how close a robot centre may come to
/// each (radii plus 2τ). Passing one with less than one grid cell to spare counts as passing through
/// it (EST seldom threads a centimetre gap past a parked robot).
struct RouteObstacles {
  std::vector<Vec2> centres;
  std::vector<double> reach_m;
  /// Room a route must keep beyond reach_m; negative: one grid cell (what a sampling planner needs to
  /// thread past). 0 for a route that is straightened and checked exactly (route_escape.hpp).
  double spare_m = -1.0;
};

/// \brief The route distance to one goal over the whole grid (see RouteGrid::distance_field).
class RouteDistance {
 public:
  /// \brief The route distance of p: over the free cells around p's, the least route distance of the
  /// cell plus the straight way from p to its centre; infinite when none reaches the goal.
  double at(const Vec2& p) const;

 private:
  friend class RouteGrid;
  Box workspace_;
  double cell_m_ = 1.0;
  int width_ = 0, height_ = 0;
  std::vector<float> cost_;
};

/// \brief How a route to one goal is searched. Both find a cheapest route; where several are equally
/// cheap they may pick different ones, so a run's planner keeps one for its records' sake.
enum class RouteSearch {
  kDijkstra,  ///< every cell nearer than the goal settled first (the paper-faithful hybrid's records)
  kAStar,     ///< guided by the octile distance to the goal (consistent: still a cheapest route), a
              ///< fraction of the cells settled on a large floor (the portfolio)
};

class RouteGrid {
 public:
  /// \param reach_m the clearance a robot centre needs from the obstacles (its radius + τ).
  /// \param cell_m the grid's cell size.
  /// \param search how blockers() and route() search (aside() and distance_field() have no single goal).
  RouteGrid(const ObstacleGeometry& geometry, const Box& workspace, double reach_m, double cell_m,
            RouteSearch search = RouteSearch::kDijkstra);

  /// \brief The number of cells of a grid over `workspace` with cells of `cell_m` (what it allocates per cell).
  static double cell_count(const Box& workspace, double cell_m);

  /// \brief The robots (indices into `others`) that the cheapest route from `start` to `goal` passes
  /// through, in order along the route. Empty when the route passes no robot or when no route exists.
  std::vector<int> blockers(const Vec2& start, const Vec2& goal, const RouteObstacles& others) const;

  /// \brief The cheapest route from `start` to `goal` when it passes none of `others`: `start`, the centres
  /// of the cells between, `goal` (a staircase of cell centres, for route_escape.hpp to straighten). Empty
  /// when no route exists or the cheapest one passes a robot.
  std::vector<Vec2> route(const Vec2& start, const Vec2& goal, const RouteObstacles& others) const;
  /// \brief The free cell nearest `from` along a route passing none of `others` whose centre keeps
  /// `clearance` from every point of `way` (a place to step aside to, off another robot's route), within
  /// `max_route_m` of route; none when there is no such cell.
  std::optional<Vec2> aside(const Vec2& from, const std::vector<Vec2>& way, double clearance,
                            const RouteObstacles& others, double max_route_m) const;
  /// \brief The cost of the cheapest route from every cell to `goal`: its length plus the toll of
  /// every cell it passes inside one of `others` (larger than any toll-free route, so that a route that
  /// must pass one robot is farther than any that need not).
  RouteDistance distance_field(const Vec2& goal, const RouteObstacles& others) const;

  /// \brief Cells tested against the obstacles so far (they are decided lazily and remembered).
  std::size_t cells_tested() const { return tested_; }

 private:
  /// A search's result: views of the grid's scratch, valid until the next search.
  struct Search {
    const std::vector<double>& cost;
    const std::vector<int>& parent;
    int stopped = -1;  ///< the settled cell at which `stop` ended the search
  };
  bool free(int i, int j) const;
  int index(int i, int j) const { return j * width_ + i; }
  int cell_of(const Vec2& p) const;
  Vec2 centre(int k) const;
  /// 1 for the cells inside one of `others` (grown by the room to spare); the grid's scratch, valid until
  /// the next call.
  const std::vector<std::uint8_t>& tolls(const RouteObstacles& others) const;
  bool in_toll(int k, const RouteObstacles& others, std::size_t r) const;
  /// Dijkstra (A* towards `target` with RouteSearch::kAStar) from `source` over the free cells (and
  /// `source`, `target` themselves), stopping when `target` (−1: none) is settled, or the first settled
  /// cell `stop` accepts (when given).
  Search search(int source, int target, const std::vector<std::uint8_t>& toll,
                const std::function<bool(int)>& stop = {}) const;

  const ObstacleGeometry* geometry_;
  Box workspace_;
  double reach_m_, cell_m_;
  RouteSearch search_;
  int width_ = 0, height_ = 0;
  mutable std::vector<std::int8_t> free_;  // −1 undecided, 0 blocked, 1 free
  mutable std::size_t tested_ = 0;
  // Scratch reused by every search (a grid is used by one thread): costs, parents and the cells written.
  mutable std::vector<double> cost_;
  mutable std::vector<int> parent_;
  mutable std::vector<int> touched_;
  mutable std::vector<std::uint8_t> toll_;
  mutable std::vector<int> toll_cells_;
};

}  // namespace certnav
