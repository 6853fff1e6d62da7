#pragma once
// The vocabulary of `certnav check` (run_check.hpp): a claim's verdict, the Lyapunov points its replay
// recomputes, and the options of a check. A header of its own so that the check's rooms in analysis/src
// (check_inputs, escape_claims, trace_replay) speak it without including the check's public facade.

#include <filesystem>
#include <optional>
#include <string>

namespace certnav {

/// \brief One claim of a run and what the check found of it.
struct ClaimVerdict {
  std::string claim;
  bool holds = false;
  std::string detail;
  bool checked = true;  ///< false: the claim could not be recomputed (it does not hold as evidence)
};

/// \brief V at a field row and V(t_a) + ∫ bound since its phase began, as the check's replay computed
/// them (the actual disturbance; Simpson's rule on the interpolant).
struct LyapunovPoint {
  double t = 0.0;
  double v = 0.0;
  double bound = 0.0;
  bool phase_start = false;  ///< a field phase begins here (the bound restarts from V)
};

struct CheckOptions {
  /// Where to look for the run's inputs when they are no longer at the absolute paths the manifest
  /// records (a run directory moved to another machine or clone): the recorded path's trailing parts
  /// under this folder, longest first (for /a/b/scenes/maps/m.yaml: DIR/scenes/maps/m.yaml ...
  /// DIR/m.yaml). A file found there counts only when its SHA-256 is the recorded one, and only for an
  /// input whose recorded path no longer exists (a file there with other bytes is the input changed).
  std::optional<std::filesystem::path> inputs_root;
  /// `certnav check --scene FILE`: the run must have read exactly FILE's bytes as its scene (claim
  /// inputs.pinned_scene), so that a reviewer ties the verdict to the scene they trust.
  std::optional<std::filesystem::path> pinned_scene;
  /// The bundled scenes' folder, to say whether the run's scene is one of them (by name and bytes).
  std::optional<std::filesystem::path> bundled_scenes;
  /// The closed-loop proof of DESIGN §4 (claim closed_loop.solution); `certnav check --skip-proof` leaves it
  /// unchecked, and the check cannot pass then.
  bool prove_closed_loop = true;
  /// `certnav check --proof-from T`, a diagnostic: the proof starts at the first knot at or after T [s], from
  /// the row there, so that a refusal late in a long run is reached in seconds. What it finds is printed, and
  /// the claim is NOT CHECKED (nothing before T is proven), so the check cannot pass.
  std::optional<double> proof_from_s;
  /// Threads the closed-loop proof runs on (`certnav check --jobs`; its findings are the same for any number).
  unsigned proof_threads = 1;
};

}  // namespace certnav
