#include "certnav/planner/concurrent_escape.hpp"

#include "escape_solution.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace certnav {
namespace {

// A part's clock (timed_path.hpp: segment k lasts 15/8 · L_k / v, L_k its longest displacement), in metres
// of that longest displacement, so the same for every speed: clock[k] is when waypoint k is reached.
std::vector<double> clock_of(const EscapePart& p) {
  std::vector<double> clock{p.start};
  for (std::size_t k = 1; k < p.path.size(); ++k) {
    double longest = 0.0;
    for (std::size_t m = 0; m < p.moving.size(); ++m)
      longest = std::max(longest, (p.path[k][m] - p.path[k - 1][m]).norm());
    clock.push_back(clock.back() + longest);
  }
  return clock;
}

// The part's robots at clock time c: a waypoint itself where c is (within eps) one of its own times (the
// first before the part starts, the last after it has ended), else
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
  for (std::size_t m = 0; m < p.moving.size(); ++m)
    out.push_back(p.path[k - 1][m] + f * (p.path[k][m] - p.path[k - 1][m]));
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

bool parts_keep_apart(const std::vector<EscapePart>& parts, const EscapePart& joint, const std::vector<double>& radii,
                      double tau_m, double slack_m) {
  std::vector<std::size_t> part_of;  // the part of each slot of the joint path
  for (std::size_t q = 0; q < parts.size(); ++q) part_of.insert(part_of.end(), parts[q].moving.size(), q);
  const std::size_t slots = joint.moving.size();
  const std::size_t segments =
      std::max<std::size_t>(1, joint.path.size() - 1);  // (one waypoint: a segment of length zero)
  for (std::size_t k = 0; k < segments; ++k) {
    const std::vector<Vec2>& from = joint.path[k];
    const std::vector<Vec2>& to = joint.path[std::min(k + 1, joint.path.size() - 1)];
    for (std::size_t i = 0; i < slots; ++i) {
      for (std::size_t j = i + 1; j < slots; ++j) {
        if (part_of[i] == part_of[j]) continue;
        // d(s) = p + s·q over the segment's shared parameter s ∈ [0, 1] (tube_certificate.hpp)
        const Vec2 p = from[i] - from[j], q = (to[i] - from[i]) - (to[j] - from[j]);
        const double qq = q.squaredNorm();
        const double s = qq > 0.0 ? std::clamp(-p.dot(q) / qq, 0.0, 1.0) : 0.0;
        const double need = radii[static_cast<std::size_t>(joint.moving[i])] +
                            radii[static_cast<std::size_t>(joint.moving[j])] + 2.0 * tau_m + slack_m;
        if (!((p + s * q).norm() > need)) return false;
      }
    }
  }
  return true;
}

double clock_end(const std::vector<EscapePart>& parts) {
  double end = 0.0;
  for (const EscapePart& p : parts) end = std::max(end, clock_of(p).back());
  return end;
}

std::optional<EscapePart> start_apart(const std::vector<EscapePart>& parts, EscapePart part,
                                      const std::vector<double>& radii, double tau_m, double slack_m) {
  std::vector<EscapePart> with = parts;
  with.push_back(std::move(part));
  // at once, then the others' waypoint times in order (their joint path's own clock)
  const std::vector<double> starts = parts.empty() ? std::vector<double>{0.0} : clock_of(join(parts));
  for (double s : starts) {
    with.back().start = s;
    if (parts_keep_apart(with, join(with), radii, tau_m, slack_m)) return with.back();
  }
  return std::nullopt;
}

bool joint_end_accepted(const EscapeProblem& problem, const EscapePart& joint) {
  return !joint.path.empty() && detail::exact_end_accepted(problem, joint.path.back(), joint.path.front());
}

}  // namespace certnav
