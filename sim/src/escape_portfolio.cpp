// The escape portfolio (DESIGN §2), the hybrid's default planner: the attempts it makes at a deadlock
// before the paper's Alg. 2, cheapest first, each kind where it is strong. The attempts themselves are in
// escape_route_attempts.cpp, escape_make_way_attempts.cpp and escape_sampling_attempts.cpp.
#include "escape_attempts.hpp"

namespace certnav {
namespace {

// 1. a robot whose cheapest route passes no other robot (stuck on the walls alone, nearly every deadlock
//    of the floor plans) along its route straightened (route_escape.hpp), nearest goal first, and beside it
//    every other stuck robot's route escape that keeps apart from it; when such robots exist but none gets
//    a certified plan, Alg. 2, whose single-robot EST is at its best there;
// 2. each robot's route passing the others with only the planner's clearance (RouteObstacles::spare_m);
// 3. a robot whose route passes one robot alone: a make-way plan; then one whose route passes two or
//    three (a knot at a junction), those stepping aside in turn; last, where none of those found a place
//    off the route, side-steps.
// When every route passes other robots (a door, a junction, a corridor, a knot of robots), Alg. 2 would
// pay a whole MPTimeout for each subset that cannot move (four robots crossing a junction: eight
// single-robot calls, 29 s, before the pair that went); instead, cheap calls first:
// 4. every unarrived robot alone, at a glance (1/64 MPTimeout), with EST (in a field of posts a knot's
//    robots got theirs in a few hundred iterations, where RRT-Connect on the cluster of six timed out);
// 5. the clusters of robots in each other's way (deadlock_cluster.hpp, closed under "on my route"),
//    RRT-Connect to their goals within MPTimeout: a door swap or a corridor crossing is a narrow joint
//    space where RRT-Connect's iterations are cheap (six robots through a door: 1.2e4 of them);
// 6. the clusters again with several MPTimeouts (a 4-robot junction from its start: 1.4e6 iterations).
// Without route grids (route_cell_m = 0) only 4–6 run. Calls 4–6 take only a plan that reaches the
// goals (exact_only): a short search's approximate plan makes little progress and the next deadlock
// follows it at once (a GDC run with 15 robots spent its 3000 s on 40 such escapes); approximate escapes
// are left to Alg. 2's full budgets. Every subset they try is remembered with its budget
// (DeadlockView::tried), so Alg. 2 does not repeat it.
constexpr EscapeAttempt kPortfolio[] = {
    {"route escape", &route_escape},
    {"tight route", &tight_route},
    {"make-way for one", &make_way_for_one},
    {"make-way for two or three", &make_way_for_a_few},
    {"side-steps", &side_steps},
    {"glance", &glance},
    {"clusters", &clusters},
    {"clusters, longer", &clusters_longer},
    {"the paper's subsets", &paper_subsets},
};
// The paper's hybrid (`--planner est` or `rrt-connect`): Alg. 2 alone.
constexpr EscapeAttempt kPaper[] = {
    {"the paper's subsets", &paper_subsets},
};

}  // namespace

std::span<const EscapeAttempt> escape_attempts(const EscapeStrategy& strategy) {
  if (strategy.clusters_first) return kPortfolio;
  return kPaper;
}

}  // namespace certnav
