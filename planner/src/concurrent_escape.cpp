#include "certnav/planner/concurrent_escape.hpp"

#include <algorithm>
#include <cstddef>

namespace certnav {
namespace {

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// Whether the segments a–b and c–d cross properly (each one's ends strictly on both sides of the other's
// line); touching and collinear cases are left to the distances of the ends, which are then 0.
bool cross_properly(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0));
}

// A robot's path as the segments of its waypoints (one point: a segment of length zero).
template <class F>
bool every_segment(const std::vector<std::vector<Vec2>>& path, std::size_t slot, F&& f) {
  if (path.size() == 1) return f(path[0][slot], path[0][slot]);
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (!f(path[k - 1][slot], path[k][slot])) return false;
  }
  return true;
}

}  // namespace

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (cross_properly(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

bool apart(const EscapePart& p, const EscapePart& q, const std::vector<double>& radii, double tau_m, double slack_m) {
  for (std::size_t m = 0; m < p.moving.size(); ++m) {
    for (std::size_t n = 0; n < q.moving.size(); ++n) {
      const double need = radii[static_cast<std::size_t>(p.moving[m])] + radii[static_cast<std::size_t>(q.moving[n])] + 2.0 * tau_m + slack_m;
      const bool far = every_segment(p.path, m, [&](const Vec2& a, const Vec2& b) {
        return every_segment(q.path, n, [&](const Vec2& c, const Vec2& d) { return segment_distance(a, b, c, d) > need; });
      });
      if (!far) return false;
    }
  }
  return true;
}

bool clear_of(const EscapePart& p, int robot, const Vec2& at, const std::vector<double>& radii, double tau_m, double slack_m) {
  return apart(p, {{robot}, {{at}}}, radii, tau_m, slack_m);
}

EscapePart join(const std::vector<EscapePart>& parts) {
  EscapePart joint;
  std::size_t waypoints = 0;
  for (const EscapePart& p : parts) {
    joint.moving.insert(joint.moving.end(), p.moving.begin(), p.moving.end());
    waypoints = std::max(waypoints, p.path.size());
  }
  joint.path.resize(waypoints);
  for (std::size_t k = 0; k < waypoints; ++k) {
    for (const EscapePart& p : parts) {
      const std::vector<Vec2>& at = p.path[std::min(k, p.path.size() - 1)];
      joint.path[k].insert(joint.path[k].end(), at.begin(), at.end());
    }
  }
  return joint;
}

}  // namespace certnav
