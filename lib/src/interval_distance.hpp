#pragma once
// Interval-arithmetic enclosures of squared distances, shared by the exact-geometry translation units
// (obstacle_geometry.cpp, cover_certifier.cpp). Callers hold CGAL::Interval_nt<false>::Protector.

#include "certnav/lib/types.hpp"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <utility>

namespace certnav::detail {

// Rigorous enclosure of the squared distance from p to segment [a, b] in interval arithmetic (the
// caller holds the rounding-mode protector). The distance to the supporting line is a lower bound
// everywhere; the endpoint distances are upper bounds, and exact values where the projection
// provably falls outside the segment.
inline std::pair<double, double> squared_distance_enclosure(const Vec2& p, const Segment& s) {
  using I = CGAL::Interval_nt<false>;
  const I px(p.x()), py(p.y()), ax(s.a.x()), ay(s.a.y()), bx(s.b.x()), by(s.b.y());
  const I dxa = px - ax, dya = py - ay, dxb = px - bx, dyb = py - by;
  const I to_a = dxa * dxa + dya * dya;
  const I to_b = dxb * dxb + dyb * dyb;
  const I ux = bx - ax, uy = by - ay;
  const I length2 = ux * ux + uy * uy;
  const I dot = dxa * ux + dya * uy;
  if (dot.sup() < 0.0) return {to_a.inf(), to_a.sup()};
  if ((dot - length2).inf() > 0.0) return {to_b.inf(), to_b.sup()};
  const I perp = to_a - dot * dot / length2;
  const double lower = std::max(0.0, perp.inf());
  double upper = std::min(to_a.sup(), to_b.sup());
  if (dot.inf() >= 0.0 && (dot - length2).sup() <= 0.0) upper = std::min(upper, std::max(0.0, perp.sup()));
  return {std::min(lower, upper), upper};
}

}  // namespace certnav::detail
