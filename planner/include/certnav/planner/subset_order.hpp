#pragma once
// Lazy enumeration of robot subsets for escape planning (paper §II-B, Alg. 2): subsets of size k in
// order of increasing summed priority score, where unarrived robots score by their distance to goal and
// arrived robots come after all of them, nearest to an unarrived robot first. Every subset holds at least
// one unarrived robot (the paper adds arrived robots to unarrived ones; a subset of arrived robots alone,
// each within the goal tolerance, cannot make the progress an escape must make). Best-first over the
// lattice of k-combinations of the ranked robots: a subset is generated only when it is about to be
// tried, so C(N, k) lists are never built. Arrived robots known to stand in an unarrived robot's way
// (route_blockers.hpp) rank first among the arrived, in the order given.

#include "certnav/lib/types.hpp"

#include <functional>
#include <optional>
#include <queue>
#include <set>
#include <vector>

namespace certnav {

class SubsetOrder {
 public:
  /// \param positions, goals, arrived: the robots at the deadlock.
  /// \param blockers arrived robots in an unarrived robot's way, most urgent first: they rank before the
  /// other arrived robots (which follow by their distance to the nearest unarrived robot).
  SubsetOrder(const std::vector<Vec2>& positions, const std::vector<Vec2>& goals, const std::vector<bool>& arrived,
              std::size_t k, const std::vector<int>& blockers = {});

  /// \brief The next subset (robot indices, ascending), or nothing when every k-combination with an
  /// unarrived robot was produced.
  std::optional<std::vector<int>> next();

 private:
  struct Node {
    double score;
    std::vector<int> ranks;  // ascending positions in ranked_
    bool operator<(const Node& other) const {
      return score > other.score || (score == other.score && ranks > other.ranks);
    }
  };
  double score(const std::vector<int>& ranks) const;

  std::vector<int> ranked_;     // robot indices, best first
  std::vector<double> scores_;  // their scores
  int unarrived_ = 0;           // the unarrived robots are ranked_[0, unarrived_)
  std::priority_queue<Node> queue_;
  std::set<std::vector<int>> seen_;
};

/// \brief Alg. 2's schedule of planner calls at one deadlock: level k = NRobMP (from `initial_robots`)
/// with MPTimeout = initial_timeout_s · 2^(k − initial_robots). The paper's list at level k holds every
/// subset of *up to* k robots; certnav's offers, at each level after the first, the unarrived robots
/// alone again (with the doubled time: a robot that needs a long detour gets it before anyone else is
/// moved), then at most `per_level` subsets of exactly k robots in SubsetOrder's order (so that
/// larger subsets are reached at all). Lazy like SubsetOrder; ends after the level of all robots.
/// `blockers` (optional) names the arrived robots in the unarrived robots' way; it is asked once, when
/// the first level of subsets with more than one robot begins (most deadlocks end before).
class EscapeSchedule {
 public:
  struct Attempt {
    std::vector<int> robots;
    double time_limit_s;
  };
  EscapeSchedule(std::vector<Vec2> positions, std::vector<Vec2> goals, std::vector<bool> arrived,
                 std::size_t initial_robots, double initial_timeout_s, std::size_t per_level,
                 std::function<std::vector<int>()> blockers = {});

  std::optional<Attempt> next();

 private:
  std::vector<Vec2> positions_, goals_;
  std::vector<bool> arrived_;
  std::size_t per_level_;
  std::size_t first_level_;
  std::size_t level_;        // NRobMP
  bool singles_ = false;     // offering the unarrived robots alone again (levels after the first)
  std::size_t offered_ = 0;  // subsets of exactly level_ robots offered in this level
  double time_limit_s_;
  std::optional<SubsetOrder> order_;
  std::function<std::vector<int>()> blockers_of_;
  std::optional<std::vector<int>> blockers_;
};

}  // namespace certnav
