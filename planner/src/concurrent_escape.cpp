#include "certnav/planner/concurrent_escape.hpp"

#include <algorithm>
#include <cmath>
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

namespace {

// A part's clock (timed_path.hpp: segment k lasts 15/8 · L_k / v, L_k its longest displacement), in metres
// of that longest displacement, so the same for every speed: clock[k] is when waypoint k is reached.
std::vector<double> clock_of(const EscapePart& p) {
  std::vector<double> clock{0.0};
  for (std::size_t k = 1; k < p.path.size(); ++k) {
    double longest = 0.0;
    for (std::size_t m = 0; m < p.moving.size(); ++m) longest = std::max(longest, (p.path[k][m] - p.path[k - 1][m]).norm());
    clock.push_back(clock.back() + longest);
  }
  return clock;
}

// The part's robots at clock time c: a waypoint itself where c is (within eps) one of its own times, else
// the point the same fraction along the segment (a piece of a segment of length f·L takes f·T: splitting
// a segment keeps its robots' timing, and the path's points are the same straight lines).
void append_at(const EscapePart& p, const std::vector<double>& clock, double c, double eps, std::vector<Vec2>& out) {
  const auto next = std::lower_bound(clock.begin(), clock.end(), c - eps);
  if (next == clock.end()) {
    out.insert(out.end(), p.path.back().begin(), p.path.back().end());
    return;
  }
  const auto k = static_cast<std::size_t>(next - clock.begin());
  if (std::fabs(*next - c) <= eps || k == 0) {
    out.insert(out.end(), p.path[k].begin(), p.path[k].end());
    return;
  }
  const double f = (c - clock[k - 1]) / (clock[k] - clock[k - 1]);
  for (std::size_t m = 0; m < p.moving.size(); ++m) out.push_back(p.path[k - 1][m] + f * (p.path[k][m] - p.path[k - 1][m]));
}

}  // namespace

EscapePart join(const std::vector<EscapePart>& parts) {
  EscapePart joint;
  std::vector<std::vector<double>> clocks;
  std::vector<double> breaks;
  double end = 0.0;
  for (const EscapePart& p : parts) {
    joint.moving.insert(joint.moving.end(), p.moving.begin(), p.moving.end());
    clocks.push_back(clock_of(p));
    breaks.insert(breaks.end(), clocks.back().begin(), clocks.back().end());
    end = std::max(end, clocks.back().back());
  }
  // Every part's waypoint times, those closer than eps merged (no segment of length zero between them).
  const double eps = 1e-9 * (1.0 + end);
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> times;
  for (double b : breaks) {
    if (times.empty() || b - times.back() > eps) times.push_back(b);
  }
  for (double c : times) {
    std::vector<Vec2> waypoint;
    for (std::size_t q = 0; q < parts.size(); ++q) append_at(parts[q], clocks[q], c, eps, waypoint);
    joint.path.push_back(std::move(waypoint));
  }
  return joint;
}

}  // namespace certnav
