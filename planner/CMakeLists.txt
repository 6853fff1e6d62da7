# planner/: time parameterization of escape paths (OMPL-based escape planning arrives with issue 4).
add_library(certnav_planner STATIC src/timed_path.cpp)
target_include_directories(certnav_planner PUBLIC include PRIVATE src)
target_link_libraries(certnav_planner PUBLIC certnav_lib)
certnav_warnings(certnav_planner)
