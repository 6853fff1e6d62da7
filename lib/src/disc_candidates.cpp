// Candidate generation of the disc-cover placement (step 2 of build_disc_cover; see disc_candidates.hpp).
#include "disc_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>

namespace certnav::detail {
namespace {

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
        return ((at(q) + static_cast<double>(q * q)) - (at(p) + static_cast<double>(p * p))) /
               (2.0 * static_cast<double>(q - p));
      };
      for (long q = 0; q < n; ++q) {
        if (!std::isfinite(at(q))) continue;
        while (k >= 0 && meet(q, v[static_cast<std::size_t>(k)]) <= z[static_cast<std::size_t>(k)]) --k;
        ++k;
        v[static_cast<std::size_t>(k)] = q;
        z[static_cast<std::size_t>(k)] =
            k == 0 ? -std::numeric_limits<double>::infinity() : meet(q, v[static_cast<std::size_t>(k - 1)]);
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

// The depth multiples m of ℓ/2 tried along each normal, (ℓ/2)·{1, 2, 3, 4, 6, 9, ...} up to the deepest
// allowed centre: dense near the boundary where most discs sit, geometric beyond.
std::vector<double> depth_multiples(double longest_piece, double max_depth_m) {
  std::vector<double> depths;
  for (double m = 1.0; m * 0.5 * longest_piece <= max_depth_m; m = (m < 4.0) ? m + 1.0 : m * 1.5) {
    depths.push_back(m);
  }
  return depths;
}

// Centres already tried, up to a quantum: neighbouring pieces propose nearly the same centres, and
// each duplicate would cost a distance query and a grid scan for no new coverage.
class CentreSet {
 public:
  CentreSet(const Box& bounds, double quantum) : origin_(bounds.min), quantum_(quantum) {}

  // True when no centre of the same quantum cell was inserted before.
  bool insert(const Vec2& c) {
    const auto qx = static_cast<std::int64_t>(std::llround((c.x() - origin_.x()) / quantum_));
    const auto qy = static_cast<std::int64_t>(std::llround((c.y() - origin_.y()) / quantum_));
    return seen_.insert((static_cast<std::uint64_t>(qx) << 32U) ^ static_cast<std::uint64_t>(qy)).second;
  }

 private:
  Vec2 origin_;
  double quantum_;
  std::unordered_set<std::uint64_t> seen_;
};

// The disc placed at centre c ∈ O: radius depth + ε (error ≤ ε by the inscribed-disc argument), or on
// maps the wide disc near c when it is clearly larger — fewer discs where the scan is jagged.
Disc disc_at(const ObstacleGeometry& geometry, const std::optional<SubcellReach>& reach, const Vec2& c, double eps) {
  const double slack = 1e-9;  // keeps r − δ ≤ ε after the exact recomputation of δ
  const double depth = geometry.approx_boundary_distance(c);
  Disc disc{c, depth + eps - slack};
  if (reach) {
    // A disc that swallows notches and bumps of the scan yet stays within ε of O (proven by the
    // certifier's subdivision); kept when it beats the inscribed-disc radius.
    const Disc wide = reach->disc_near(c);
    if (wide.radius_m > disc.radius_m + 0.25 * eps && geometry.contains(wide.center)) disc = wide;
  }
  return disc;
}

}  // namespace

CandidateDiscs candidate_discs(const ObstacleGeometry& geometry, const DiscCoverOptions& options,
                               const std::vector<Piece>& pieces, const std::vector<bool>& covered,
                               double longest_piece) {
  const double eps = options.epsilon_m;
  // The search structures: wide-disc radii (maps), the piece buckets, the depth grid, tried centres.
  const Box bounds = geometry.bounds();
  std::optional<SubcellReach> reach;
  if (geometry.map() && options.wide_discs) reach.emplace(geometry.map()->mask, eps);
  const double cell = std::max(4.0 * longest_piece, 0.25);
  PieceGrid grid(pieces, bounds, cell);
  const std::vector<double> depths = depth_multiples(longest_piece, options.max_depth_m);
  CentreSet seen(bounds, 0.125 * std::min(longest_piece, eps));
  CandidateDiscs out;
  std::vector<int> scratch;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (covered[k]) continue;
    const double base = 0.5 * (pieces[k].p1 - pieces[k].p0).norm();
    for (double m : depths) {
      // Walk inward along the normal until the centre leaves O or gets too deep.
      const Vec2 c = pieces[k].mid + pieces[k].inward * (m * base);
      if (m * base > options.max_depth_m || !geometry.contains(c)) break;
      if (!seen.insert(c)) continue;
      // Keep the disc when it covers at least one piece, with the pieces it covers.
      const Disc disc = disc_at(geometry, reach, c, eps);
      grid.covered(disc, scratch);
      if (scratch.empty()) continue;
      out.discs.push_back(disc);
      out.lists.insert(out.lists.end(), scratch.begin(), scratch.end());
      out.offsets.push_back(out.lists.size());
    }
  }
  return out;
}

}  // namespace certnav::detail
