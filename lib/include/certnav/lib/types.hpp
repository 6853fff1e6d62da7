#pragma once
// Common value types shared by every module: points, boxes, discs, polygons (all in metres, world frame).

#include <Eigen/Core>

#include <vector>

namespace certnav {

/// \brief A point or vector of the plane, metres in the world (map) frame.
using Vec2 = Eigen::Vector2d;

/// \brief An axis-aligned box [min, max] (metres).
struct Box {
  Vec2 min{0.0, 0.0};
  Vec2 max{0.0, 0.0};
  [[nodiscard]] bool contains(const Vec2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  /// \brief The disc of radius r at p lies inside (touching the boundary counts as inside).
  [[nodiscard]] bool contains(const Vec2& p, double r) const {
    return p.x() - r >= min.x() && p.x() + r <= max.x() && p.y() - r >= min.y() && p.y() + r <= max.y();
  }
  [[nodiscard]] Vec2 size() const { return max - min; }
};

/// \brief A closed disc {p : ‖p − center‖ ≤ radius_m}.
struct Disc {
  Vec2 center{0.0, 0.0};
  double radius_m = 0.0;
};

/// \brief A closed polygonal ring; the last vertex connects back to the first (not repeated).
using Ring = std::vector<Vec2>;

/// \brief A polygon with holes: `outer` counter-clockwise, every hole clockwise, so that walking any
/// ring in its stored order keeps the polygon (the obstacle) on the left.
struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
};

/// \brief A directed boundary segment a→b of the obstacle set, with the obstacle on its left.
struct Segment {
  Vec2 a{0.0, 0.0};
  Vec2 b{0.0, 0.0};
};

}  // namespace certnav
