#pragma once
// The range of world coordinates and of map cells certnav computes with, and why (docs/scene-format.md,
// "Ranges"). Inputs outside it are refused when they are read, naming the field, instead of hanging
// the disc cover or overflowing a squared distance later.
//
// Coordinates: every point a scene gives (workspace, polygon vertices, circle centres, robot starts and
// goals, crop, seed point) and every grid line origin + i·resolution of a map lies within ±kMaxCoordinate_m
// (1000 km: beyond any floor plan or site map). Two reasons:
//  * finite: a squared distance is then at most about (2·10⁶ m)² = 4·10¹² m², and the potential's sums over
//    robots and discs stay hundreds of orders of magnitude below DBL_MAX; at 1e308 the first (x − y)²
//    overflows.
//  * resolved: below 2^20 m doubles are at most 2^-33 m ≈ 1.2e-10 m apart, under the one-nanometre
//    allowances that cover rounding in the reachability proof (η) and in the geometry's enclosures; at
//    2^30 m they would be 2.4e-7 m apart, larger than those allowances, and at 1e15 m a 5 cm map's grid
//    lines merge (0.125 m apart).
// Map cells: resolution ≥ kMinResolution_m, the smallest ε a cover accepts (ApproxParameters), so that
// the cover's 1 nm slacks stay a thousandth of a cell and a cell spans over 8000 doubles anywhere in
// range; the image's extent W·resolution (and with it |origin| + extent) is at most kMaxCoordinate_m.
// Cover size, against the cover's ε (known once the scene's parameters and the command line are): a
// pixel edge is split into ⌈resolution/(4ε)⌉ pieces, the wide-disc search scans the pixels within
// 0.95·ε/resolution of each free pixel, and each candidate disc claims the pieces within about ε of it.
// With resolution ≤ kMaxCellPerEpsilon·ε (at most 16 pieces an edge) and ε ≤ kMaxEpsilonPerCell·resolution
// (a search window of at most 63 × 63 pixels), the cover's pieces, candidates and their lists are at most
// a fixed multiple of the image's pixels, which MapLimits bounds. Measured on MIT Building 31 (693 × 648
// pixels of 0.05 m): ε = resolution/50 took 27 s, ε = 40·resolution 22 s and 1.3 GB, ε = 64·resolution
// 96 s and 3 GB; at resolution 1e-9 m and ε = 0.05 m (ε/resolution = 5·10⁷) the wide-disc
// search did not end.

namespace certnav {

struct WorldLimits {
  static constexpr double kMaxCoordinate_m = 1e6;
  static constexpr double kMinResolution_m = 1e-6;
  static constexpr double kMaxCellPerEpsilon = 64.0;  ///< resolution / ε at most
  static constexpr double kMaxEpsilonPerCell = 32.0;  ///< ε / resolution at most
};

}  // namespace certnav
