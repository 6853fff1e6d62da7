# sim/: closed-loop integration with SUNDIALS CVODES (included only here), disturbances, run outputs;
# the falsification search (Ceres' solver, only in src/falsify_search.cpp).
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvodes)
find_package(Threads REQUIRED)  # (the trace written while the run goes: src/trace_text.cpp)
add_library(certnav_sim SHARED
  src/cvode_stepper.cpp
  src/escape_concurrent.cpp
  src/escape_context.cpp
  src/escape_make_way_attempts.cpp
  src/escape_portfolio.cpp
  src/escape_route_attempts.cpp
  src/escape_sampling_attempts.cpp
  src/escape_search.cpp
  src/falsify_search.cpp
  src/falsify_space.cpp
  src/hybrid_executive.cpp
  src/run_outputs.cpp
  src/trace_text.cpp
  src/simulate_run.cpp)
target_link_libraries(certnav_sim PUBLIC certnav_analysis certnav_certificates certnav_planner certnav_lib PRIVATE SUNDIALS::cvodes fmt::fmt Ceres::ceres Threads::Threads)
certnav_module(certnav_sim sim)
