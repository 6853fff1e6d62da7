// Exact certification of a disc cover (DESIGN §1.5). Separate from the placement in disc_cover.cpp:
// it trusts nothing but the geometry's exact segments and the cover's claims.
#include "certnav/lib/disc_cover.hpp"

#include "interval_distance.hpp"
#include "outward_rounding.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>

#include <limits>

namespace certnav {
namespace {
using K = CGAL::Exact_predicates_exact_constructions_kernel;

// The exact split point a + (b − a)·i/n of a segment (rational coordinates).
K::Point_2 split_point(const Segment& s, int i, int n) {
  const K::FT t = K::FT(i) / K::FT(n);
  const K::FT ax(s.a.x()), ay(s.a.y()), bx(s.b.x()), by(s.b.y());
  return {ax + (bx - ax) * t, ay + (by - ay) * t};
}

using I = CGAL::Interval_nt<false>;  // rigorous interval arithmetic (needs the FPU protector in scope)

// Upper bound of the squared distance from p to segment s (the enclosure's upper end).
double squared_distance_upper(const Vec2& p, const Segment& s) {
  return detail::squared_distance_enclosure(p, s).second;
}

// Upper bound of the squared distance from p to a closed disc (a circular obstacle).
double squared_distance_upper(const Vec2& p, const Disc& c) {
  const I dx = I(p.x()) - I(c.center.x()), dy = I(p.y()) - I(c.center.y());
  const I gap = CGAL::sqrt(dx * dx + dy * dy) - I(c.radius_m);
  if (gap.sup() <= 0.0) return 0.0;
  return (I(gap.sup()) * I(gap.sup())).sup();
}

// Rigorous upper bound of sup_{p ∈ D} dist(p, O) by adaptive subdivision of D's bounding box. A box Q
// is settled when it misses D, lies inside O, or some single segment (or circle) is within ε of all
// four corners — dist(·, s) is convex, so its maximum over Q is at a corner. Boxes that stay unsettled
// down to `min_half` contribute their best corner bound, which then exceeds ε.
double subdivision_bound(const ObstacleGeometry& g, const Disc& d, double eps, double min_half, long max_boxes) {
  const double eps2 = (I(eps) * I(eps)).inf();
  const double r2 = (I(d.radius_m) * I(d.radius_m)).sup();
  double worst2 = 0.0;
  std::vector<Box> stack{Box{d.center.array() - d.radius_m, d.center.array() + d.radius_m}};
  long boxes = 0;
  while (!stack.empty()) {
    const Box q = stack.back();
    stack.pop_back();
    if (++boxes > max_boxes) return std::numeric_limits<double>::infinity();
    // Misses D? (a lower bound of dist(c, Q)² above r²)
    const double gx = std::max({0.0, (I(q.min.x()) - I(d.center.x())).inf(), (I(d.center.x()) - I(q.max.x())).inf()});
    const double gy = std::max({0.0, (I(q.min.y()) - I(d.center.y())).inf(), (I(d.center.y()) - I(q.max.y())).inf()});
    if ((I(gx) * I(gx) + I(gy) * I(gy)).inf() > r2) continue;
    const std::array<Vec2, 4> corners{q.min, Vec2{q.max.x(), q.min.y()}, q.max, Vec2{q.min.x(), q.max.y()}};
    double best = std::numeric_limits<double>::infinity();
    const auto consider = [&](const auto& feature) {
      double u = 0.0;
      for (const Vec2& v : corners) u = std::max(u, squared_distance_upper(v, feature));
      best = std::min(best, u);
    };
    for (int k : g.segments_near(q, eps)) {
      consider(g.segments()[static_cast<std::size_t>(k)]);
      if (best <= eps2) break;
    }
    for (const Disc& c : g.circles()) consider(c);
    if (best <= eps2) {
      worst2 = std::max(worst2, best);
      continue;
    }
    if (g.box_inside(q)) continue;
    const double half = 0.5 * std::max(q.size().x(), q.size().y());
    if (half < min_half) {
      worst2 = std::max(worst2, best);
      continue;
    }
    const Vec2 mid = 0.5 * (q.min + q.max);  // rounded, but children tile q exactly
    stack.push_back({q.min, mid});
    stack.push_back({{mid.x(), q.min.y()}, {q.max.x(), mid.y()}});
    stack.push_back({{q.min.x(), mid.y()}, {mid.x(), q.max.y()}});
    stack.push_back({mid, q.max});
  }
  return std::isfinite(worst2) ? CGAL::sqrt(I(worst2)).sup() : worst2;
}

bool in_disc(const K::Point_2& p, const Disc& d) {
  const K::FT r(d.radius_m);
  return CGAL::squared_distance(p, K::Point_2(d.center.x(), d.center.y())) <= r * r;
}
}  // namespace

CoverCertificate certify_disc_cover(const ObstacleGeometry& geometry, const DiscCover& cover) {
  CoverCertificate cert;
  const auto& segments = geometry.segments();
  cert.coverage_certified = true;
  const auto fail = [&](int s, int i, int disc, std::string reason) {
    if (!cert.coverage_certified) return;
    cert.coverage_certified = false;
    cert.failure = CoverFailure{s, i, disc, std::move(reason)};
  };
  if (cover.pieces_per_segment.size() != segments.size() || cover.first_piece.size() != segments.size()) {
    fail(-1, -1, -1, "the cover does not list pieces for every boundary segment");
    return cert;
  }

  // Coverage: every piece of every segment lies in the disc that claims it (both endpoints inside).
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const int n = cover.pieces_per_segment[s];
    if (n < 1) {
      fail(static_cast<int>(s), -1, -1, "segment split into no pieces");
      continue;
    }
    K::Point_2 start = split_point(segments[s], 0, n);
    for (int i = 0; i < n; ++i) {
      const K::Point_2 end = split_point(segments[s], i + 1, n);
      const std::size_t k = cover.first_piece[s] + static_cast<std::size_t>(i);
      const int disc = k < cover.piece_disc.size() ? cover.piece_disc[k] : -1;
      ++cert.pieces_checked;
      if (disc < 0 || static_cast<std::size_t>(disc) >= cover.discs.size()) {
        fail(static_cast<int>(s), i, disc, "no disc claims this piece");
      } else if (!in_disc(start, cover.discs[static_cast<std::size_t>(disc)]) ||
                 !in_disc(end, cover.discs[static_cast<std::size_t>(disc)])) {
        fail(static_cast<int>(s), i, disc, "an endpoint of the piece lies outside the disc that claims it");
      }
      start = end;
    }
  }

  // Error: sup_{p∈D} dist(p, O) ≤ r − depth(c) when c ∈ O (the inscribed disc B(c, depth) ⊆ O), else
  // ≤ r + dist(c, O); when that exceeds ε, the subdivision bound may still prove ≤ ε.
  cert.disc_bound_m.assign(cover.discs.size(), 0.0);
  const CGAL::Interval_nt<false>::Protector protect_rounding;
  for (std::size_t k = cover.exact_circle_count; k < cover.discs.size(); ++k) {
    const Disc& d = cover.discs[k];
    double bound = 0.0;
    if (geometry.contains(d.center)) {
      bound = std::max(0.0, detail::up(d.radius_m - geometry.boundary_distance(d.center).lower_m));
    } else {
      bound = detail::up(d.radius_m + geometry.distance(d.center).upper_m);
    }
    if (bound > cover.epsilon_m) {
      ++cert.subdivided_discs;
      bound = std::min(bound, subdivision_bound(geometry, d, cover.epsilon_m, cover.epsilon_m / 64.0, 200'000));
    }
    cert.disc_bound_m[k] = bound;
    if (cert.worst_disc < 0 || bound > cert.hausdorff_bound_m) {
      cert.hausdorff_bound_m = bound;
      cert.worst_disc = static_cast<int>(k);
    }
  }
  return cert;
}

}  // namespace certnav
