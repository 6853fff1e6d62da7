#pragma once
// The escapes of a run, reconstructed from its trace and tied to their certificates (`certnav check`):
// every maximal run of escape rows is one executed escape whose planner call was at the row before it;
// its certificate must be one of the run's, re-verified against the exact obstacles, certified, and
// made for *this* run — the scene's radii, the funnel recomputed from the scene, the scene's workspace,
// every robot either moving or holding, every start and every held position the trace's state at the
// call. Its motion (the certificate's path timed as the run times it) is what the replay tracks.

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "trace_replay.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <vector>

namespace certnav {

struct EscapeClaims {
  std::vector<ReplayEscape> escapes;
  std::vector<ClaimVerdict> verdicts;
};

EscapeClaims check_escapes(const std::filesystem::path& dir, const RunSummary& summary, const PreparedScene& prepared,
                           const Funnel& funnel, const RunTrace& trace, const std::vector<MonitorEvent>& events);

}  // namespace certnav
