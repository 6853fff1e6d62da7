#pragma once
// Concurrent escapes (DESIGN §2): at a deadlock of many robots, escapes that do not meet run at the same
// time instead of one after another while everyone else holds station (100 robots on the Stata loop: 92
// escapes in turn, 15 009 s simulated). The escapes are joined into one joint path on which each keeps
// its own timing (so it lasts as long as the longest); two escapes keep apart when every robot of one
// keeps the planner's pair clearance r_a + r_b + 2τ from every robot of the other at every instant of
// that timing — far apart, or one through a corridor before the other comes. The joint path is certified
// as a whole like every plan (certify_tube: the pairs across the escapes included) before it runs.
// Nothing here is trusted by the certificate: `parts_keep_apart` only picks the escapes worth joining.

#include "certnav/lib/types.hpp"
#include "certnav/planner/escape_planner.hpp"

#include <optional>
#include <vector>

namespace certnav {

/// \brief An escape's robots and their joint path (path[k][m]: robot moving[m] at waypoint k), and when it
/// starts on the joint clock (`start`, in metres of the longest displacement: timed_path.hpp), its robots
/// holding their first waypoint until then: one robot through a door after another has gone through it.
struct EscapePart {
  std::vector<int> moving;
  std::vector<std::vector<Vec2>> path;
  double start = 0.0;
};

/// \brief The parts as one joint path, all moving at once, each on its own timing: the joint waypoints are
/// every part's waypoints in time (timed_path.hpp: a segment lasts in proportion to its longest
/// displacement), a part's segment split where another part has a waypoint (the piece f of the way along
/// it, which its quintic then takes f of the segment's time: the part reaches its own waypoints when it
/// would alone, coming to rest at the split points too), a part that has not started holding its first
/// waypoint and one that has ended its last. The joint path lasts as long as the longest part, and every robot sweeps
/// its part's straight segments (split points interpolated in floating point: the joint certificate is of the joint
/// path). \pre the parts' robots are distinct and every path is non-empty.
EscapePart join(const std::vector<EscapePart>& parts);

/// \brief Whether on `joint`, the joint path of `parts` (join), every robot of one part keeps its radius, the
/// other's and 2τ (plus `slack_m`) from every robot of another part at every instant of the shared
/// timing (per joint segment, the closed-form minimum of tube_certificate.hpp). Floating point, with the
/// slack to spare: the certificate of the joint path decides exactly. The pairs within a part are its
/// own plan's.
bool parts_keep_apart(const std::vector<EscapePart>& parts, const EscapePart& joint, const std::vector<double>& radii,
                      double tau_m, double slack_m);

/// \brief When the last of `parts` ends, on the joint clock (its start and its own segments' longest
/// displacements): the joint path's duration is 15/8 of it over the speed (timed_path.hpp).
double clock_end(const std::vector<EscapePart>& parts);

/// \brief `part` with the earliest start at which it keeps apart (parts_keep_apart) from `parts` beside it:
/// at once, else the first of the joint path's waypoint times (when one of the others reaches a waypoint:
/// through a door, past a junction), up to their end; nothing when it meets them however late it starts.
/// A later start lengthens the joint path by no more than the delay, and saves the deadlock that running
/// the part alone after the others would wait for.
std::optional<EscapePart> start_apart(const std::vector<EscapePart>& parts, EscapePart part,
                                      const std::vector<double>& radii, double tau_m, double slack_m);

/// \brief Whether the joint path's end is one the field can take over from, as every route plan's end must
/// be (progress, and clear of every barrier) — with the other parts' robots where they end, not where they
/// stood when each part was planned. `problem.moving` is `joint.moving`.
bool joint_end_accepted(const EscapeProblem& problem, const EscapePart& joint);

}  // namespace certnav
