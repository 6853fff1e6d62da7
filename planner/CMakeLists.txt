# planner/: subset enumeration, EST escapes (OMPL, included only here), time parameterization.
find_package(ompl 1.5 REQUIRED CONFIG)
find_package(Boost REQUIRED COMPONENTS filesystem serialization system)
add_library(certnav_ompl INTERFACE IMPORTED)
target_include_directories(certnav_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(certnav_ompl INTERFACE ${OMPL_LIBRARIES})
add_library(certnav_planner SHARED src/subset_order.cpp src/deadlock_cluster.cpp src/route_blockers.cpp src/escape_planner.cpp src/escape_solution.cpp src/route_escape.cpp src/concurrent_escape.cpp src/route_bound.cpp)
target_link_libraries(certnav_planner PUBLIC certnav_lib PRIVATE certnav_ompl)
certnav_module(certnav_planner planner)
