// Exact certification of a disc cover (DESIGN §1.5). Separate from the placement in disc_cover.cpp:
// it trusts nothing but the geometry's exact segments and the cover's claims.
#include "certnav/lib/disc_cover.hpp"

#include "outward_rounding.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

namespace certnav {
namespace {
using K = CGAL::Exact_predicates_exact_constructions_kernel;

// The exact split point a + (b − a)·i/n of a segment (rational coordinates).
K::Point_2 split_point(const Segment& s, int i, int n) {
  const K::FT t = K::FT(i) / K::FT(n);
  const K::FT ax(s.a.x()), ay(s.a.y()), bx(s.b.x()), by(s.b.y());
  return {ax + (bx - ax) * t, ay + (by - ay) * t};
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

  // Error: sup_{p∈D} dist(p, O) ≤ r − depth(c) when c ∈ O, else ≤ r + dist(c, O).
  cert.disc_bound_m.assign(cover.discs.size(), 0.0);
  for (std::size_t k = cover.exact_circle_count; k < cover.discs.size(); ++k) {
    const Disc& d = cover.discs[k];
    double bound = 0.0;
    if (geometry.contains(d.center)) {
      bound = std::max(0.0, detail::up(d.radius_m - geometry.boundary_distance(d.center).lower_m));
    } else {
      bound = detail::up(d.radius_m + geometry.distance(d.center).upper_m);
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
