#pragma once
// Outward-rounded elementary operations on enclosures [lo, hi] of exact reals. IEEE-754 sqrt, + and −
// are correctly rounded to nearest, so stepping one ulp outward gives a rigorous bound.

#include <cmath>
#include <limits>
#include <utility>

namespace certnav::detail {

inline double down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
inline double up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

/// \brief [√lo, √hi] rounded outward, for an enclosure of a non-negative real.
inline std::pair<double, double> sqrt_enclosure(std::pair<double, double> squared) {
  const double lo = squared.first <= 0.0 ? 0.0 : std::max(0.0, down(std::sqrt(squared.first)));
  const double hi = squared.second <= 0.0 ? 0.0 : up(std::sqrt(squared.second));
  return {lo, hi};
}

}  // namespace certnav::detail
