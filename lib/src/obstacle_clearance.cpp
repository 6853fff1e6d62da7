// The clearance queries of ObstacleGeometry that are compositions of its exact primitives (contains,
// boundary_distance, segment_distance, segments_near, distance_among), nothing more. They live apart from
// obstacle_geometry.cpp because they need no CGAL, and that translation unit is slow to compile.
#include "certnav/lib/obstacle_geometry.hpp"

#include "outward_rounding.hpp"

namespace certnav {

DistanceBound ObstacleGeometry::distance(const Vec2& p) const {
  if (contains(p)) return {0.0, 0.0, -1, -1};
  // Outside O, the nearest point of O lies on its boundary.
  return boundary_distance(p);
}

bool ObstacleGeometry::disc_clear(const Vec2& c, double reach_m) const {
  // A segment outside the box around c grown by reach_m is farther than reach_m (the box rounds outward).
  return distance_among(c, segments_near({c, c}, reach_m)).lower_m >= reach_m;
}

DistanceBound ObstacleGeometry::disc_clearance(const Disc& robot) const {
  DistanceBound d = distance(robot.center);
  d.lower_m = detail::down(d.lower_m - robot.radius_m);
  d.upper_m = detail::up(d.upper_m - robot.radius_m);
  return d;
}

DistanceBound ObstacleGeometry::swept_disc_clearance(const Vec2& a, const Vec2& b, double radius_m) const {
  DistanceBound d = segment_distance(a, b);
  d.lower_m = detail::down(d.lower_m - radius_m);
  d.upper_m = detail::up(d.upper_m - radius_m);
  return d;
}

}  // namespace certnav
