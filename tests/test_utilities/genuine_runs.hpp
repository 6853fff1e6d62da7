#pragma once
// Genuine run directories for the in-process tests of `certnav check` and the report: a scene file run
// through simulate_run (the path `certnav simulate` takes) into a folder, copies of it to damage, and
// the files of a run read the way the check reads them before it hands them to its rooms.

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/sim/simulate_run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace certnav::test {

/// \brief The check's options without the closed-loop proof (claim closed_loop.solution not checked), for
/// tests of the other claims: the proof has its own must-pass and must-fail tests
/// (tests/analysis/trace_replay_test.cpp, tests/cli/check_prove_test.cpp), and it costs 2–15× a run.
inline CheckOptions without_proof(CheckOptions options = {}) {
  options.prove_closed_loop = false;
  return options;
}

inline const std::string kScene1 = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";

/// The edition of the parameters' defaults whose runs the tests' scenarios were built on: the paper's gains
/// (k_goal 0.01), under which Scene 1's robots meet in the field's local minima and escape. Today's gains
/// (edition 3) bring most of them home without one.
constexpr int kPaperGains = 2;

/// \brief Simulates Scene 1's first four robots (or `scene`'s) with `method`, `planner` (none: the method's
/// default) and `seed`, and writes the run directory at `out` (which must not hold other files).
inline std::filesystem::path make_run(const std::filesystem::path& out, Method method,
                                      std::optional<PlannerChoice> planner = std::nullopt, std::uint64_t seed = 1,
                                      const std::string& scene = kScene1) {
  RunRequest request;
  request.scene = scene;
  request.method = method;
  request.planner = planner;
  request.seed = seed;
  request.robots = 4;
  request.out = out.string();
  request.parameter_defaults = kPaperGains;
  simulate_run(request);
  return out;
}

/// \brief A copy of the run directory `run` at `to`, to damage.
inline std::filesystem::path copy_run(const std::filesystem::path& run, const std::filesystem::path& to) {
  std::filesystem::copy(run, to, std::filesystem::copy_options::recursive);
  return to;
}

inline nlohmann::json read_json(const std::filesystem::path& file) { return parse_json_file(file.string()); }

inline void write_json(const std::filesystem::path& file, const nlohmann::json& document) {
  std::ofstream(file, std::ios::binary) << document.dump(2) << "\n";
}

/// \brief A forger's last step: the manifest's output digests made to match every file now in `dir`.
inline void rehash_outputs(const std::filesystem::path& dir) {
  nlohmann::json manifest = read_json(dir / run_files::kManifest);
  nlohmann::json outputs = nlohmann::json::object();
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string name = std::filesystem::relative(entry.path(), dir).generic_string();
    if (entry.is_regular_file() && name != run_files::kManifest) outputs[name] = *file_sha256(entry.path());
  }
  manifest["outputs"] = outputs;
  write_json(dir / run_files::kManifest, manifest);
}

/// \brief What `certnav check` reads of a run directory before its rooms look at it: the summary, the scene
/// of scene.resolved.json prepared (exact obstacles, certified cover), the funnel recomputed from it
/// (planning methods), the trace and the events.
struct RunFiles {
  RunSummary summary;
  PreparedScene prepared;
  Funnel funnel;
  RunTrace trace;
  std::vector<MonitorEvent> events;
};

inline RunFiles read_run_files(const std::filesystem::path& dir) {
  RunSummary summary = read_run_summary(dir);
  PreparedScene prepared = prepare_scene(load_resolved_scene(dir));
  const Funnel funnel = summary.method == Method::kField ? Funnel{} : choose_funnel(prepared.scene, prepared.cover);
  RunTrace trace = read_trace(run_files::trace_in(dir), prepared.scene.robots.size());
  std::vector<MonitorEvent> events = read_events(dir / run_files::kEvents);
  return {std::move(summary), std::move(prepared), funnel, std::move(trace), std::move(events)};
}

/// \brief Whether some verdict of `claim` fails (does not hold, or was not checked).
inline bool fails(const std::vector<ClaimVerdict>& verdicts, const std::string& claim) {
  return std::any_of(verdicts.begin(), verdicts.end(),
                     [&](const ClaimVerdict& v) { return v.claim == claim && !(v.holds && v.checked); });
}

/// \brief The verdicts one per line, as `certnav check` prints them (for a failing test's message).
inline std::string verdicts_text(const std::vector<ClaimVerdict>& verdicts) {
  std::string out;
  for (const ClaimVerdict& v : verdicts) {
    out += v.claim + " " + (!v.checked ? "NOT CHECKED" : v.holds ? "holds" : "FAILS") + "  " + v.detail + "\n";
  }
  return out;
}

/// \brief The first verdict of `claim`; a verdict named "(none)" that fails when there is none.
inline ClaimVerdict verdict_of(const std::vector<ClaimVerdict>& verdicts, const std::string& claim) {
  const auto it =
      std::find_if(verdicts.begin(), verdicts.end(), [&](const ClaimVerdict& v) { return v.claim == claim; });
  return it == verdicts.end() ? ClaimVerdict{"(none)", false, "no verdict named " + claim, false} : *it;
}

}  // namespace certnav::test
