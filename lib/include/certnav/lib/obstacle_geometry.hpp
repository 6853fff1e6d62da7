#pragma once
// Exact geometry of the obstacle set O: inside tests and clearances computed with
// CGAL's exact predicates and exact constructions (Epeck), behind this CGAL-free header.
//
// O is the union of closed polygons with holes, closed discs ("circles" of a scene) and, for map
// scenes, the closed obstacle cells of a raster mask (whose traced boundary supplies segments).
// Distances are returned as rigorous enclosures [lower_m, upper_m] of the exact real value: the
// squared distance is computed exactly (a rational number for polygons), then bracketed and
// square-rooted with outward rounding. Nearest-segment search uses an AABB tree in doubles, and the
// exact minimum is then taken over every segment whose box can be within the candidate distance.

#include "certnav/lib/map_obstacles.hpp"
#include "certnav/lib/types.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace certnav {

/// \brief A rigorous enclosure lower_m ≤ d ≤ upper_m of an exact distance d, with its witness.
struct DistanceBound {
  double lower_m = 0.0;
  double upper_m = 0.0;
  int segment = -1;  ///< index into segments() of the nearest boundary segment, or −1
  int circle = -1;   ///< index into circles() of the nearest circle, or −1
};

class ObstacleGeometry {
 public:
  /// \param polygons scene polygons (outer CCW, holes CW; simple rings).
  /// \param circles scene circular obstacles.
  /// \param map the obstacles imported from a map, if any (its mask answers inside tests).
  ObstacleGeometry(std::vector<Polygon> polygons, std::vector<Disc> circles, std::optional<MapObstacles> map);
  ~ObstacleGeometry();
  ObstacleGeometry(ObstacleGeometry&&) noexcept;
  ObstacleGeometry& operator=(ObstacleGeometry&&) noexcept;
  ObstacleGeometry(const ObstacleGeometry&) = delete;
  ObstacleGeometry& operator=(const ObstacleGeometry&) = delete;

  /// \brief Exact: is p in the closed obstacle set? Points outside a map's window count as inside.
  [[nodiscard]] bool contains(const Vec2& p) const;

  /// \brief dist(p, O), 0 when p ∈ O.
  [[nodiscard]] DistanceBound distance(const Vec2& p) const;

  /// \brief Distance from p to the boundary ∂O (the segments and the circles' rims), wherever p is.
  /// For p ∈ O this is the depth of p: the disc of that radius around p lies in O.
  [[nodiscard]] DistanceBound boundary_distance(const Vec2& p) const;

  /// \brief Fast double-precision boundary distance (segments and rims), for heuristics only.
  [[nodiscard]] double approx_boundary_distance(const Vec2& p) const;

  /// \brief dist([a, b], O): the clearance of a point moving along the segment, 0 if it touches O.
  [[nodiscard]] DistanceBound segment_distance(const Vec2& a, const Vec2& b) const;

  /// \brief Fast test (double precision) that [a, b] crosses a boundary segment or circle rim, or starts
  /// inside O: for rejecting motions early. A rounding error can only make it say "crosses" wrongly, which
  /// costs a valid motion, never admits an invalid one — callers still prove what it lets through.
  [[nodiscard]] bool quick_crossing(const Vec2& a, const Vec2& b) const;

  /// \brief Proven dist(c, O) ≥ reach_m (false when not proven): the planner's validity test. Only the
  /// segments whose boxes come within reach_m are examined, so it is much cheaper than distance().
  [[nodiscard]] bool disc_clear(const Vec2& c, double reach_m) const;

  /// \brief Proven dist([a, b], O) ≥ reach_m (false when not proven): the planner's motion test, without
  /// the two point distances that segment_distance() needs to bound its search.
  [[nodiscard]] bool swept_clear(const Vec2& a, const Vec2& b, double reach_m) const;

  /// \brief Clearance of a robot disc: dist(center, O) − radius (negative means overlap).
  [[nodiscard]] DistanceBound disc_clearance(const Disc& robot) const;

  /// \brief Clearance of a disc swept along [a, b]: dist([a, b], O) − radius.
  [[nodiscard]] DistanceBound swept_disc_clearance(const Vec2& a, const Vec2& b, double radius_m) const;

  /// \brief Indices of every boundary segment that may come within `margin_m` of box `b` (a superset:
  /// callers test the candidates themselves).
  [[nodiscard]] std::vector<int> segments_near(const Box& b, double margin_m) const;

  /// \brief dist(p, O) like distance(), but searching only `candidates` (segment indices) and the
  /// circles. Rigorous when `candidates` holds every segment within dist(p, O) of p — the caller's
  /// promise (see ClearanceCache, which keeps such lists for moving robots).
  [[nodiscard]] DistanceBound distance_among(const Vec2& p, const std::vector<int>& candidates) const;

  /// \brief Exact: is the closed box b contained in O? (Its centre in O, and no part of the boundary
  /// — segment or circle rim — meets b; or b inside one circle.)
  [[nodiscard]] bool box_inside(const Box& b) const;

  [[nodiscard]] const std::vector<Segment>& segments() const;
  [[nodiscard]] const std::vector<Disc>& circles() const;
  /// \brief Every exact polygon: the scene's, then the map's (frame with holes, then islands).
  [[nodiscard]] const std::vector<Polygon>& polygons() const;
  [[nodiscard]] const std::optional<MapObstacles>& map() const;
  [[nodiscard]] Box bounds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace certnav

namespace certnav {
/// \brief Exact test that a ring is a simple polygon (no self-intersection, no repeated vertex).
bool ring_is_simple(const Ring& ring);

/// \brief The CGAL version certnav was built with (for the outputs' "versions").
const char* cgal_version();
}  // namespace certnav
