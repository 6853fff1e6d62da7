#pragma once
// `certnav check DIR`: re-checks a run directory offline, trusting none of the run's claims. From the
// manifest it verifies every output file's bytes and re-reads the scene the run names (its bytes, and
// the scene it resolves to against scene.resolved.json); it rebuilds the exact obstacles and the
// certified disc cover; it reconstructs every executed escape from the trace and ties its certificate
// to the run; it replays the trace through the closed loop of the scene (step defects) and through every
// monitor (safety at and between rows, Lyapunov with the actual disturbance, funnel, disturbance,
// workspace, barrier margins); and it compares every claim of summary.json and events.jsonl with what it
// found. Each claim gets a verdict; a claim it cannot recompute is "not checked", never "holds".

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/prepared_scene.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace certnav {

struct RunCheckReport {
  std::vector<ClaimVerdict> verdicts;
  std::optional<RunStatus> status;  ///< the run's status, as checked
  /// The scene the verdicts are about: name, file, SHA-256, bundled or not, the parameters off their defaults.
  std::string scene;
  /// The scene as the check rebuilt it from scene.resolved.json (world, certified cover), when it got
  /// that far: the report draws with it instead of building it a second time.
  std::shared_ptr<const PreparedScene> prepared;
  /// The trace as the check read it, when it did (the report draws it instead of parsing it again).
  std::shared_ptr<const RunTrace> trace;
  /// V and its bound at every field row, when the replay ran (the report plots these).
  std::vector<LyapunovPoint> lyapunov;
  /// What the check measured without claiming it (the closed-loop proof's findings per phase kind, the cubic replay's
  /// defects), for a person.
  std::vector<std::string> measurements;
  /// \brief Every claim recomputed and holding.
  [[nodiscard]] bool all_hold() const;
  /// \brief Every claim but `claim` recomputed and holding (a sweep's check without the proof).
  [[nodiscard]] bool all_hold_but(std::string_view claim) const;
  /// \brief The verdict of `claim`, if the check has one.
  [[nodiscard]] const ClaimVerdict* verdict(std::string_view claim) const;
  /// \brief all_hold() and the run succeeded: exit code 0 of `certnav check`.
  [[nodiscard]] bool passed() const { return all_hold() && status == RunStatus::kSuccess; }
};

/// \brief Where the input of `recorded` is now: its recorded path or a file under options.inputs_root,
/// either with the recorded SHA-256; nothing when neither exists with those bytes.
std::optional<std::filesystem::path> locate_input(const RunManifest::Input& recorded, const CheckOptions& options);

/// \brief Checks the run in `dir`; missing or malformed files are InputErrors (exit code 2), except the
/// trace, whose absence leaves every claim that needs it "not checked".
RunCheckReport check_run(const std::filesystem::path& dir, const CheckOptions& options = {});

}  // namespace certnav
