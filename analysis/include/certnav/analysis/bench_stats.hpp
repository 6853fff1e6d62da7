#pragma once
// Experiment statistics for `certnav bench` (DESIGN §3: analysis/ owns them): one record per finished
// run (a line of runs.jsonl), grouped by scene × robot count × method into the paper's tables — success
// rate, median total planning time (the paper's Alg. 2 line 8 time), median wall time, the median and
// largest makespan and flowtime (summary.json's, simulated time), violations — and the cactus data (planning times of
// the solved runs, sorted). A run counts as solved only when it reached `success` with zero violations of any monitor
// and `certnav check` accepted it; runs that hit a cap count as failures, as in the paper.

#include <nlohmann/json.hpp>

#include <optional>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace certnav {

/// \brief What one bench run is: the sweep's coordinates.
struct BenchRunSpec {
  std::string scene;  ///< the scene's file stem (e.g. "scene1")
  std::size_t robots = 0;
  std::string method;  ///< hybrid, centralized or field
  std::uint64_t seed = 1;
  /// Stable identifier, also the run's directory name: scene-N-method-sSEED.
  std::string id() const;
};

/// \brief A finished run: its spec and the fields of its summary.json and check that the tables use.
struct BenchRecord {
  BenchRunSpec spec;
  std::string status;  ///< summary.json's status, or "cap" (wall cap hit) or "crash" (no summary)
  /// `certnav check`'s verdict: every claim holds; unless the sweep proves its runs (`bench --prove`), every claim
  /// but closed_loop.solution, the proof (~100× a run's wall time), and `proved` is absent.
  bool check_holds = false;
  std::optional<bool> proved;  ///< closed_loop.solution's verdict where the sweep ran the proof
  bool solved = false;
  double planning_time_s = 0.0;
  double wall_time_s = 0.0;
  double sim_time_s = 0.0;
  double verification_time_s = 0.0;
  long escapes = 0;
  long violations = 0;  ///< Lyapunov + safety + disturbance + funnel
  double min_clearance_obstacle_m = 0.0;
  double min_clearance_robot_m = 0.0;
  double min_funnel_margin_m = 0.0;  ///< NaN when the run had no escape
  /// summary.json's makespan_s and flowtime_s; NaN when it has none (no success) and in a record written before
  /// bench recorded them (the key absent: unknown).
  double makespan_s = std::numeric_limits<double>::quiet_NaN();
  double flowtime_s = std::numeric_limits<double>::quiet_NaN();
  /// A bound below on the makespan where there is one (planner/route_bound.hpp: each robot's route length
  /// over its top speed in the run, the largest); NaN when unknown (no success; the key absent).
  double makespan_bound_s = std::numeric_limits<double>::quiet_NaN();
};

nlohmann::json record_to_json(const BenchRecord& record);
/// \throws InputError naming `source` and the field when a line is malformed.
BenchRecord record_from_json(const nlohmann::json& j, const std::string& source);

/// \brief Every record of a runs.jsonl (none when the file does not exist yet).
/// \throws InputError naming FILE:LINE for a line that is not a record.
std::vector<BenchRecord> read_bench_records(const std::filesystem::path& file);

/// \brief One row of the tables: a scene × robot count × method.
struct BenchRow {
  std::string scene;
  std::size_t robots = 0;
  std::string method;
  std::size_t runs = 0;
  std::size_t solved = 0;
  std::size_t capped = 0;
  double median_planning_s = 0.0;  ///< over solved runs (NaN when none)
  double median_wall_s = 0.0;      ///< over solved runs (NaN when none)
  /// Over solved runs; NaN when none, or when a solved run's record does not have it (written before bench
  /// recorded it: a median of some of the solved runs would not be the configuration's).
  double median_makespan_s = 0.0;
  double max_makespan_s = 0.0;
  double median_flowtime_s = 0.0;
  double max_flowtime_s = 0.0;
  double median_makespan_bound_s = 0.0;  ///< over solved runs, as the makespan's
  long violations = 0;                   ///< summed over all runs
  std::size_t check_failures = 0;
  long escapes = 0;                       ///< executed escapes, summed over all runs
  std::vector<double> solved_planning_s;  ///< cactus data: sorted planning times of solved runs
};

/// \brief Groups records into rows, in a fixed order (scene, robots, method) whatever the order of
/// the records; duplicates of one run id are an error (a merge of overlapping shards).
std::vector<BenchRow> summarize(const std::vector<BenchRecord>& records);

/// \brief The table as GitHub-flavoured Markdown and as CSV (the same numbers).
std::string rows_to_markdown(const std::vector<BenchRow>& rows);
std::string rows_to_csv(const std::vector<BenchRow>& rows);

double median(std::vector<double> values);

/// \brief Context of an OMPL benchmark log: what `ompl_benchmark_statistics` stores per experiment.
struct OmplLogHeader {
  std::string experiment;  ///< e.g. "scene1-4"
  std::string host;
  std::string date;      ///< ISO 8601
  std::string versions;  ///< certnav and library versions (the log's setup block)
  double time_limit_s = 0.0;
  double total_time_s = 0.0;
};

/// \brief One experiment (a scene × robot count) in OMPL's benchmark log format, one "planner" per
/// method, one run per record: OMPL's `time` (total planning time) and `solved`, plus certnav's
/// fields — status (enum), certified clearances, funnel margin, escapes, violations, verification
/// time, makespan and flowtime (empty when unknown) — so `ompl_benchmark_statistics` loads it into its database and
/// Planner Arena plots it.
std::string ompl_benchmark_log(const OmplLogHeader& header, const std::vector<BenchRecord>& records);

}  // namespace certnav
