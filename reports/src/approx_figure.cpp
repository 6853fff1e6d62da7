#include "certnav/reports/approx_figure.hpp"

#include "svg_writer.hpp"

#include <fmt/format.h>

namespace certnav {

std::string approx_svg(const World& world, const DiscCover& cover, const std::vector<RobotSpec>& robots,
                       const ApproxFigureCaption& caption) {
  const Box view = world.workspace;
  SvgWriter svg(view, 1400.0);
  svg.title(caption.title, caption.subtitle);
  svg.begin_world();
  if (world.geometry.map()) svg.raster(*world.geometry.map());
  // Light fills and thin outlines: thousands of overlapping discs must not hide the map beneath.
  svg.polygons(world.geometry.polygons(), "#3b6fb6", 0.18, "#1d3f73");
  for (std::size_t k = 0; k < cover.discs.size(); ++k) {
    const bool exact = k < cover.exact_circle_count;
    svg.circle(cover.discs[k], exact ? "#7a7a7a" : "#f28e2b", exact ? 0.5 : 0.06, exact ? "#555555" : "#d9480f");
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string colour = SvgWriter::palette(i);
    svg.circle({robots[i].start, robots[i].radius_m}, colour, 0.85, "#000000");
    svg.star(robots[i].goal, robots[i].radius_m, colour);
  }
  svg.end_world();
  svg.legend({{"#3b6fb6", "exact obstacle polygons"},
              {"#f28e2b", fmt::format("{} cover discs", cover.discs.size() - cover.exact_circle_count)},
              {"#7a7a7a", "circular obstacles (exact)"},
              {"#e06666", "free cells dropped (not connected)"}});
  return svg.finish();
}

}  // namespace certnav
