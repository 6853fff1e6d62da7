// ClearanceCache (clearance.hpp): the Verlet lists of the robots' obstacle clearances.
#include "certnav/analysis/clearance.hpp"
#include "robot_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace certnav {
namespace {

// Distance from p to the bounding box of segment s (0 inside), in double precision.
double box_distance(const Vec2& p, const Segment& s) {
  const Vec2 lo = s.a.cwiseMin(s.b), hi = s.a.cwiseMax(s.b);
  const double dx = std::max({0.0, lo.x() - p.x(), p.x() - hi.x()});
  const double dy = std::max({0.0, lo.y() - p.y(), p.y() - hi.y()});
  return std::sqrt(dx * dx + dy * dy);
}

// Distance from p to segment s, in double precision.
double approx_distance(const Vec2& p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - s.a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (s.a + t * d - p).norm();
}

double magnitude(const Vec2& p) { return std::max(std::fabs(p.x()), std::fabs(p.y())); }

}  // namespace

ClearanceCache::ClearanceCache(const ObstacleGeometry& geometry, std::size_t robots, double skin_m)
    : geometry_(geometry), skin_m_(skin_m), entries_(robots) {}

// Re-anchor at p: D from a full query, then every segment whose box comes within D + 2m, by box distance.
void ClearanceCache::anchor(Entry& e, const Vec2& p) const {
  const double reach = geometry_.distance(p).upper_m;
  const std::vector<Segment>& segments = geometry_.segments();
  e.anchor = p;
  e.by_reach.clear();
  e.scale = magnitude(p) + skin_m_;
  for (int k : geometry_.segments_near({p, p}, reach + 2.0 * skin_m_)) {
    const Segment& s = segments[static_cast<std::size_t>(k)];
    e.by_reach.emplace_back(box_distance(p, s), k);
    e.scale = std::max({e.scale, magnitude(s.a), magnitude(s.b)});
  }
  std::sort(e.by_reach.begin(), e.by_reach.end());
  e.witness = -1;
  e.valid = true;
}

// The prefix of the list that can hold the nearest segment (clearance.hpp), in segment order.
void ClearanceCache::shortlist(const Entry& e, const Vec2& p) {
  shortlist_.clear();
  if (e.by_reach.empty()) return;
  const std::vector<Segment>& segments = geometry_.segments();
  const int guess = e.witness >= 0 ? e.witness : e.by_reach.front().second;
  const double mu = 1e-6 * (1.0 + e.scale);
  const double nearest = approx_distance(p, segments[static_cast<std::size_t>(guess)]) + 2.0 * mu;
  const double limit = nearest + (p - e.anchor).norm();
  const bool whole = !std::isfinite(limit);  // (a position that is not finite: every segment, as before)
  for (const auto& [b, k] : e.by_reach) {
    if (whole) {
      shortlist_.push_back(k);
      continue;
    }
    if (!(b <= limit)) break;  // b_k − ‖p − p₀‖ bounds the box distance from p, and the list is sorted by b_k
    if (box_distance(p, segments[static_cast<std::size_t>(k)]) <= nearest) shortlist_.push_back(k);
  }
  std::sort(shortlist_.begin(), shortlist_.end());
}

ClearanceSnapshot ClearanceCache::measure(const std::vector<Vec2>& x, const std::vector<double>& radii) {
  ClearanceSnapshot c;
  c.obstacle_m.resize(x.size());
  c.obstacle_witness_segment.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    Entry& e = entries_[i];
    if (!e.valid || (x[i] - e.anchor).norm() > skin_m_) anchor(e, x[i]);
    shortlist(e, x[i]);
    DistanceBound d = geometry_.distance_among(x[i], shortlist_);
    if (d.segment >= 0) e.witness = d.segment;
    d.lower_m = std::nextafter(d.lower_m - radii[i], -std::numeric_limits<double>::infinity());
    c.obstacle_m[i] = d.lower_m;
    c.obstacle_witness_segment[i] = d.segment;
  }
  detail::robot_pairs(c, x, radii, sweep_);
  return c;
}

}  // namespace certnav
