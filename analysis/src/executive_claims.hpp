#pragma once
// The hybrid executive's rules (DESIGN §2), re-derived from the trace rather than taken from the run's
// words: no run goes past its simulated-time budget; none continues past a field row at which every robot
// is within its goal tolerance (where the executive declares success); and every planner call answers a
// declared deadlock (the centralized baseline's one plan: the start); and the deadlock rules, replayed on
// the field rows, fire exactly where the run declares its deadlocks (executive.deadlocks).

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/scene.hpp"

#include <vector>

namespace certnav {

std::vector<ClaimVerdict> check_executive(const Scene& scene, const RunSummary& summary, const RunTrace& trace,
                                          const std::vector<MonitorEvent>& events);

}  // namespace certnav
