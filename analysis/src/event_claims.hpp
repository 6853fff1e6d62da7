#pragma once
// events.jsonl's other events, each where its type belongs (`certnav check`, claim events.placed): the
// violations are claimed none elsewhere (summary.*, workspace); here every other event is held to its
// place — at a row of the trace, of a robot of the run; an arrival where its robot is within the goal
// tolerance, once per robot; a deadlock at a field row that ends the run or is answered by planner calls;
// a certification at a planner call; an escape's end at the last row of an executed escape; a spent
// budget or escape cap at the last row; an integrator failure at or after it. A bogus event (a deadlock
// invented mid-run, an arrival far from the goal, an escape ending in the field) fails.

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/scene.hpp"

#include <vector>

namespace certnav {

ClaimVerdict check_events(const Scene& scene, const RunSummary& summary, const RunTrace& trace,
                          const std::vector<MonitorEvent>& events);

/// \brief The executive's arrival rule replayed on the field rows (claim events.arrivals): each robot's arrival
/// at the first field row within its goal tolerance, or earlier at a row on the tolerance circle (where its
/// root was located); none at an escape row; none missing for a robot that reaches its goal in the field.
ClaimVerdict check_arrivals(const Scene& scene, const RunTrace& trace, const std::vector<MonitorEvent>& events);

/// \brief The summary's arrival times against the events that events.arrivals ties to the trace: each robot's
/// arrival_t_s the time of its first arrival event, none without one (summary.arrival_t_s); makespan_s the last
/// row's t for a success and none otherwise (summary.makespan_s); flowtime_s the sum of the events' arrival times
/// for a success (summary.flowtime_s). Exact: the writer takes the same doubles. The status itself is the
/// `status` claim's.
std::vector<ClaimVerdict> check_arrival_times(const RunSummary& summary, const RunTrace& trace,
                                              const std::vector<MonitorEvent>& events);

}  // namespace certnav
