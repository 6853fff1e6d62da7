#pragma once
// A run's section of the report, in two rooms: run_section.cpp reads the run and writes its header, tables
// and verdict; run_figures.cpp draws its figures (scene, Lyapunov, clearance, funnels). This is what both
// see of a run, read once.

#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "report_parts.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace certnav::report_parts {

struct Escape {
  std::string file;
  double t_start = 0.0;
  std::vector<int> moved;
  std::vector<std::vector<Vec2>> path;
  std::map<int, Vec2> stationary;
  nlohmann::json certificate;
};

// Everything a run's section shows, read once.
struct RunView {
  RunSummary summary;
  Scene scene;
  Parameters params;
  std::shared_ptr<const World> world_owner;  ///< the check's (inside its PreparedScene) or built here
  const World& world;
  std::size_t n;
  std::vector<double> radii;
  std::vector<Vec2> goals;
  DiscCover cover;
  bool has_trace;
  RunTrace trace;
  std::vector<Escape> escapes;
  RunCheckReport check;
  std::string prefix;
};

#define CERTNAV_RUN_VIEW                                                                                              \
  [[maybe_unused]] const auto& [summary, scene, params, world_owner, world, n, radii, goals, cover, has_trace, trace, \
                                escapes, check, prefix] = view

/// \brief The figures of a run's section, each added to `figures`; the HTML that embeds them.
std::string scene_figure(const RunView& view, Figures& figures);
std::string lyapunov_figure(const RunView& view, Figures& figures);
std::string clearance_figure(const RunView& view, Figures& figures);
std::string funnel_figure(const RunView& view, Figures& figures);

}  // namespace certnav::report_parts
