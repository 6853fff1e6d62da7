#pragma once
// Certified disc approximation of the obstacles (DESIGN §1.5, paper §II-A1 "we approximate obstacle k
// by L_k spheres").
//
// Coverage ∂O ⊆ ∪_k D_k is proven, not sampled: every boundary segment is split into `count` equal
// pieces (split points are exact rationals a + (b − a)·i/count), and each piece is claimed by a disc
// that contains both of its endpoints — by convexity of the disc, the whole piece. The certifier
// re-checks every claim with exact arithmetic.
//
// Error h = sup_{p ∈ ∪D} dist(p, O) is bounded per disc, rigorously, in one of two ways:
//  * inscribed disc: if the centre c lies in O at depth δ = dist(c, ∂O), then B(c, δ) ⊆ O, so every
//    p ∈ D(c, r) has dist(p, O) ≤ ‖p − c‖ − δ ≤ r − δ;
//  * subdivision, when r − δ > ε (jagged scans: a disc may swallow 1-pixel notches and bumps and still
//    stay within ε of O): D's box is split until every piece misses D, lies in O, or has one boundary
//    segment within ε of its four corners (distance to a segment is convex: its maximum over a box is
//    at a corner). Interval arithmetic (CGAL::Interval_nt) makes every comparison rigorous.
// Placement gives each candidate centre c ∈ O the radius δ + ε (h ≤ ε by the first argument). On maps
// it also tries "wide" discs that swallow the scan's one-pixel notches: radius = exact distance from a
// sub-pixel lattice vertex to the sub-cells that may hold points farther than 0.95 ε from O (a distance
// transform); those are proven by the second argument. Bumps of the scan cannot be swallowed: a disc
// reaching past a bump's tip leaves points far from O elsewhere, so bumps keep their own small discs.
//
// Placement is a greedy set cover (lazy, largest number of uncovered pieces first) over candidate
// centres along the inward normals of the pieces at several depths — the medial-axis-like points
// where a disc of radius δ + ε reaches furthest along the boundary — followed by removal of
// redundant discs. Circular obstacles of a scene are their own exact discs (error 0).

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/types.hpp"

#include <optional>
#include <string>
#include <vector>

namespace certnav {

struct DiscCoverOptions {
  double epsilon_m = 0.05;   ///< target bound on the one-sided Hausdorff error h.
  double max_depth_m = 1.0;  ///< deepest centre tried; deeper discs are larger (smaller σ̃_o).
  bool wide_discs = true;    ///< maps: also try discs beyond depth + ε (proven by subdivision)
};

struct DiscCover {
  double epsilon_m = 0.0;
  std::vector<Disc> discs;               ///< the scene's circles first (exact), then placed discs
  std::size_t exact_circle_count = 0;    ///< how many leading discs are circular obstacles themselves
  std::vector<int> pieces_per_segment;   ///< segment k of the geometry is split into this many pieces
  std::vector<std::size_t> first_piece;  ///< index of segment k's first piece in piece_disc
  std::vector<int> piece_disc;           ///< the disc claimed to contain each piece
  long naive_disc_count = 0;             ///< one disc per boundary pixel (maps) or per piece (polygons)
  long candidates = 0;                   ///< candidate discs the greedy considered
};

/// \brief Places discs covering every boundary segment of `geometry` with error ≤ ε (by construction).
DiscCover build_disc_cover(const ObstacleGeometry& geometry, const DiscCoverOptions& options);

/// \brief Where a coverage claim failed: the piece, and why.
struct CoverFailure {
  int segment = -1;
  int piece = -1;
  int disc = -1;
  std::string reason;
};

struct CoverCertificate {
  bool coverage_certified = false;
  std::optional<CoverFailure> failure;  ///< the first failed claim, when not certified
  double hausdorff_bound_m = 0.0;       ///< rigorous upper bound on h
  int worst_disc = -1;                  ///< the disc attaining that bound
  std::vector<double> disc_bound_m;     ///< per disc: rigorous upper bound of sup_{p∈D} dist(p, O)
  long pieces_checked = 0;
  long subdivided_discs = 0;  ///< discs whose bound needed the subdivision proof
};

/// \brief Proves coverage and bounds h with exact arithmetic (CGAL), independently of the placement.
CoverCertificate certify_disc_cover(const ObstacleGeometry& geometry, const DiscCover& cover);

/// \brief Estimate of the free area the discs eat, area((∪D) \ O), by counting the points of a square
/// lattice of the given spacing (only the annulus δ < ‖p − c‖ ≤ r of each disc can hold such points).
double free_area_lost_estimate(const ObstacleGeometry& geometry, const DiscCover& cover, double spacing_m);

/// \brief σ̃_o of DESIGN §1.4 for a robot of radius r: min_k sqrt((r + r_k)² + σ_o) − r_k − r.
double sigma_tilde_o(const DiscCover& cover, double robot_radius_m, double sigma_o_m2);

}  // namespace certnav
