// One of the few translation units that include CGAL (compile cost: see DEPENDENCIES.md).
#include "certnav/lib/obstacle_geometry.hpp"

#include "circle_distance.hpp"
#include "interval_distance.hpp"
#include "outward_rounding.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/version.h>

#include <algorithm>
#include <array>
#include <limits>

namespace certnav {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
// CGAL 5.5's AABB tree is 3-D only: segments live in the plane z = 0.
using Approx = CGAL::Simple_cartesian<double>;
using ApproxSegments = std::vector<Approx::Segment_3>;
using Primitive = CGAL::AABB_segment_primitive<Approx, ApproxSegments::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Approx, Primitive>>;

constexpr double kInf = std::numeric_limits<double>::infinity();

Epick::Point_2 filtered(const Vec2& p) { return {p.x(), p.y()}; }

struct ExactRings {
  std::vector<Epick::Point_2> outer;
  std::vector<std::vector<Epick::Point_2>> holes;
};

// Keeps the obstacle on the left of every ring: outer counter-clockwise, holes clockwise.
void orient(Ring& ring, CGAL::Orientation wanted) {
  std::vector<Epick::Point_2> pts;
  for (const auto& p : ring) pts.push_back(filtered(p));
  if (CGAL::orientation_2(pts.begin(), pts.end(), Epick()) != wanted) std::reverse(ring.begin(), ring.end());
}

// Tightest enclosure over several: the minimum of reals is bracketed by the minima of the brackets.
void keep_min(DistanceBound& best, const DistanceBound& candidate) {
  if (candidate.upper_m < best.upper_m || (candidate.upper_m == best.upper_m && candidate.lower_m < best.lower_m)) {
    const double lower = std::min(best.lower_m, candidate.lower_m);
    best = candidate;
    best.lower_m = lower;
  } else {
    best.lower_m = std::min(best.lower_m, candidate.lower_m);
  }
}

}  // namespace

struct ObstacleGeometry::Impl {
  std::vector<Polygon> polygons;        // scene polygons first, then the map's (for output)
  std::size_t scene_polygon_count = 0;  // only these answer inside tests; the map's mask does the rest
  std::vector<ExactRings> rings;
  std::vector<Disc> circles;
  std::optional<MapObstacles> map;
  std::vector<Segment> segments;
  ApproxSegments approx_segments;
  Tree tree;
  Box bounds{{kInf, kInf}, {-kInf, -kInf}};

  void add_segment(const Vec2& a, const Vec2& b) {
    segments.push_back({a, b});
    approx_segments.emplace_back(Approx::Point_3(a.x(), a.y(), 0.0), Approx::Point_3(b.x(), b.y(), 0.0));
  }

  void grow(const Vec2& lo, const Vec2& hi) {
    bounds.min = bounds.min.cwiseMin(lo);
    bounds.max = bounds.max.cwiseMax(hi);
  }

  [[nodiscard]] bool raster_contains(const Vec2& p) const {
    const RasterMask& m = map->mask;
    if (p.x() < m.xs.front() || p.x() > m.xs.back() || p.y() < m.ys.front() || p.y() > m.ys.back()) return true;
    // Cells whose closed square holds p: one, or two per axis when p lies exactly on a grid line.
    const auto cells = [](const std::vector<double>& lines, double v, int count) {
      int i = static_cast<int>(std::upper_bound(lines.begin(), lines.end(), v) - lines.begin()) - 1;
      i = std::clamp(i, 0, count - 1);
      const bool on_line = lines[static_cast<std::size_t>(i)] == v && i > 0;
      return std::pair<int, int>{on_line ? i - 1 : i, i};
    };
    const auto [i0, i1] = cells(m.xs, p.x(), m.width);
    const auto [j0, j1] = cells(m.ys, p.y(), m.height);
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        if (m.obstacle_at(i, j)) return true;
      }
    }
    // A point on the window's top or right edge belongs to the last cells; handled by clamping.
    return false;
  }

  [[nodiscard]] bool polygon_contains(std::size_t k, const Vec2& p) const {
    const auto q = filtered(p);
    const ExactRings& r = rings[k];
    if (CGAL::bounded_side_2(r.outer.begin(), r.outer.end(), q, Epick()) == CGAL::ON_UNBOUNDED_SIDE) return false;
    for (const auto& hole : r.holes) {
      if (CGAL::bounded_side_2(hole.begin(), hole.end(), q, Epick()) == CGAL::ON_BOUNDED_SIDE) return false;
    }
    return true;
  }

  static Approx::Iso_cuboid_3 box_around(const Vec2& lo, const Vec2& hi, double radius) {
    // Outward by a relative 2^-40 plus 1e-9 of the coordinates' magnitude, far more than the rounding of
    // the tree's double-precision box tests, so that a candidate is never excluded.
    const double magnitude =
        std::max({1.0, std::fabs(lo.x()), std::fabs(lo.y()), std::fabs(hi.x()), std::fabs(hi.y())});
    const double r = detail::up(radius * (1.0 + 0x1p-40) + 1e-9 * magnitude);
    return {Approx::Point_3(detail::down(lo.x() - r), detail::down(lo.y() - r), -1.0),
            Approx::Point_3(detail::up(hi.x() + r), detail::up(hi.y() + r), 1.0)};
  }

  // Interval arithmetic, not exact constructions: the minimum of reals is enclosed by the minima of
  // their enclosures, so no comparison ever needs to be decided exactly (and no GMP number is built).
  [[nodiscard]] DistanceBound segments_boundary_distance(const Vec2& p) const {
    DistanceBound best{kInf, kInf, -1, -1};
    if (segments.empty()) return best;
    const CGAL::Interval_nt<false>::Protector protect_rounding;
    const auto hint = tree.closest_point_and_primitive(Approx::Point_3(p.x(), p.y(), 0.0));
    const auto hint_index = static_cast<std::size_t>(hint.second - approx_segments.begin());
    const double reach = detail::sqrt_enclosure(detail::squared_distance_enclosure(p, segments[hint_index])).second;
    std::vector<Primitive::Id> hits;
    tree.all_intersected_primitives(box_around(p, p, reach), std::back_inserter(hits));
    std::pair<double, double> d2{kInf, kInf};
    for (const auto& id : hits) {
      const auto index = static_cast<std::size_t>(id - approx_segments.begin());
      const auto e = detail::squared_distance_enclosure(p, segments[index]);
      if (e.second < d2.second) best.segment = static_cast<int>(index);
      d2 = {std::min(d2.first, e.first), std::min(d2.second, e.second)};
    }
    const auto [lo, hi] = detail::sqrt_enclosure(d2);
    best.lower_m = lo;
    best.upper_m = hi;
    return best;
  }

  // dist([a, b], O) for a and b outside O, searching only the segments `hits` (in the tree's order, which
  // fixes the witness among equal distances) and every circle. Two segments that do not cross are as
  // far apart as the nearest endpoint is from the other segment; crossing is decided by an exact
  // predicate, the distances enclosed by intervals (the minimum of the enclosures encloses the minimum:
  // no exact comparison, no GMP number).
  [[nodiscard]] DistanceBound path_distance_among(const Vec2& a, const Vec2& b,
                                                  const std::vector<Primitive::Id>& hits) const {
    DistanceBound best{kInf, kInf, -1, -1};
    if (!hits.empty()) {
      const Epick::Segment_2 path_f(filtered(a), filtered(b));
      const CGAL::Interval_nt<false>::Protector protect_rounding;
      std::pair<double, double> d2{kInf, kInf};
      for (const auto& id : hits) {
        const auto k = static_cast<std::size_t>(id - approx_segments.begin());
        const Segment& s = segments[k];
        std::pair<double, double> e{0.0, 0.0};
        if (a == b) {
          // a robot holding still for a segment (one robot of a joint plan moving at a time): a point, whose
          // "segment" is degenerate — CGAL calls every point collinear with it, and the enclosures
          // below divide by its zero length
          e = detail::squared_distance_enclosure(a, s);
        } else if (!CGAL::do_intersect(path_f, Epick::Segment_2(filtered(s.a), filtered(s.b)))) {
          e = {kInf, kInf};
          for (const auto& candidate :
               {detail::squared_distance_enclosure(a, s), detail::squared_distance_enclosure(b, s),
                detail::squared_distance_enclosure(s.a, {a, b}), detail::squared_distance_enclosure(s.b, {a, b})}) {
            e = {std::min(e.first, candidate.first), std::min(e.second, candidate.second)};
          }
        }
        if (e.second < d2.second) best.segment = static_cast<int>(k);
        d2 = {std::min(d2.first, e.first), std::min(d2.second, e.second)};
      }
      const auto [lo, hi] = detail::sqrt_enclosure(d2);
      best.lower_m = lo;
      best.upper_m = hi;
    }
    if (!circles.empty()) {
      const double scale = std::max(detail::magnitude(a), detail::magnitude(b));
      for (std::size_t k = 0; k < circles.size(); ++k) {
        const Disc& c = circles[k];
        const double approx = detail::approx_point_segment(c.center, a, b) - c.radius_m;
        if (detail::certainly_beyond(approx, scale + detail::magnitude(c.center) + c.radius_m, best.upper_m)) continue;
        const auto [lo, hi] = detail::sqrt_enclosure(detail::squared_distance_interval(c.center, a, b));
        keep_min(best, {std::max(0.0, detail::down(lo - c.radius_m)), std::max(0.0, detail::up(hi - c.radius_m)), -1,
                        static_cast<int>(k)});
      }
    }
    return best;
  }
};

ObstacleGeometry::ObstacleGeometry(std::vector<Polygon> polygons, std::vector<Disc> circles,
                                   std::optional<MapObstacles> map)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene_polygon_count = polygons.size();
  for (Polygon& polygon : polygons) {
    orient(polygon.outer, CGAL::COUNTERCLOCKWISE);
    for (Ring& hole : polygon.holes) orient(hole, CGAL::CLOCKWISE);
    ExactRings rings;
    for (const auto& p : polygon.outer) rings.outer.push_back(filtered(p));
    for (const Ring& hole : polygon.holes) {
      rings.holes.emplace_back();
      for (const auto& p : hole) rings.holes.back().push_back(filtered(p));
    }
    m.rings.push_back(std::move(rings));
    const auto add_ring = [&](const Ring& ring) {
      for (std::size_t k = 0; k < ring.size(); ++k) {
        m.add_segment(ring[k], ring[(k + 1) % ring.size()]);
        m.grow(ring[k], ring[k]);
      }
    };
    add_ring(polygon.outer);
    for (const Ring& hole : polygon.holes) add_ring(hole);
  }
  m.polygons = std::move(polygons);
  for (const Disc& c : circles) {
    m.grow(c.center.array() - c.radius_m, c.center.array() + c.radius_m);
  }
  m.circles = std::move(circles);
  if (map) {
    for (const Segment& s : map->segments) m.add_segment(s.a, s.b);
    const Box b = map->mask.bounds();
    m.grow(b.min, b.max);
    m.polygons.insert(m.polygons.end(), map->polygons.begin(), map->polygons.end());
    m.map = std::move(map);
  }
  if (!m.approx_segments.empty()) {
    m.tree.insert(m.approx_segments.begin(), m.approx_segments.end());
    m.tree.build();
    m.tree.accelerate_distance_queries();
  }
}

ObstacleGeometry::~ObstacleGeometry() = default;
ObstacleGeometry::ObstacleGeometry(ObstacleGeometry&&) noexcept = default;
ObstacleGeometry& ObstacleGeometry::operator=(ObstacleGeometry&&) noexcept = default;

bool ObstacleGeometry::contains(const Vec2& p) const {
  const Impl& m = *impl_;
  if (m.map && m.raster_contains(p)) return true;
  for (std::size_t k = 0; k < m.scene_polygon_count; ++k) {
    if (m.polygon_contains(k, p)) return true;
  }
  return std::any_of(m.circles.begin(), m.circles.end(), [&](const Disc& c) { return detail::circle_contains(c, p); });
}

DistanceBound ObstacleGeometry::boundary_distance(const Vec2& p) const {
  const Impl& m = *impl_;
  DistanceBound best = m.segments_boundary_distance(p);
  for (std::size_t k = 0; k < m.circles.size(); ++k) {
    const Disc& c = m.circles[k];
    const double approx = std::fabs((p - c.center).norm() - c.radius_m);
    if (detail::certainly_beyond(approx, detail::magnitude(p) + detail::magnitude(c.center) + c.radius_m, best.upper_m))
      continue;
    const auto [lo, hi] = detail::sqrt_enclosure(detail::squared_distance_interval(p, c.center));
    // |‖p − c‖ − r| from the enclosure [lo, hi] of ‖p − c‖.
    const double a = detail::down(lo - c.radius_m);
    const double b = detail::up(hi - c.radius_m);
    DistanceBound rim{0.0, std::max(std::fabs(a), std::fabs(b)), -1, static_cast<int>(k)};
    if (a > 0.0) rim.lower_m = a;
    if (b < 0.0) rim.lower_m = -b;
    keep_min(best, rim);
  }
  return best;
}

double ObstacleGeometry::approx_boundary_distance(const Vec2& p) const {
  const Impl& m = *impl_;
  double best = kInf;
  if (!m.approx_segments.empty()) {
    best = std::sqrt(m.tree.squared_distance(Approx::Point_3(p.x(), p.y(), 0.0)));
  }
  for (const Disc& c : m.circles) best = std::min(best, std::fabs((p - c.center).norm() - c.radius_m));
  return best;
}

DistanceBound ObstacleGeometry::segment_distance(const Vec2& a, const Vec2& b) const {
  if (contains(a) || contains(b)) return {0.0, 0.0, -1, -1};
  const Impl& m = *impl_;
  std::vector<Primitive::Id> hits;
  if (!m.segments.empty()) {
    // Any obstacle point within min(dist(a), dist(b)) of the path lies in the path's box so expanded.
    const double reach = std::min(distance(a).upper_m, distance(b).upper_m);
    m.tree.all_intersected_primitives(Impl::box_around(a.cwiseMin(b), a.cwiseMax(b), reach), std::back_inserter(hits));
  }
  return m.path_distance_among(a, b, hits);
}

bool ObstacleGeometry::quick_crossing(const Vec2& a, const Vec2& b) const {
  const Impl& m = *impl_;
  if (contains(a) || contains(b)) return true;
  if (a == b) return false;  // (holding still crosses nothing; a degenerate segment is collinear with everything)
  if (!m.segments.empty() &&
      m.tree.do_intersect(Approx::Segment_3(Approx::Point_3(a.x(), a.y(), 0.0), Approx::Point_3(b.x(), b.y(), 0.0)))) {
    return true;
  }
  for (const Disc& c : m.circles) {
    const Vec2 d = b - a;
    const double t = d.squaredNorm() > 0.0 ? std::clamp((c.center - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    if ((a + t * d - c.center).norm() <= c.radius_m) return true;
  }
  return false;
}

bool ObstacleGeometry::swept_clear(const Vec2& a, const Vec2& b, double reach_m) const {
  if (contains(a) || contains(b)) return false;
  const Impl& m = *impl_;
  std::vector<Primitive::Id> hits;
  if (!m.segments.empty()) {
    m.tree.all_intersected_primitives(Impl::box_around(a.cwiseMin(b), a.cwiseMax(b), reach_m),
                                      std::back_inserter(hits));
  }
  return m.path_distance_among(a, b, hits).lower_m >= reach_m;
}

std::vector<int> ObstacleGeometry::segments_near(const Box& b, double margin_m) const {
  const Impl& m = *impl_;
  std::vector<int> out;
  if (m.segments.empty()) return out;
  std::vector<Primitive::Id> hits;
  m.tree.all_intersected_primitives(Impl::box_around(b.min, b.max, margin_m), std::back_inserter(hits));
  out.reserve(hits.size());
  for (const auto& id : hits) out.push_back(static_cast<int>(id - m.approx_segments.begin()));
  std::sort(out.begin(), out.end());
  return out;
}

DistanceBound ObstacleGeometry::distance_among(const Vec2& p, const std::vector<int>& candidates) const {
  if (contains(p)) return {0.0, 0.0, -1, -1};
  const Impl& m = *impl_;
  DistanceBound best{kInf, kInf, -1, -1};
  {
    const CGAL::Interval_nt<false>::Protector protect_rounding;
    std::pair<double, double> d2{kInf, kInf};
    for (int k : candidates) {
      const auto e = detail::squared_distance_enclosure(p, m.segments[static_cast<std::size_t>(k)]);
      if (e.second < d2.second) best.segment = k;
      d2 = {std::min(d2.first, e.first), std::min(d2.second, e.second)};
    }
    const auto [lo, hi] = detail::sqrt_enclosure(d2);
    best.lower_m = lo;
    best.upper_m = hi;
  }
  for (std::size_t k = 0; k < m.circles.size(); ++k) {
    const Disc& c = m.circles[k];
    const double approx = (p - c.center).norm() - c.radius_m;
    if (detail::certainly_beyond(approx, detail::magnitude(p) + detail::magnitude(c.center) + c.radius_m, best.upper_m))
      continue;
    const auto [lo, hi] = detail::sqrt_enclosure(detail::squared_distance_interval(p, c.center));
    keep_min(best, {std::max(0.0, detail::down(lo - c.radius_m)), std::max(0.0, detail::up(hi - c.radius_m)), -1,
                    static_cast<int>(k)});
  }
  return best;
}

bool ObstacleGeometry::box_inside(const Box& b) const {
  const Impl& m = *impl_;
  const std::array<Vec2, 4> corners{b.min, Vec2{b.max.x(), b.min.y()}, b.max, Vec2{b.min.x(), b.max.y()}};
  for (const Disc& c : m.circles) {
    if (std::all_of(corners.begin(), corners.end(), [&](const Vec2& p) { return detail::circle_contains(c, p); }))
      return true;
  }
  if (!contains(0.5 * (b.min + b.max))) return false;
  // No boundary inside the box: candidate segments from the tree, decided by exact predicates.
  const Epick::Iso_rectangle_2 box(filtered(b.min), filtered(b.max));
  for (int k : segments_near(b, 0.0)) {
    const Segment& s = m.segments[static_cast<std::size_t>(k)];
    if (CGAL::do_intersect(Epick::Segment_2(filtered(s.a), filtered(s.b)), box)) return false;
  }
  for (const Disc& c : m.circles) {
    // The rim meets the box unless the box is wholly inside or wholly outside the circle; a box wholly
    // inside was handled above, so require it wholly outside: the nearest box point beyond the radius.
    const Vec2 nearest = c.center.cwiseMax(b.min).cwiseMin(b.max);
    if (detail::circle_contains(c, nearest)) return false;
  }
  return true;
}

const std::vector<Segment>& ObstacleGeometry::segments() const { return impl_->segments; }
const std::vector<Disc>& ObstacleGeometry::circles() const { return impl_->circles; }
const std::vector<Polygon>& ObstacleGeometry::polygons() const { return impl_->polygons; }
const std::optional<MapObstacles>& ObstacleGeometry::map() const { return impl_->map; }
Box ObstacleGeometry::bounds() const { return impl_->bounds; }

}  // namespace certnav

namespace certnav {
bool ring_is_simple(const Ring& ring) {
  std::vector<Epick::Point_2> pts;
  for (const auto& p : ring) pts.push_back(filtered(p));
  return pts.size() >= 3 && CGAL::is_simple_2(pts.begin(), pts.end(), Epick());
}
}  // namespace certnav

namespace certnav {
const char* cgal_version() { return CGAL_VERSION_STR; }
}  // namespace certnav
