#include "certnav/lib/map_ranges.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/lib/world_limits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace certnav {
namespace {

constexpr double kMax = WorldLimits::kMaxCoordinate_m;
static_assert(WorldLimits::kMinResolution_m == ApproxParameters::kMinEpsilon_m,
              "the finest cell is the finest epsilon");

void check_origin(const RosMapHeader& h, double origin, double extent, const char* field) {
  // The first grid line is the origin, the last origin + extent: both within ±kMax.
  if (origin >= -kMax && origin + extent <= kMax) return;
  const std::string expected =
      extent == 0.0 ? fmt::format("a coordinate within ±{} m", kMax)
                    : fmt::format("a coordinate in [{}, {}] m, so that the map ({} m from it) stays within ±{} m",
                                  -kMax, kMax - extent, extent, kMax);
  throw InputError(h.yaml_file, field, expected, fmt::format("{}", origin));
}

}  // namespace

void check_map_header_ranges(const RosMapHeader& h) {
  if (!(h.resolution_m >= WorldLimits::kMinResolution_m)) {
    throw InputError(h.yaml_file, "resolution",
                     fmt::format("a number >= {} (metres per cell; the smallest epsilon a cover accepts)",
                                 WorldLimits::kMinResolution_m),
                     fmt::format("{}", h.resolution_m));
  }
  check_origin(h, h.origin.x(), 0.0, "origin[0]");
  check_origin(h, h.origin.y(), 0.0, "origin[1]");
}

void check_map_extent(const RosMapHeader& h, long width, long height) {
  const auto side = static_cast<double>(std::max(width, height));
  if (!(side * h.resolution_m <= kMax)) {
    throw InputError(h.yaml_file, "resolution",
                     fmt::format("at most {} m per cell for a {} x {} image (its extent within {} m)", kMax / side,
                                 width, height, kMax),
                     fmt::format("{}", h.resolution_m));
  }
  check_origin(h, h.origin.x(), static_cast<double>(width) * h.resolution_m, "origin[0]");
  check_origin(h, h.origin.y(), static_cast<double>(height) * h.resolution_m, "origin[1]");
}

void check_map_cell_for_cover(const RosMapHeader& h, double epsilon_m) {
  const double finest = epsilon_m / WorldLimits::kMaxEpsilonPerCell;
  const double coarsest = epsilon_m * WorldLimits::kMaxCellPerEpsilon;
  if (!(h.resolution_m >= finest && h.resolution_m <= coarsest)) {
    throw InputError(
        h.yaml_file, "resolution",
        fmt::format("a cell from epsilon/{} = {} m to {}·epsilon = {} m for the disc cover's epsilon = {} "
                    "m (the scene's parameters.approx.epsilon_m, or approx --epsilon)",
                    WorldLimits::kMaxEpsilonPerCell, finest, WorldLimits::kMaxCellPerEpsilon, coarsest, epsilon_m),
        fmt::format("{}", h.resolution_m));
  }
}

}  // namespace certnav
