# The certnav command-line front end: the only layer that turns errors into exit codes.
add_executable(certnav main.cpp common.cpp approx_command.cpp scene_command.cpp simulate_command.cpp check_command.cpp demo_command.cpp bench_command.cpp report_command.cpp falsify_command.cpp child_process.cpp export_command.cpp makespan_bound.cpp)
target_link_libraries(certnav PRIVATE certnav_sim certnav_analysis certnav_lib certnav_reports CLI11::CLI11 fmt::fmt TBB::tbb)
target_include_directories(certnav PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(certnav PRIVATE CERTNAV_DEFAULT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
certnav_warnings(certnav)
