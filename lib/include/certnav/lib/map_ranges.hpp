#pragma once
// The ranges a ROS map's resolution and origin must keep (world_limits.hpp derives them), checked as the
// map is read: each refusal is an InputError naming the YAML file and the field.

#include "certnav/lib/occupancy_map.hpp"

namespace certnav {

/// \brief The header alone: resolution ≥ WorldLimits::kMinResolution_m, |origin[0]|, |origin[1]| ≤
/// WorldLimits::kMaxCoordinate_m.
void check_map_header_ranges(const RosMapHeader& header);

/// \brief With the image's size: every grid line origin + i·resolution (0 ≤ i ≤ width, and height)
/// within ±WorldLimits::kMaxCoordinate_m — the resolution named when the extent alone exceeds it.
void check_map_extent(const RosMapHeader& header, long width, long height);

/// \brief Against the disc cover's ε: resolution within [ε/kMaxEpsilonPerCell, kMaxCellPerEpsilon·ε], where
/// the cover's work per pixel is bounded.
void check_map_cell_for_cover(const RosMapHeader& header, double epsilon_m);

}  // namespace certnav
