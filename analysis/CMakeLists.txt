# analysis/: runtime monitors and offline checks; functions of states and outputs (no integrator).
add_library(certnav_analysis SHARED
  src/bench_stats.cpp
  src/check_inputs.cpp
  src/clearance.cpp
  src/clearance_cache.cpp
  src/disturbance_monitor.cpp
  src/escape_claims.cpp
  src/event_claims.cpp
  src/executive_claims.cpp
  src/falsify_record.cpp
  src/export_formats.cpp
  src/funnel_monitor.cpp
  src/lyapunov_monitor.cpp
  src/monitors.cpp
  src/reference_flow.cpp
  src/sensing_margins.cpp
  src/run_check.cpp
  src/replay_claims.cpp
  src/run_record.cpp
  src/run_summary.cpp
  src/summary_keys.cpp
  src/run_trace.cpp
  src/safety_monitor.cpp
  src/trajectory_export.cpp
  src/trace_faithfulness.cpp
  src/trace_proof.cpp
  src/trace_proof_flow.cpp
  src/trace_replay.cpp
  src/workspace_monitor.cpp)
target_link_libraries(certnav_analysis PUBLIC certnav_certificates certnav_lib PRIVATE fmt::fmt yaml-cpp)
certnav_module(certnav_analysis analysis)
