#pragma once
// The run directory of DESIGN §5: summary.json, trace.csv.gz, events.jsonl, scene.resolved.json and the
// certificates, each written atomically, in the schema of analysis/run_record.hpp that `certnav check`,
// `report` and `bench` read.

#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/sim/simulation.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace certnav {

struct RunDescription {
  Method method = Method::kField;
  ControlLaw law = ControlLaw::kCorrected;
  std::optional<PlannerChoice> planner;  ///< the planner that ran; none for the field
  std::uint64_t seed = 0;
  double wall_time_s = 0.0;
  const DiscCover* cover = nullptr;
  const CoverCertificate* cover_certificate = nullptr;
  /// The scene file's robot count was cut to the first `robots` (0: all), and these limits replaced
  /// the scene's (the command line's --timeout, --planning-budget).
  std::size_t robots = 0;
  std::optional<double> timeout_s;
  std::optional<double> planning_budget_s;
  int parameter_defaults = kParameterDefaults;  ///< the defaults' edition the scene was resolved with
  /// trace.csv(.gz)'s bytes as built while the run went (sim's TraceText); null: formatted from the rows.
  const std::string* trace_bytes = nullptr;
  bool compress_trace = true;  ///< trace.csv.gz (default) or trace.csv
  [[nodiscard]] const char* trace_file() const { return compress_trace ? run_files::kTrace : run_files::kPlainTrace; }
  /// Versions of libraries the caller links and sim does not (the command line's TBB), added to
  /// summary.json's `versions`.
  nlohmann::json caller_versions = nlohmann::json::object();
};

/// \brief summary.json's content, the typed record of analysis/run_summary.hpp (its costs vary between
/// identical runs: summary_keys()). "warnings" (the world's: what the map import did not apply) is written
/// only when there are any.
RunSummary run_summary(const Scene& scene, const World& world, const SimulationResult& result,
                       const RunDescription& run);

/// \brief manifest.json: what the run was made of and what it wrote — the SHA-256 of every input byte
/// (scene file, map YAML, map image) and of every output file, the invocation (method, law, planner,
/// seed, robots, the limits given on the command line) and certnav's version. `certnav check` verifies
/// it and re-resolves the scene from it; `certnav check --rerun` re-runs it.
/// The outputs are filled in by write_run_outputs as it writes them.
RunManifest run_manifest(const Scene& scene, const World& world, const RunDescription& run);

/// \brief The versions of certnav and of every library it was built with.
nlohmann::json library_versions();

/// \brief Refuses (InputError naming the directory and a file) an output directory that holds anything
/// but the files of a run: a run is written only into an empty directory or over a previous run.
/// Called before any work, so that bad input costs nothing.
void check_output_directory(const std::filesystem::path& dir);

/// \brief Writes the run's files into `dir` (created if missing). The files of a previous run in `dir`
/// are removed first, so the directory never mixes two runs.
void write_run_outputs(const std::filesystem::path& dir, const Scene& scene, const World& world,
                       const SimulationResult& result, const RunDescription& run);

}  // namespace certnav
