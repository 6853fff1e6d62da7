#pragma once
// Candidate discs of the disc-cover placement (DESIGN §1.5, step 2 of build_disc_cover in
// disc_cover.cpp): centres along each boundary piece's inward normal at several depths, each with the
// pieces it covers. Placement only, no part of the proof: the certifier (cover_certifier.cpp) re-checks
// every claim exactly. Private to lib/ (no CGAL here).

#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/types.hpp"

#include <cstddef>
#include <vector>

namespace certnav::detail {

// A piece of a boundary segment, in doubles (placement only; the certifier redoes it exactly).
struct Piece {
  Vec2 p0, p1, mid, inward;
};

// The candidates and, for candidate c, the pieces it covers: lists[offsets[c]] .. lists[offsets[c + 1] − 1].
struct CandidateDiscs {
  std::vector<Disc> discs;
  std::vector<std::size_t> offsets{0};
  std::vector<int> lists;
};

/// \brief Candidate discs for the pieces not `covered` yet (by a circular obstacle), in placement order:
/// piece by piece, shallow to deep; `longest_piece` sets the depth grid and the de-duplication quantum.
CandidateDiscs candidate_discs(const ObstacleGeometry& geometry, const DiscCoverOptions& options,
                               const std::vector<Piece>& pieces, const std::vector<bool>& covered,
                               double longest_piece);

}  // namespace certnav::detail
