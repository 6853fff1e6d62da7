#include "certnav/lib/disc_cover.hpp"

#include <algorithm>
#include <limits>
#include <optional>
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

// Placement aid for maps (no part of the proof): an exact lower bound on how large a disc centred at a
// vertex of a sub-pixel lattice may be so that all its points stay within ε of the obstacle cells.
// A free sub-cell (side ≤ ε'/2) is "safe" when one obstacle pixel lies within ε' ≤ ε of its four corners
// (distance to a square is convex, so then of all its points); the far set F_ε = {p : dist(p, O) > ε}
// lies in the unsafe sub-cells. The nearest point of a lattice-aligned box to a lattice vertex is a box
// corner, so a Euclidean distance transform from the unsafe sub-cells' corners gives, at every vertex,
// exactly its distance to their union. ε' < ε leaves the certifier's subdivision a margin.
class SubcellReach {
 public:
  SubcellReach(const RasterMask& mask, double epsilon_m) : mask_(mask) {
    res_ = mask.xs[1] - mask.xs[0];
    const double reach = 0.95 * epsilon_m / res_;  // ε' in pixel units
    // Sub-cells of side ≤ ε'/2 so that those touching a wall can be safe.
    k_ = std::clamp(static_cast<long>(std::ceil(2.0 / reach)), 2L, 8L);
    const double side = 1.0 / static_cast<double>(k_);
    nx_ = k_ * mask.width + 1;
    ny_ = k_ * mask.height + 1;
    const double reach2 = reach * reach;
    const int span = static_cast<int>(std::ceil(reach));
    const auto obstacle = [&](int i, int j) {
      return i < 0 || j < 0 || i >= mask.width || j >= mask.height || mask.obstacle_at(i, j);
    };
    std::vector<double> grid(static_cast<std::size_t>(nx_ * ny_), std::numeric_limits<double>::infinity());
    for (int pj = 0; pj < mask.height; ++pj) {
      for (int pi = 0; pi < mask.width; ++pi) {
        if (obstacle(pi, pj)) continue;
        bool near = false;  // an obstacle pixel within `span`: otherwise every sub-cell is unsafe
        for (int j = pj - span; j <= pj + span && !near; ++j) {
          for (int i = pi - span; i <= pi + span && !near; ++i) near = obstacle(i, j);
        }
        for (long b = 0; b < k_; ++b) {
          for (long a = 0; a < k_; ++a) {
            const double x0 = pi + side * static_cast<double>(a), y0 = pj + side * static_cast<double>(b);
            bool safe = false;
            for (int j = pj - span; j <= pj + span && near && !safe; ++j) {
              for (int i = pi - span; i <= pi + span && !safe; ++i) {
                if (!obstacle(i, j)) continue;
                double worst = 0.0;
                for (const double cx : {x0, x0 + side}) {
                  for (const double cy : {y0, y0 + side}) {
                    const double dx = std::max({0.0, i - cx, cx - (i + 1)});
                    const double dy = std::max({0.0, j - cy, cy - (j + 1)});
                    worst = std::max(worst, dx * dx + dy * dy);
                  }
                }
                safe = worst <= reach2;
              }
            }
            if (safe) continue;
            const long u0 = k_ * pi + a, v0 = k_ * pj + b;
            for (long v = v0; v <= v0 + 1; ++v) {
              for (long u = u0; u <= u0 + 1; ++u) grid[static_cast<std::size_t>(v * nx_ + u)] = 0.0;
            }
          }
        }
      }
    }
    squared_distance_transform(grid, nx_, ny_);
    reach_.resize(grid.size());
    for (std::size_t n = 0; n < grid.size(); ++n) reach_[n] = std::sqrt(grid[n]) * side * res_;
  }

  // The lattice vertex nearest c, and a radius that keeps a disc there within ε of O.
  [[nodiscard]] Disc disc_near(const Vec2& c) const {
    const double step = res_ / static_cast<double>(k_);
    const long u = std::clamp(std::lround((c.x() - mask_.xs[0]) / step), 0L, nx_ - 1);
    const long v = std::clamp(std::lround((c.y() - mask_.ys[0]) / step), 0L, ny_ - 1);
    const Vec2 centre{mask_.xs[0] + step * static_cast<double>(u), mask_.ys[0] + step * static_cast<double>(v)};
    return {centre, std::max(0.0, reach_[static_cast<std::size_t>(v * nx_ + u)] * (1.0 - 1e-9) - 1e-9)};
  }

 private:
  // Felzenszwalb–Huttenlocher squared distance transform, rows then columns.
  static void squared_distance_transform(std::vector<double>& f, long nx, long ny) {
    std::vector<double> line;
    const auto pass = [&](long n, long stride, long offset) {
      line.assign(static_cast<std::size_t>(n), 0.0);
      std::vector<long> v(static_cast<std::size_t>(n));
      std::vector<double> z(static_cast<std::size_t>(n) + 1);
      const auto at = [&](long q) { return f[static_cast<std::size_t>(offset + q * stride)]; };
      long k = -1;
      const auto meet = [&](long q, long p) {
        return ((at(q) + static_cast<double>(q * q)) - (at(p) + static_cast<double>(p * p))) / (2.0 * static_cast<double>(q - p));
      };
      for (long q = 0; q < n; ++q) {
        if (!std::isfinite(at(q))) continue;
        while (k >= 0 && meet(q, v[static_cast<std::size_t>(k)]) <= z[static_cast<std::size_t>(k)]) --k;
        ++k;
        v[static_cast<std::size_t>(k)] = q;
        z[static_cast<std::size_t>(k)] = k == 0 ? -std::numeric_limits<double>::infinity() : meet(q, v[static_cast<std::size_t>(k - 1)]);
        z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
      }
      if (k < 0) return;
      for (long q = 0, j = 0; q < n; ++q) {
        while (z[static_cast<std::size_t>(j) + 1] < static_cast<double>(q)) ++j;
        const long p = v[static_cast<std::size_t>(j)];
        line[static_cast<std::size_t>(q)] = static_cast<double>((q - p) * (q - p)) + at(p);
      }
      for (long q = 0; q < n; ++q) f[static_cast<std::size_t>(offset + q * stride)] = line[static_cast<std::size_t>(q)];
    };
    for (long j = 0; j < ny; ++j) pass(nx, 1, j * nx);
    for (long i = 0; i < nx; ++i) pass(ny, nx, i);
  }

  const RasterMask& mask_;
  double res_ = 0.0;
  long k_ = 2;  // sub-cells per pixel side
  long nx_ = 0;
  long ny_ = 0;
  std::vector<double> reach_;
};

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
  cover.naive_disc_count = static_cast<long>(cover.exact_circle_count) +
                           (geometry.map() ? boundary_pixels(geometry.map()->mask) + static_cast<long>(map_first)
                                           : static_cast<long>(pieces.size()));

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
  std::optional<SubcellReach> reach;
  if (geometry.map() && options.wide_discs) reach.emplace(geometry.map()->mask, eps);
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
      Disc disc{c, depth + eps - slack};
      if (reach) {
        // A disc that swallows notches and bumps of the scan yet stays within ε of O (proven by the
        // certifier's subdivision); kept when it beats the inscribed-disc radius.
        const Disc wide = reach->disc_near(c);
        if (wide.radius_m > disc.radius_m + 0.25 * eps && geometry.contains(wide.center)) disc = wide;
      }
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
  if (cover.discs.size() == cover.exact_circle_count) return 0.0;  // exact circles lose nothing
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
