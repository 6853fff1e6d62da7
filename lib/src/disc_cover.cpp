#include "certnav/lib/disc_cover.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>
#include <unordered_set>

namespace certnav {
namespace {

// A piece of a boundary segment, in doubles (placement only; the certifier redoes it exactly).
struct Piece {
  Vec2 p0, p1, mid, inward;
};

// Buckets pieces by midpoint on a uniform grid, for "which pieces lie near c" queries.
class PieceGrid {
 public:
  PieceGrid(const std::vector<Piece>& pieces, const Box& bounds, double cell)
      : pieces_(pieces), origin_(bounds.min), cell_(cell) {
    for (std::size_t k = 0; k < pieces.size(); ++k) buckets_[key(pieces[k].mid)].push_back(static_cast<int>(k));
  }

  // Pieces whose two endpoints lie in the disc (with a relative safety margin of 1e-10 on r², so
  // that the exact certifier, which has no margin, agrees).
  void covered(const Disc& d, std::vector<int>& out) const {
    out.clear();
    const double r2 = d.radius_m * d.radius_m * (1.0 - 1e-10);
    const auto [i0, j0] = index(d.center.array() - d.radius_m);
    const auto [i1, j1] = index(d.center.array() + d.radius_m);
    for (long i = i0; i <= i1; ++i) {
      for (long j = j0; j <= j1; ++j) {
        const auto it = buckets_.find(pack(i, j));
        if (it == buckets_.end()) continue;
        for (int k : it->second) {
          const Piece& p = pieces_[static_cast<std::size_t>(k)];
          if ((p.p0 - d.center).squaredNorm() <= r2 && (p.p1 - d.center).squaredNorm() <= r2) out.push_back(k);
        }
      }
    }
  }

 private:
  [[nodiscard]] std::pair<long, long> index(const Vec2& p) const {
    return {static_cast<long>(std::floor((p.x() - origin_.x()) / cell_)),
            static_cast<long>(std::floor((p.y() - origin_.y()) / cell_))};
  }
  static std::uint64_t pack(long i, long j) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32U) | static_cast<std::uint32_t>(j);
  }
  [[nodiscard]] std::uint64_t key(const Vec2& p) const {
    const auto [i, j] = index(p);
    return pack(i, j);
  }

  const std::vector<Piece>& pieces_;
  Vec2 origin_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> buckets_;
};

// Length of the pieces: pixel edges on maps when ε ≥ res/4 (then a disc of radius δ + ε reaches a
// convex pixel corner; see the header), a fraction of a pixel below; ε on polygon boundaries.
double map_piece_length(double resolution, double epsilon) {
  return resolution / std::ceil(0.25 * resolution / epsilon - 1e-12);
}

long boundary_pixels(const RasterMask& mask) {
  long count = 0;
  for (int j = 0; j < mask.height; ++j) {
    for (int i = 0; i < mask.width; ++i) {
      if (!mask.obstacle_at(i, j)) continue;
      const bool near_free = (i > 0 && !mask.obstacle_at(i - 1, j)) || (i + 1 < mask.width && !mask.obstacle_at(i + 1, j)) ||
                             (j > 0 && !mask.obstacle_at(i, j - 1)) || (j + 1 < mask.height && !mask.obstacle_at(i, j + 1));
      if (near_free) ++count;
    }
  }
  return count;
}

}  // namespace

DiscCover build_disc_cover(const ObstacleGeometry& geometry, const DiscCoverOptions& options) {
  DiscCover cover;
  cover.epsilon_m = options.epsilon_m;
  const double eps = options.epsilon_m;
  cover.discs = geometry.circles();
  cover.exact_circle_count = cover.discs.size();

  // 1. Split every boundary segment into pieces.
  const auto& segments = geometry.segments();
  const std::size_t map_first = geometry.map() ? segments.size() - geometry.map()->segments.size() : segments.size();
  const double map_length = geometry.map() ? map_piece_length(geometry.map()->mask.xs[1] - geometry.map()->mask.xs[0], eps) : eps;
  std::vector<Piece> pieces;
  double longest_piece = 0.0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Vec2 a = segments[s].a;
    const Vec2 b = segments[s].b;
    const double length = (b - a).norm();
    const double target = s >= map_first ? map_length : eps;
    const int count = std::max(1, static_cast<int>(std::ceil(length / target - 1e-9)));
    cover.pieces_per_segment.push_back(count);
    cover.first_piece.push_back(pieces.size());
    const Vec2 dir = (b - a) / length;
    const Vec2 inward{-dir.y(), dir.x()};  // the obstacle is on the left of a→b
    for (int i = 0; i < count; ++i) {
      const Vec2 p0 = a + (b - a) * (static_cast<double>(i) / count);
      const Vec2 p1 = a + (b - a) * (static_cast<double>(i + 1) / count);
      pieces.push_back({p0, p1, 0.5 * (p0 + p1), inward});
    }
    longest_piece = std::max(longest_piece, length / count);
  }
  cover.piece_disc.assign(pieces.size(), -1);
  cover.naive_disc_count = geometry.map() ? boundary_pixels(geometry.map()->mask) + static_cast<long>(map_first)
                                          : static_cast<long>(pieces.size());

  // Pieces already inside a circular obstacle are claimed by that (exact) disc.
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

  // 2. Candidate discs along each piece's inward normal at depths (ℓ/2)·{1, 2, 3, 4, 6, 8, ...}.
  const Box bounds = geometry.bounds();
  const double cell = std::max(4.0 * longest_piece, 0.25);
  PieceGrid grid(pieces, bounds, cell);
  std::vector<double> depths;
  for (double m = 1.0; m * 0.5 * longest_piece <= options.max_depth_m; m = (m < 4.0) ? m + 1.0 : m * 1.5) {
    depths.push_back(m);
  }
  std::vector<Disc> candidates;
  std::vector<std::size_t> offsets{0};
  std::vector<int> lists;
  std::unordered_set<std::uint64_t> seen;
  const double quantum = 0.125 * std::min(longest_piece, eps);
  std::vector<int> scratch;
  const double slack = 1e-9;  // keeps r − δ ≤ ε after the exact recomputation of δ
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (covered[k]) continue;
    const double base = 0.5 * (pieces[k].p1 - pieces[k].p0).norm();
    for (double m : depths) {
      const Vec2 c = pieces[k].mid + pieces[k].inward * (m * base);
      if (m * base > options.max_depth_m || !geometry.contains(c)) break;
      const auto qx = static_cast<std::int64_t>(std::llround((c.x() - bounds.min.x()) / quantum));
      const auto qy = static_cast<std::int64_t>(std::llround((c.y() - bounds.min.y()) / quantum));
      if (!seen.insert((static_cast<std::uint64_t>(qx) << 32U) ^ static_cast<std::uint64_t>(qy)).second) continue;
      const double depth = geometry.approx_boundary_distance(c);
      const Disc disc{c, depth + eps - slack};
      grid.covered(disc, scratch);
      if (scratch.empty()) continue;
      candidates.push_back(disc);
      lists.insert(lists.end(), scratch.begin(), scratch.end());
      offsets.push_back(lists.size());
    }
  }
  cover.candidates = static_cast<long>(candidates.size());

  // 3. Lazy greedy set cover: take the candidate covering most still-uncovered pieces.
  const auto uncovered_count = [&](std::size_t c) {
    long n = 0;
    for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) n += covered[static_cast<std::size_t>(lists[i])] ? 0 : 1;
    return n;
  };
  std::priority_queue<std::pair<long, std::size_t>> queue;
  for (std::size_t c = 0; c < candidates.size(); ++c) queue.push({static_cast<long>(offsets[c + 1] - offsets[c]), c});
  std::vector<std::size_t> chosen;
  while (!queue.empty()) {
    const auto [count, c] = queue.top();
    queue.pop();
    const long now = uncovered_count(c);
    if (now == 0) continue;
    if (now < count) {
      queue.push({now, c});
      continue;
    }
    chosen.push_back(c);
    for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) covered[static_cast<std::size_t>(lists[i])] = true;
  }

  // 4. Drop discs whose every piece another chosen disc also covers (smallest first).
  std::vector<int> multiplicity(pieces.size(), 0);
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
    if (redundant) {
      for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) --multiplicity[static_cast<std::size_t>(lists[i])];
    } else {
      kept.push_back(c);
    }
  }
  std::sort(kept.begin(), kept.end());  // deterministic, placement order
  for (std::size_t c : kept) {
    const int index = static_cast<int>(cover.discs.size());
    cover.discs.push_back(candidates[c]);
    for (std::size_t i = offsets[c]; i < offsets[c + 1]; ++i) {
      const auto k = static_cast<std::size_t>(lists[i]);
      if (cover.piece_disc[k] < 0) cover.piece_disc[k] = index;
    }
  }

  // 5. A piece no candidate reached (e.g. a sliver thinner than the depth grid) gets the smallest
  //    disc holding it; its error r − δ may exceed ε, which the certificate then reports.
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (cover.piece_disc[k] >= 0) continue;
    cover.piece_disc[k] = static_cast<int>(cover.discs.size());
    cover.discs.push_back({pieces[k].mid, 0.5 * (pieces[k].p1 - pieces[k].p0).norm() * (1.0 + 1e-9) + 1e-12});
  }
  return cover;
}

double free_area_lost_estimate(const ObstacleGeometry& geometry, const DiscCover& cover, double spacing_m) {
  const Box bounds = geometry.bounds();
  const Vec2 lo = bounds.min.array() - 1.0;
  const auto nx = static_cast<std::size_t>(std::ceil((bounds.max.x() + 1.0 - lo.x()) / spacing_m)) + 1;
  const auto ny = static_cast<std::size_t>(std::ceil((bounds.max.y() + 1.0 - lo.y()) / spacing_m)) + 1;
  std::vector<bool> counted(nx * ny, false);
  long lost = 0;
  for (std::size_t k = cover.exact_circle_count; k < cover.discs.size(); ++k) {
    const Disc& d = cover.discs[k];
    // Points nearer to c than its depth lie in O; skip that inner disc (less a margin).
    const double inner = geometry.contains(d.center) ? std::max(0.0, geometry.approx_boundary_distance(d.center) - spacing_m) : 0.0;
    const auto j0 = static_cast<long>(std::ceil((d.center.y() - d.radius_m - lo.y()) / spacing_m));
    const auto j1 = static_cast<long>(std::floor((d.center.y() + d.radius_m - lo.y()) / spacing_m));
    for (long j = std::max(0L, j0); j <= j1 && j < static_cast<long>(ny); ++j) {
      const double y = lo.y() + static_cast<double>(j) * spacing_m;
      const double dy2 = (y - d.center.y()) * (y - d.center.y());
      const double half = std::sqrt(std::max(0.0, d.radius_m * d.radius_m - dy2));
      const double hole = inner * inner > dy2 ? std::sqrt(inner * inner - dy2) : -1.0;
      const auto i0 = static_cast<long>(std::ceil((d.center.x() - half - lo.x()) / spacing_m));
      const auto i1 = static_cast<long>(std::floor((d.center.x() + half - lo.x()) / spacing_m));
      for (long i = std::max(0L, i0); i <= i1 && i < static_cast<long>(nx); ++i) {
        const double x = lo.x() + static_cast<double>(i) * spacing_m;
        if (hole >= 0.0 && std::fabs(x - d.center.x()) < hole) continue;
        const std::size_t cell = static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i);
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
