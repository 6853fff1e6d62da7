#pragma once
// `certnav check DIR`: re-checks a run directory offline, independently of the simulator that wrote it.
// From scene.resolved.json it rebuilds the exact obstacles; from trace.csv it recomputes the exact
// clearance of every robot at every row; it compares those with the claims of summary.json and the
// events of events.jsonl, and re-verifies every escape certificate from its file. Each claim gets a verdict.

#include <filesystem>
#include <string>
#include <vector>

namespace certnav {

struct ClaimVerdict {
  std::string claim;
  bool holds = false;
  std::string detail;
};

struct RunCheckReport {
  std::vector<ClaimVerdict> verdicts;
  [[nodiscard]] bool all_hold() const;
};

/// \brief Checks the run in `dir`; missing or malformed files are InputErrors (exit code 2).
RunCheckReport check_run(const std::filesystem::path& dir);

}  // namespace certnav
