#pragma once
// approx.svg: the map as classified (free white, occupied black, unknown grey, free cells dropped by
// the free-region rule tinted red), the exact obstacle polygons, the discs and the robots, so that a
// person can judge a cover at a glance. Self-contained SVG (the raster is an embedded PNG).

#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"

#include <string>

namespace certnav {

struct ApproxFigureCaption {
  std::string title;
  std::string subtitle;
};

std::string approx_svg(const World& world, const DiscCover& cover, const std::vector<RobotSpec>& robots,
                       const ApproxFigureCaption& caption);

}  // namespace certnav
