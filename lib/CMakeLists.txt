# lib/: scene model and I/O, map import, exact geometry (CGAL), disc covers. CGAL's kernels are included only by
# src/obstacle_geometry.cpp and src/cover_certifier.cpp (slow to compile: keep it that way); its light
# Interval_nt alone by src/defect_enclosure.cpp and src/closed_loop_series.cpp.
add_library(certnav_lib SHARED
  src/atomic_file.cpp
  src/cover_certifier.cpp
  src/closed_loop.cpp
  src/closed_loop_series.cpp
  src/deadlock_detector.cpp
  src/defect_enclosure.cpp
  src/disc_candidates.cpp
  src/disc_cover.cpp
  src/disturbance.cpp
  src/field_policy.cpp
  src/file_digest.cpp
  src/gzip_file.cpp
  src/input_error.cpp
  src/json_reader.cpp
  src/map_obstacles.cpp
  src/map_ranges.cpp
  src/nearest_name.cpp
  src/obstacle_clearance.cpp
  src/obstacle_geometry.cpp
  src/occupancy_map.cpp
  src/parameters.cpp
  src/ppc_law.cpp
  src/prepared_scene.cpp
  src/reachability.cpp
  src/reachability_check.cpp
  src/scene.cpp
  src/scene_sampler.cpp
  src/sweep_order.cpp
  src/timed_path.cpp
  src/world.cpp)
target_link_libraries(certnav_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL yaml-cpp certnav_stb fmt::fmt OpenSSL::Crypto ZLIB::ZLIB)
# ceres::Jet (forward-mode AD in field_policy.cpp) is header-only: its include path, not libceres.
target_include_directories(certnav_lib SYSTEM PRIVATE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
certnav_module(certnav_lib lib)
# certnav/version.hpp, generated from cmake/version.hpp.in (the version is the CMake project's, in one place).
target_include_directories(certnav_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
install(FILES ${CMAKE_BINARY_DIR}/generated/certnav/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/certnav)
