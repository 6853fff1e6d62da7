#pragma once
// Concurrent escapes (DESIGN §2): at a deadlock of many robots, escapes of robots far apart run at the
// same time instead of one after another while everyone else holds station (100 robots on the Stata
// loop: 92 escapes in turn, 15 009 s simulated). Two escapes are far apart when every robot of one keeps
// the planner's pair clearance r_a + r_b + 2τ from every robot of the other wherever each is along its
// path — the distance between their paths as point sets, so no timing of the two can bring them closer.
// The escapes are then joined into one joint path (each on its own timing, the longest one's duration),
// which is certified as a whole like every plan (certify_tube: the pairs across the
// escapes included) before it runs. Nothing here is trusted by the certificate: `apart` only picks the
// escapes worth joining.

#include "certnav/lib/types.hpp"

#include <vector>

namespace certnav {

/// \brief An escape's robots and their joint path (path[k][m]: robot moving[m] at waypoint k).
struct EscapePart {
  std::vector<int> moving;
  std::vector<std::vector<Vec2>> path;
};

/// \brief The least distance between the segments a–b and c–d (as point sets).
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// \brief Whether every robot of `p` stays farther than its radius, the other's and 2τ (plus `slack_m`)
/// from every robot of `q`, anywhere along both paths. Floating point, with the slack to spare: the
/// certificate of the joined path decides exactly.
bool apart(const EscapePart& p, const EscapePart& q, const std::vector<double>& radii, double tau_m, double slack_m);

/// \brief Whether robot `robot` standing at `at` is far enough from every path of `p` for an escape of it to
/// be apart from `p` at all (its path starts where it stands): the cheap test before planning it.
bool clear_of(const EscapePart& p, int robot, const Vec2& at, const std::vector<double>& radii, double tau_m, double slack_m);

/// \brief The parts as one joint path, all moving at once, each on its own timing: the joint waypoints are
/// every part's waypoints in time (timed_path.hpp: a segment lasts in proportion to its longest
/// displacement), a part's segment split where another part has a waypoint (the piece f of the way along
/// it, which its quintic then takes f of the segment's time: the part reaches its own waypoints when it
/// would alone, coming to rest at the split points too), a part that has ended holding its last
/// waypoint. The joint path lasts as long as the longest part, and every robot sweeps exactly its part's
/// straight segments. \pre the parts' robots are distinct and every path is non-empty.
EscapePart join(const std::vector<EscapePart>& parts);

}  // namespace certnav
