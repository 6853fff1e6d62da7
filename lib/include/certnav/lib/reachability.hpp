#pragma once
// Is a robot's goal reachable by its disc at all? A rigorous test that refuses only instances proven
// unsolvable, and a witness of where the map blocks the robot.
//
// The question (obstacles only; the other robots can move): is there a path from s to g inside
//   C_free(r) = { c ∈ W_r : dist(c, O) ≥ r },   W_r = the workspace box shrunk by r,
// the centres where the robot's closed disc of radius r stays clear of the obstacle set O and inside the
// workspace? A grid can miss a passage narrower than its cells, so this never asks whether a grid path
// exists; it over-approximates C_free(r) instead and refuses only what the over-approximation separates.
//
// The over-approximation. A grid of closed cells covers W_r (grown by a 1 µm slack for rounding). A
// cell Q with centre c and half-diagonal h is *excluded* only when
//   dist(c, O)⁺ + h + η < r,                                                                   (1)
// with dist(c, O)⁺ the rigorous upper bound of ObstacleGeometry::distance and η = 1 nm covering the
// doubles' rounding of h and of the sum. dist(·, O) is 1-Lipschitz, so every p ∈ Q has
// dist(p, O) ≤ dist(c, O) + ‖p − c‖ < r: Q holds no valid centre. Every other cell is kept, so the kept
// cells K cover C_free(r).
//
// The proof of disconnection. Two closed cells that share a point are 8-neighbours, so the unions of
// the 8-connected components of K are closed and pairwise disjoint. A path in C_free(r) is a connected
// set covered by them, so it lies in one: if the cells of s and g are in different components, no path
// exists. The argument holds at any cell size; a coarser grid only refuses less (a door in a wall at
// least a cell thick is found when its half-width plus h stays below r, eq. (1)). Cells are decided by a
// quadtree: a block is excluded whole by (1) on its own centre and half-diagonal (or when the exact
// inside test puts c in O, so dist(c, O) = 0, with h < r, or the block inside O), kept whole when the
// fast double-precision boundary distance says every point is valid (a wrong "kept" only weakens the
// test, never its soundness: keeping needs no proof), and split otherwise, down to single cells, which
// are kept unless excluded. Cost: a few queries per block, so mostly along the curve dist = r.
//
// The witness (not part of the proof): on a grid of cell centres with clearance
// κ(p) = min(dist(p, O), dist(p, ∂W)), the widest way from s to g (the path maximising the least κ,
// a bottleneck search) and the cell where that least κ is attained: its location and the passage's
// width 2κ there, against the robot's 2r.

#include "certnav/lib/obstacle_geometry.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/types.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace certnav {

struct World;

/// \brief The kept cells of the over-approximation of C_free(r) (header comment, eq. (1)) and their
/// 8-connected components, labelled lazily (only those of the points asked about).
class ReachabilityGrid {
 public:
  /// \param cell_m the cell size; reachability_cell_m gives the default for a radius.
  ReachabilityGrid(const ObstacleGeometry& geometry, const Box& workspace, double radius_m, double cell_m);

  /// \brief The default cell: r/8, coarsened so the grid holds at most 8·10⁶ cells.
  static double reachability_cell_m(const Box& workspace, double radius_m);

  /// \brief False only when a and b are proven in different components (no path of the disc joins
  /// them). True also when a or b is no valid centre (the robot checks refuse those first).
  bool may_connect(const Vec2& a, const Vec2& b);

  [[nodiscard]] double cell_m() const { return cell_m_; }
  [[nodiscard]] std::size_t kept_cells() const;
  [[nodiscard]] std::size_t distance_queries() const { return queries_; }

 private:
  double xs(int i) const { return x0_ + i * cell_m_; }
  double ys(int j) const { return y0_ + j * cell_m_; }
  void classify(int i0, int i1, int j0, int j1);
  void fill(int i0, int i1, int j0, int j1);
  int component_of(const Vec2& p);
  void flood(int cell, std::int32_t label);

  const ObstacleGeometry& geometry_;
  double radius_m_;
  double cell_m_;
  double x0_ = 0.0, y0_ = 0.0;
  int width_ = 0, height_ = 0;
  std::vector<std::int32_t> label_;  ///< 0 excluded, −1 kept and not yet labelled, k > 0 component k
  std::int32_t next_label_ = 1;
  std::size_t queries_ = 0;
};

/// \brief Where the widest way from a to b narrows most (header comment, "the witness").
struct NarrowestPassage {
  Vec2 at{0.0, 0.0};
  double width_m = 0.0;  ///< 2κ at `at`; 0 when every way crosses an obstacle
};

/// \brief The bottleneck search of the witness on a grid of cells of at least `cell_m` (coarsened to at
/// most 2·10⁶ cells over the workspace). A heuristic for the message; the refusal is the grid's proof.
NarrowestPassage narrowest_passage(const ObstacleGeometry& geometry, const Box& workspace, const Vec2& a, const Vec2& b,
                                   double cell_m);

/// \brief InputError on `robots[i].goal` for the first robot whose goal is proven unreachable by its
/// disc from its start (one grid per distinct radius), naming the robot, its radius and the narrowest
/// passage of the widest way. Assumes the other robot checks passed (starts and goals valid centres).
void check_goals_reachable(const Scene& scene, const World& world);

}  // namespace certnav
