// The over-approximation of C_free(r) and its components (header: eq. (1) and the proof).
#include "certnav/lib/reachability.hpp"

#include <algorithm>
#include <cmath>

namespace certnav {
namespace {

constexpr double kBoxSlackM = 1e-6;     // W_r grown by this: a centre on W_r's edge is never cut off by rounding
constexpr double kEtaM = 1e-9;          // η of eq. (1): covers the rounding of h and of dist⁺ + h
constexpr double kMaxCells = 8e6;       // 32 MB of labels
constexpr double kGuessMarginM = 1e-4;  // how far the double-precision guess must clear r to be trusted as a hint

// Half-diagonal of box b seen from c, rounded up by η (the subtractions of nearby doubles may round).
double half_diagonal(const Box& b, const Vec2& c) {
  const double hx = std::max(c.x() - b.min.x(), b.max.x() - c.x());
  const double hy = std::max(c.y() - b.min.y(), b.max.y() - c.y());
  return std::hypot(hx, hy) + kEtaM;
}

int cells_across(double extent_m, double cell_m) { return std::max(1, static_cast<int>(std::ceil(extent_m / cell_m))); }

}  // namespace

double ReachabilityGrid::reachability_cell_m(const Box& workspace, double radius_m) {
  const Vec2 size = workspace.size();
  const double area = std::max(size.x(), 0.0) * std::max(size.y(), 0.0);
  return std::max(radius_m / 8.0, std::sqrt(area / kMaxCells));
}

ReachabilityGrid::ReachabilityGrid(const ObstacleGeometry& geometry, const Box& workspace, double radius_m,
                                   double cell_m)
    : geometry_(geometry), radius_m_(radius_m), cell_m_(cell_m) {
  // The grid covers W_r = [min + r, max − r]² grown by the slack: every valid centre lies in a cell.
  x0_ = workspace.min.x() + radius_m - kBoxSlackM;
  y0_ = workspace.min.y() + radius_m - kBoxSlackM;
  const double x1 = workspace.max.x() - radius_m + kBoxSlackM;
  const double y1 = workspace.max.y() - radius_m + kBoxSlackM;
  width_ = cells_across(x1 - x0_, cell_m_);
  height_ = cells_across(y1 - y0_, cell_m_);
  while (xs(width_) < x1) ++width_;  // x0 + i·cell is monotone in i: the cells tile [x0, xs(width)] ⊇ [x0, x1]
  while (ys(height_) < y1) ++height_;
  label_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0);
  classify(0, width_, 0, height_);
}

// The quadtree of the header on the block [i0, i1) × [j0, j1). Keeping a block needs no proof (it only
// weakens the test), so the fast double-precision boundary distance decides that; excluding one needs
// a proof: the exact inside test (dist(c, O) = 0) or the exact enclosure's dist(c, O)⁺ in eq. (1).
void ReachabilityGrid::classify(int i0, int i1, int j0, int j1) {
  const Box block{{xs(i0), ys(j0)}, {xs(i1), ys(j1)}};
  const Vec2 c = 0.5 * (block.min + block.max);
  const double h = half_diagonal(block, c);
  const bool single = i1 - i0 == 1 && j1 - j0 == 1;
  const double guess = geometry_.approx_boundary_distance(c);  // picks the proof to try, proves nothing
  ++queries_;
  if (geometry_.contains(c)) {
    if (h + kEtaM < radius_m_) return;                                                    // eq. (1) with dist(c, O) = 0
    if (guess > h + kGuessMarginM && geometry_.boundary_distance(c).lower_m > h) return;  // the block lies in O
  } else if (guess - h > radius_m_ + kGuessMarginM) {
    fill(i0, i1, j0, j1);  // every point valid, by the guess
    return;
  } else if (guess + h < radius_m_ - kGuessMarginM && geometry_.distance(c).upper_m + h + kEtaM < radius_m_) {
    return;  // eq. (1)
  }
  if (single) {  // not proven empty
    fill(i0, i1, j0, j1);
    return;
  }
  const int im = i1 - i0 > 1 ? (i0 + i1) / 2 : i1;
  const int jm = j1 - j0 > 1 ? (j0 + j1) / 2 : j1;
  classify(i0, im, j0, jm);
  if (im < i1) classify(im, i1, j0, jm);
  if (jm < j1) classify(i0, im, jm, j1);
  if (im < i1 && jm < j1) classify(im, i1, jm, j1);
}

void ReachabilityGrid::fill(int i0, int i1, int j0, int j1) {
  for (int j = j0; j < j1; ++j) {
    std::fill_n(label_.begin() + static_cast<std::ptrdiff_t>(j) * width_ + i0, i1 - i0, -1);
  }
}

std::size_t ReachabilityGrid::kept_cells() const {
  return static_cast<std::size_t>(std::count_if(label_.begin(), label_.end(), [](std::int32_t l) { return l != 0; }));
}

// 8-connected flood of the kept cells from `cell` (cells sharing a corner share a point of the plane).
void ReachabilityGrid::flood(int cell, std::int32_t label) {
  std::vector<int> stack{cell};
  label_[static_cast<std::size_t>(cell)] = label;
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    const int i = k % width_;
    const int j = k / width_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ni = i + di;
        const int nj = j + dj;
        if (ni < 0 || nj < 0 || ni >= width_ || nj >= height_) continue;
        const int n = nj * width_ + ni;
        if (label_[static_cast<std::size_t>(n)] != -1) continue;
        label_[static_cast<std::size_t>(n)] = label;
        stack.push_back(n);
      }
    }
  }
}

// The component of a kept cell whose closed box contains p, or 0 when there is none (p is then no valid
// centre, or lies outside W_r). All kept cells containing p are neighbours, so any one will do.
int ReachabilityGrid::component_of(const Vec2& p) {
  const int ic = std::clamp(static_cast<int>(std::floor((p.x() - x0_) / cell_m_)), 0, width_ - 1);
  const int jc = std::clamp(static_cast<int>(std::floor((p.y() - y0_) / cell_m_)), 0, height_ - 1);
  for (int j = std::max(jc - 1, 0); j <= std::min(jc + 1, height_ - 1); ++j) {
    if (p.y() < ys(j) || p.y() > ys(j + 1)) continue;
    for (int i = std::max(ic - 1, 0); i <= std::min(ic + 1, width_ - 1); ++i) {
      if (p.x() < xs(i) || p.x() > xs(i + 1)) continue;
      const int k = j * width_ + i;
      if (label_[static_cast<std::size_t>(k)] == 0) continue;
      if (label_[static_cast<std::size_t>(k)] == -1) flood(k, next_label_++);
      return label_[static_cast<std::size_t>(k)];
    }
  }
  return 0;
}

bool ReachabilityGrid::may_connect(const Vec2& a, const Vec2& b) {
  const int la = component_of(a);
  const int lb = component_of(b);
  return la == 0 || lb == 0 || la == lb;
}

}  // namespace certnav
