#include "certnav/lib/disc_cover.hpp"

#include "disc_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace certnav {
namespace {

using detail::CandidateDiscs;
using detail::Piece;

// Length of the pieces: pixel edges on maps when ε ≥ res/4 (then a disc of radius δ + ε reaches a
// convex pixel corner; see the header), a fraction of a pixel below; ε on polygon boundaries.
double map_piece_length(double resolution, double epsilon) {
  return resolution / std::ceil(0.25 * resolution / epsilon - 1e-12);
}

// Obstacle pixels with a free 4-neighbour: the naive cover's one disc per boundary pixel, the baseline
// the placement's disc count is reported against.
long boundary_pixels(const RasterMask& mask) {
  long count = 0;
  for (int j = 0; j < mask.height; ++j) {
    for (int i = 0; i < mask.width; ++i) {
      if (!mask.obstacle_at(i, j)) continue;
      const bool near_free =
          (i > 0 && !mask.obstacle_at(i - 1, j)) || (i + 1 < mask.width && !mask.obstacle_at(i + 1, j)) ||
          (j > 0 && !mask.obstacle_at(i, j - 1)) || (j + 1 < mask.height && !mask.obstacle_at(i, j + 1));
      if (near_free) ++count;
    }
  }
  return count;
}

// The index of the first map segment: the geometry lists the scene polygons' segments first, then the
// map's, and the two kinds get different piece lengths.
std::size_t first_map_segment(const ObstacleGeometry& geometry) {
  const auto& segments = geometry.segments();
  return geometry.map() ? segments.size() - geometry.map()->segments.size() : segments.size();
}

struct SplitBoundary {
  std::vector<Piece> pieces;
  double longest_piece = 0.0;
};

// Step 1: every boundary segment split into `count` equal pieces, no longer than its target length.
// The split is recorded in `cover` (pieces_per_segment, first_piece) because the certifier re-derives
// the same split points exactly from it rather than trusting these doubles.
SplitBoundary split_segments(const ObstacleGeometry& geometry, double eps, std::size_t map_first, DiscCover& cover) {
  const auto& segments = geometry.segments();
  const double map_length =
      geometry.map() ? map_piece_length(geometry.map()->mask.xs[1] - geometry.map()->mask.xs[0], eps) : eps;
  SplitBoundary out;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Vec2 a = segments[s].a;
    const Vec2 b = segments[s].b;
    const double length = (b - a).norm();
    const double target = s >= map_first ? map_length : eps;
    const int count = std::max(1, static_cast<int>(std::ceil(length / target - 1e-9)));
    cover.pieces_per_segment.push_back(count);
    cover.first_piece.push_back(out.pieces.size());
    const Vec2 dir = (b - a) / length;
    const Vec2 inward{-dir.y(), dir.x()};  // the obstacle is on the left of a→b
    for (int i = 0; i < count; ++i) {
      const Vec2 p0 = a + (b - a) * (static_cast<double>(i) / count);
      const Vec2 p1 = a + (b - a) * (static_cast<double>(i + 1) / count);
      out.pieces.push_back({p0, p1, 0.5 * (p0 + p1), inward});
    }
    out.longest_piece = std::max(out.longest_piece, length / count);
  }
  return out;
}

// The naive count the report compares against: the exact circles, plus one disc per boundary pixel and
// per scene-polygon segment on maps, or one per piece on polygon scenes.
long naive_disc_count(const ObstacleGeometry& geometry, const DiscCover& cover, std::size_t map_first,
                      std::size_t piece_count) {
  return static_cast<long>(cover.exact_circle_count) +
         (geometry.map() ? boundary_pixels(geometry.map()->mask) + static_cast<long>(map_first)
                         : static_cast<long>(piece_count));
}

// Pieces already inside a circular obstacle are claimed by that (exact, error-free) disc, so no placed
// disc needs to cover them; returns which pieces are so covered.
std::vector<bool> claim_by_circles(const std::vector<Piece>& pieces, DiscCover& cover) {
  std::vector<bool> covered(pieces.size(), false);
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    for (std::size_t c = 0; c < cover.exact_circle_count; ++c) {
      const Disc& d = cover.discs[c];
      const double r2 = d.radius_m * d.radius_m * (1.0 - 1e-10);
      if ((pieces[k].p0 - d.center).squaredNorm() <= r2 && (pieces[k].p1 - d.center).squaredNorm() <= r2) {
        covered[k] = true;
        cover.piece_disc[k] = static_cast<int>(c);
        break;
      }
    }
  }
  return covered;
}

// Step 3: lazy greedy set cover, the candidate covering most still-uncovered pieces first. Lazy: a
// queued count is only an upper bound, re-evaluated when it reaches the top, which avoids rescoring
// every candidate after each pick. Marks the pieces covered; returns the candidates in the order taken.
std::vector<std::size_t> greedy_cover(const CandidateDiscs& candidates, std::vector<bool>& covered) {
  const auto& offsets = candidates.offsets;
  const auto& lists = candidates.lists;
  const auto uncovered_count = [&](std::size_t c) {
    long n = 0;
    for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) n += covered[static_cast<std::size_t>(lists[i])] ? 0 : 1;
    return n;
  };
  std::priority_queue<std::pair<long, std::size_t>> queue;
  for (std::size_t c = 0; c < candidates.discs.size(); ++c) {
    queue.push({static_cast<long>(offsets[c + 1] - offsets[c]), c});
  }
  std::vector<std::size_t> chosen;
  while (!queue.empty()) {
    const auto [count, c] = queue.top();
    queue.pop();
    // A stale count goes back with its current value; a current one is the best: take it.
    const long now = uncovered_count(c);
    if (now == 0) continue;
    if (now < count) {
      queue.push({now, c});
      continue;
    }
    chosen.push_back(c);
    for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) covered[static_cast<std::size_t>(lists[i])] = true;
  }
  return chosen;
}

// Step 4: the greedy's early picks can become redundant once later ones cover their pieces; drops the
// chosen discs whose every piece another chosen disc (or an exact circle) also covers, smallest first
// so that large discs survive. Returns the kept candidates in placement order (deterministic).
std::vector<std::size_t> drop_redundant(std::vector<std::size_t> chosen, const CandidateDiscs& candidates,
                                        const DiscCover& cover, std::size_t piece_count) {
  const auto& offsets = candidates.offsets;
  const auto& lists = candidates.lists;
  // How many chosen discs cover each piece.
  std::vector<int> multiplicity(piece_count, 0);
  for (std::size_t c : chosen) {
    for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) ++multiplicity[static_cast<std::size_t>(lists[i])];
  }
  std::sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) {
    const auto na = offsets[a + 1] - offsets[a];
    const auto nb = offsets[b + 1] - offsets[b];
    return na != nb ? na < nb : a < b;
  });
  std::vector<std::size_t> kept;
  for (std::size_t c : chosen) {
    bool redundant = true;
    for (std::size_t i = offsets[c]; i < offsets[c + 1] && redundant; ++i) {
      const auto k = static_cast<std::size_t>(lists[i]);
      redundant = cover.piece_disc[k] >= 0 && static_cast<std::size_t>(cover.piece_disc[k]) < cover.exact_circle_count
                      ? true
                      : multiplicity[k] >= 2;
    }
    // A dropped disc no longer counts for its pieces.
    if (redundant) {
      for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) --multiplicity[static_cast<std::size_t>(lists[i])];
    } else {
      kept.push_back(c);
    }
  }
  std::sort(kept.begin(), kept.end());  // deterministic, placement order
  return kept;
}

// Appends the kept candidates to the cover's discs; each claims the pieces it covers that nothing has
// claimed yet (the first claim wins, so claims follow placement order).
void adopt_discs(const std::vector<std::size_t>& kept, const CandidateDiscs& candidates, DiscCover& cover) {
  for (std::size_t c : kept) {
    const int index = static_cast<int>(cover.discs.size());
    cover.discs.push_back(candidates.discs[c]);
    for (std::size_t i = candidates.offsets[c]; i < candidates.offsets[c + 1]; ++i) {
      const auto k = static_cast<std::size_t>(candidates.lists[i]);
      if (cover.piece_disc[k] < 0) cover.piece_disc[k] = index;
    }
  }
}

// Step 5: every piece must be claimed for the coverage proof. A piece no candidate reached (e.g. a
// sliver thinner than the depth grid) gets the smallest disc holding it; its error r − δ may exceed ε,
// which the certificate then reports.
void add_fallback_discs(const std::vector<Piece>& pieces, DiscCover& cover) {
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (cover.piece_disc[k] >= 0) continue;
    cover.piece_disc[k] = static_cast<int>(cover.discs.size());
    cover.discs.push_back({pieces[k].mid, 0.5 * (pieces[k].p1 - pieces[k].p0).norm() * (1.0 + 1e-9) + 1e-12});
  }
}

}  // namespace

DiscCover build_disc_cover(const ObstacleGeometry& geometry, const DiscCoverOptions& options) {
  DiscCover cover;
  cover.epsilon_m = options.epsilon_m;
  const double eps = options.epsilon_m;
  cover.discs = geometry.circles();
  cover.exact_circle_count = cover.discs.size();

  // 1. Split every boundary segment into pieces.
  const std::size_t map_first = first_map_segment(geometry);
  const SplitBoundary split = split_segments(geometry, eps, map_first, cover);
  const std::vector<Piece>& pieces = split.pieces;
  cover.piece_disc.assign(pieces.size(), -1);
  cover.naive_disc_count = naive_disc_count(geometry, cover, map_first, pieces.size());
  std::vector<bool> covered = claim_by_circles(pieces, cover);

  // 2. Candidate discs along each piece's inward normal at depths (ℓ/2)·{1, 2, 3, 4, 6, 9, ...}.
  const CandidateDiscs candidates = detail::candidate_discs(geometry, options, pieces, covered, split.longest_piece);
  cover.candidates = static_cast<long>(candidates.discs.size());

  // 3. Lazy greedy set cover: take the candidate covering most still-uncovered pieces.
  const std::vector<std::size_t> chosen = greedy_cover(candidates, covered);

  // 4. Drop discs whose every piece another chosen disc also covers (smallest first); adopt the rest.
  adopt_discs(drop_redundant(chosen, candidates, cover, pieces.size()), candidates, cover);

  // 5. A piece no candidate reached gets the smallest disc holding it.
  add_fallback_discs(pieces, cover);
  return cover;
}

double free_area_lost_estimate(const ObstacleGeometry& geometry, const DiscCover& cover, double spacing_m) {
  if (cover.discs.size() == cover.exact_circle_count) return 0.0;  // exact circles lose nothing
  const Box bounds = geometry.bounds();
  const Vec2 lo = bounds.min.array() - 1.0;
  const auto nx = static_cast<long>(std::ceil((bounds.max.x() + 1.0 - lo.x()) / spacing_m)) + 1;
  const auto ny = static_cast<long>(std::ceil((bounds.max.y() + 1.0 - lo.y()) / spacing_m)) + 1;
  // The lattice rows and columns of disc k that lie within the nx × ny lattice.
  struct Span {
    long i0, i1, j0, j1;
  };
  const auto span = [&](const Disc& d) {
    return Span{std::max(0L, static_cast<long>(std::ceil((d.center.x() - d.radius_m - lo.x()) / spacing_m))),
                std::min(nx - 1, static_cast<long>(std::floor((d.center.x() + d.radius_m - lo.x()) / spacing_m))),
                std::max(0L, static_cast<long>(std::ceil((d.center.y() - d.radius_m - lo.y()) / spacing_m))),
                std::min(ny - 1, static_cast<long>(std::floor((d.center.y() + d.radius_m - lo.y()) / spacing_m)))};
  };
  // Only the part of the lattice the discs reach is stored: the 1 m margin around the bounds is 10⁷
  // spacings on a map of 1e-6 m cells, whose discs reach a few of them.
  Span window{nx, -1, ny, -1};
  for (std::size_t k = cover.exact_circle_count; k < cover.discs.size(); ++k) {
    const Span s = span(cover.discs[k]);
    window = {std::min(window.i0, s.i0), std::max(window.i1, s.i1), std::min(window.j0, s.j0),
              std::max(window.j1, s.j1)};
  }
  if (window.i1 < window.i0 || window.j1 < window.j0) return 0.0;
  const auto width = static_cast<std::size_t>(window.i1 - window.i0 + 1);
  std::vector<bool> counted(width * static_cast<std::size_t>(window.j1 - window.j0 + 1), false);
  long lost = 0;
  for (std::size_t k = cover.exact_circle_count; k < cover.discs.size(); ++k) {
    const Disc& d = cover.discs[k];
    // Points nearer to c than its depth lie in O; skip that inner disc (less a margin).
    const double inner =
        geometry.contains(d.center) ? std::max(0.0, geometry.approx_boundary_distance(d.center) - spacing_m) : 0.0;
    const Span rows = span(d);
    for (long j = rows.j0; j <= rows.j1; ++j) {
      const double y = lo.y() + static_cast<double>(j) * spacing_m;
      const double dy2 = (y - d.center.y()) * (y - d.center.y());
      const double half = std::sqrt(std::max(0.0, d.radius_m * d.radius_m - dy2));
      const double hole = inner * inner > dy2 ? std::sqrt(inner * inner - dy2) : -1.0;
      const auto i0 = static_cast<long>(std::ceil((d.center.x() - half - lo.x()) / spacing_m));
      const auto i1 = static_cast<long>(std::floor((d.center.x() + half - lo.x()) / spacing_m));
      for (long i = std::max(rows.i0, i0); i <= std::min(rows.i1, i1); ++i) {
        const double x = lo.x() + static_cast<double>(i) * spacing_m;
        if (hole >= 0.0 && std::fabs(x - d.center.x()) < hole) continue;
        const std::size_t cell =
            static_cast<std::size_t>(j - window.j0) * width + static_cast<std::size_t>(i - window.i0);
        if (counted[cell]) continue;
        counted[cell] = true;
        if (!geometry.contains({x, y})) ++lost;
      }
    }
  }
  return static_cast<double>(lost) * spacing_m * spacing_m;
}

double sigma_tilde_o(const DiscCover& cover, double robot_radius_m, double sigma_o_m2) {
  double best = std::numeric_limits<double>::infinity();
  for (const Disc& d : cover.discs) {
    const double sum = robot_radius_m + d.radius_m;
    // sqrt(s² + σ_o) − s, written as σ_o / (sqrt(s² + σ_o) + s) to avoid cancellation.
    best = std::min(best, sigma_o_m2 / (std::sqrt(sum * sum + sigma_o_m2) + sum));
  }
  return best;
}

}  // namespace certnav
