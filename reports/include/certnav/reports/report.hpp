#pragma once
// `certnav report DIR... --out OUT` (DESIGN §5): one self-contained index.html (no fetches: the
// figures are embedded as data URIs) plus every figure as an SVG file in OUT/figures.
//  - a run directory (summary.json): the scene with exact polygons, discs, starts and goals, each
//    robot's trajectory and every escape path with its certified tube; V(t) against its bound; funnel
//    margins; minimum clearance over time; the offline check's verdicts with their witnesses; the
//    certificates; events; every parameter and version;
//  - a bench directory (runs.jsonl): the paper's cactus plots (solved runs against total planning
//    time, log axis) per scene and robot count, one line per method, and the tables;
//  - a falsification directory (falsify.json, certnav falsify): the verdict in words, the margin of
//    every run against the run index with the smallest so far, the worst runs, and the worst run's
//    own section (DIR/worst is a run directory).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace certnav {

struct ReportSummary {
  std::size_t runs = 0;
  std::size_t benches = 0;
  std::size_t falsifications = 0;  ///< falsify directories (their worst runs are counted in runs)
  std::size_t figures = 0;
};

/// \throws InputError when an input is not a run, bench, falsify or approx directory (or is damaged).
ReportSummary write_report(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out,
                           const std::function<void(const std::string&)>& progress = {});

}  // namespace certnav
