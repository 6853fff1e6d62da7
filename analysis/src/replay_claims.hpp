#pragma once
// The claims `certnav check` makes of the trace's replay (trace_replay.hpp) and of the closed-loop proof
// (trace_faithfulness.hpp), with what they measured beside them: the solution itself (closed_loop.solution),
// clearance, workspace, barrier margins, Lyapunov, disturbance and funnel on the rows and on X, and the
// summary's monitor figures against the recomputed ones (DESIGN §4).

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "trace_faithfulness.hpp"
#include "trace_replay.hpp"

#include <string>
#include <vector>

namespace certnav {

/// Verdicts, and measurements that are not claims, in the order the check reports them.
struct ClaimsAndMeasurements {
  std::vector<ClaimVerdict> verdicts;
  std::vector<std::string> measurements;
  void add(std::string claim, bool holds, std::string detail) {
    verdicts.push_back({std::move(claim), holds, std::move(detail), true});
  }
};

/// \brief Claim closed_loop.solution: X proven a solution of the recorded closed loop, with a disturbance within
/// δ of the seed's at every instant of every phase, and every row within the checker's distance of X; what the
/// proof found, phase by phase, as measurements (λ the scene's disturbance bound).
ClaimsAndMeasurements solution_claim(const FaithfulnessFindings& f, double lambda);

/// \brief The replay's claims on the rows and, where `proof` is given, on X: clearance, workspace, barrier
/// margins (on X only from a proof from the first row: not `proof_diagnostic`), Lyapunov, disturbance, funnel;
/// the replay's step defects as measurements.
ClaimsAndMeasurements replay_claims(const ReplayFindings& f, std::size_t robots, const FaithfulnessFindings* proof,
                                    bool proof_diagnostic, const std::vector<MonitorEvent>& events);

/// \brief The summary's monitor figures (`claimed`: the run's summary.json) against the replay's, and the violations
/// it, the events and the replay count: all three must say zero.
std::vector<ClaimVerdict> claimed_monitor_claims(const MonitorSummary& claimed, const ReplayFindings& f,
                                                 std::size_t robots, const std::vector<MonitorEvent>& events);

}  // namespace certnav
