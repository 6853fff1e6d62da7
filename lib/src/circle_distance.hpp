#pragma once
// Distances to circle obstacles for obstacle_geometry.cpp (its private header: CGAL stays in that one
// translation unit). In interval arithmetic, the way Epeck's lazy kernel computes its interval
// approximation (the same functors of Simple_cartesian<Interval_nt<false>> on the same double points),
// without building a lazy number: the planner asks for them millions of times (a posts scene's
// RRT-Connect spent 60 µs per motion check allocating them). Where the interval computation cannot
// decide a branch, the exact kernel does it, as the lazy kernel would: the enclosures are the lazy
// kernel's, bit for bit. The rounding mode is switched only around the interval computation, as the
// lazy kernel does (the callers' square roots and outward roundings run to nearest, as before).

#include "certnav/lib/types.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace certnav::detail {

using IntervalKernel = CGAL::Simple_cartesian<CGAL::Interval_nt<false>>;
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;

inline IntervalKernel::Point_2 interval_point(const Vec2& p) { return {p.x(), p.y()}; }
inline ExactKernel::Point_2 exact_point(const Vec2& p) { return {p.x(), p.y()}; }

// A double-precision distance `approx` (of points whose coordinates are at most `scale` in magnitude) is
// within this of the real one: 1e-9 m plus 1e-12 relative, far more than its rounding.
inline double rounding_margin(double approx, double scale) { return 1e-9 + 1e-12 * (std::fabs(approx) + scale); }

// The obstacle's distance from a query, in double precision, certainly exceeds `bound` (an enclosure's
// upper end): the circle's enclosure could not change a minimum of enclosures (keep_min), so it is
// skipped before its interval computation and the result is the same to the bit.
inline bool certainly_beyond(double approx, double scale, double bound) {
  return approx - rounding_margin(approx, scale) > bound;
}

inline double magnitude(const Vec2& p) { return std::max(std::fabs(p.x()), std::fabs(p.y())); }

// min over s in [0, 1] of ‖p − (a + s(b − a))‖ in double precision.
inline double approx_point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + s * d - p).norm();
}

// ‖p − q‖² enclosed as the lazy kernel encloses it.
inline std::pair<double, double> squared_distance_interval(const Vec2& p, const Vec2& q) {
  const CGAL::Interval_nt<false>::Protector protect_rounding;
  return CGAL::squared_distance(interval_point(p), interval_point(q)).pair();
}

// dist(p, [a, b])² enclosed as the lazy kernel encloses it (exactly where the intervals cannot decide
// on which side of the segment's ends p projects).
inline std::pair<double, double> squared_distance_interval(const Vec2& p, const Vec2& a, const Vec2& b) {
  {
    const CGAL::Interval_nt<false>::Protector protect_rounding;
    try {
      return CGAL::squared_distance(interval_point(p), IntervalKernel::Segment_2(interval_point(a), interval_point(b)))
          .pair();
    } catch (const CGAL::Uncertain_conversion_exception&) {
      // undecided by intervals: exactly, below
    }
  }
  return CGAL::to_interval(
      CGAL::squared_distance(exact_point(p), ExactKernel::Segment_2(exact_point(a), exact_point(b))));
}

// p in the closed disc c. Far from the rim, double precision decides as the intervals would (a relative
// 1e-12 is a thousand times their width); near it, the intervals, and where they overlap, the exact kernel.
inline bool circle_contains(const Disc& c, const Vec2& p) {
  const double approx_d2 = (p - c.center).squaredNorm();
  const double approx_r2 = c.radius_m * c.radius_m;
  if (approx_d2 > approx_r2 * (1.0 + 1e-12)) return false;
  if (approx_d2 < approx_r2 * (1.0 - 1e-12)) return true;
  {
    const CGAL::Interval_nt<false>::Protector protect_rounding;
    const CGAL::Interval_nt<false> r(c.radius_m);
    const auto d2 = CGAL::squared_distance(interval_point(p), interval_point(c.center));
    const CGAL::Uncertain<bool> inside = d2 <= r * r;
    if (CGAL::is_certain(inside)) return CGAL::get_certain(inside);
  }
  const ExactKernel::FT r(c.radius_m);
  return CGAL::squared_distance(exact_point(p), exact_point(c.center)) <= r * r;
}

}  // namespace certnav::detail
