# analysis/: runtime monitors and offline checks; functions of states and outputs (no integrator).
add_library(certnav_analysis STATIC src/monitors.cpp src/run_check.cpp src/run_trace.cpp src/bench_stats.cpp)
target_include_directories(certnav_analysis PUBLIC include PRIVATE src)
target_link_libraries(certnav_analysis PUBLIC certnav_certificates certnav_lib PRIVATE fmt::fmt)
certnav_warnings(certnav_analysis)
