#pragma once
// One run from a scene file to its run directory, the way `certnav simulate` does it (DESIGN §5): the
// scene loaded and cut to its first robots, the command line's limits applied, prepared, simulated and
// written with its manifest. The command line, `certnav check --rerun`, `certnav demo` and the Python
// module all call this, so the same request writes the same bytes whichever of them asked.

#include "certnav/sim/simulation.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace certnav {

/// \brief What a run is asked, as the manifest's invocation records it.
struct RunRequest {
  std::string scene;  ///< the scene file; with scene_value, where the scene's copy is written
  /// A scene already in memory (the Python module's Scene: cut, or built from a map), run instead of reading
  /// `scene`. Its resolved form (scene.resolved.json's scene: every value explicit, the map by absolute path)
  /// is written to `scene` when the run's outputs are, so that the manifest's scene input is a file holding
  /// exactly what ran, and the run is checked and re-run (`certnav check --rerun`) like any other. `scene`
  /// must then be free: absent, holding those bytes already, or the scene input of the run directory `out`
  /// that this run replaces (the previous run's copy); anything else is refused before any work.
  std::optional<Scene> scene_value;
  Method method = Method::kField;
  std::size_t robots = 0;  ///< 0: all of the scene's robots
  std::uint64_t seed = 1;
  std::optional<double> timeout_s;          ///< replaces executive.timeout_s
  std::optional<double> planning_budget_s;  ///< replaces executive.planning_budget_s
  /// The edition of the parameters' defaults the scene file's absent fields take (lib/parameters.hpp): an
  /// earlier one reproduces runs recorded with it (`certnav check --rerun` passes the manifest's).
  int parameter_defaults = kParameterDefaults;
  std::string out = "certnav-run";  ///< the run directory
  ControlLaw law = ControlLaw::kCorrected;
  /// None: the method's default (default_planner: the hybrid's portfolio, the centralized baseline's EST).
  /// The hybrid with EST is the paper's Alg. 2; the portfolio is the hybrid's only.
  std::optional<PlannerChoice> planner;
  bool plain_trace = false;  ///< trace.csv instead of trace.csv.gz
  /// Versions of libraries the caller links and sim does not (the command line's TBB), for summary.json.
  nlohmann::json caller_versions = nlohmann::json::object();
};

/// \brief A finished run: the scene as it ran (cut, with the limits applied) and what happened.
struct CompletedRun {
  Scene scene;
  SimulationResult result;
  /// \brief DESIGN §5's exit code: 0 success with every monitor clean, 3 an integrator failure, else 1.
  [[nodiscard]] int exit_code() const;
};

/// \brief Hears a line for a person (progress, or a world's warning); may be empty.
using LineSink = std::function<void(const std::string&)>;

/// \brief Runs `request` and writes its run directory. InputError (before any work where it can) for a
/// bad scene, a bad name (method, law, planner), a limit ≤ 0, an output directory holding other files or
/// (scene_value) a scene copy path holding another file (field "scene copy").
CompletedRun simulate_run(const RunRequest& request, const LineSink& progress = {}, const LineSink& warn = {});

}  // namespace certnav
