if(CERTNAV_FUZZ)
  add_subdirectory(fuzz)  # the libFuzzer binaries only
  return()
endif()
add_subdirectory(fuzz)  # corpus replays

find_package(GTest 1.12 REQUIRED CONFIG)
include(GoogleTest)
add_executable(certnav_tests
  analysis/bench_stats_test.cpp
  analysis/check_inputs_test.cpp
  analysis/check_run_test.cpp
  analysis/clearance_test.cpp
  analysis/escape_claims_test.cpp
  analysis/event_claims_test.cpp
  analysis/executive_claims_test.cpp
  analysis/falsify_record_test.cpp
  analysis/monitors_test.cpp
  analysis/reference_flow_test.cpp
  analysis/run_provenance_test.cpp
  analysis/run_record_test.cpp
  analysis/run_summary_test.cpp
  analysis/run_trace_test.cpp
  analysis/trajectory_export_test.cpp
  analysis/trajectory_export_run_test.cpp
  analysis/trace_replay_test.cpp
  analysis/workspace_monitor_test.cpp
  lib/clearance_test.cpp
  lib/disc_cover_test.cpp
  lib/map_import_test.cpp
  lib/map_mutation_test.cpp
  lib/deadlock_detector_test.cpp
  lib/defect_enclosure_test.cpp
  lib/field_policy_test.cpp
  lib/gzip_file_test.cpp
  lib/input_error_test.cpp
  lib/json_reader_test.cpp
  lib/map_ranges_test.cpp
  lib/nearest_name_test.cpp
  lib/ppc_law_test.cpp
  lib/sweep_order_test.cpp
  lib/reachability_test.cpp
  lib/timed_path_test.cpp
  lib/scene_json_test.cpp
  planner/escape_planner_test.cpp
  planner/planner_contract_test.cpp
  planner/route_blockers_test.cpp
  planner/deadlock_cluster_test.cpp
  planner/route_escape_test.cpp
  planner/concurrent_escape_test.cpp
  planner/route_bound_test.cpp
  certificates/tube_certificate_test.cpp
  sim/cvode_stepper_test.cpp
  sim/escape_attempts_test.cpp
  sim/escape_search_test.cpp
  sim/falsify_test.cpp
  sim/falsify_space_test.cpp
  sim/simulation_test.cpp
  sim/trace_text_test.cpp
  reports/report_test.cpp
  reports/svg_writer_test.cpp)
target_link_libraries(certnav_tests PRIVATE certnav_sim certnav_reports certnav_certificates certnav_planner certnav_lib certnav_stb yaml-cpp fmt::fmt GTest::gtest_main)
# The tests of sim/'s rooms, of certnav check's rooms and of the report's SVG writer include their internal headers
# (sim/src, analysis/src, reports/src).
target_include_directories(certnav_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/sim/src ${PROJECT_SOURCE_DIR}/analysis/src
                                                 ${PROJECT_SOURCE_DIR}/reports/src)
target_compile_definitions(certnav_tests PRIVATE CERTNAV_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
                                                 CERTNAV_RESULTS_DIR="${PROJECT_SOURCE_DIR}/results")
certnav_warnings(certnav_tests)
gtest_discover_tests(certnav_tests DISCOVERY_TIMEOUT 60)

# End-to-end tests of the certnav command line.
add_executable(certnav_cli_tests cli/bad_input_test.cpp cli/approx_command_test.cpp cli/simulate_command_test.cpp cli/check_tamper_test.cpp cli/check_moved_run_test.cpp cli/study_sample_test.cpp cli/deep_input_test.cpp
  cli/bench_command_test.cpp cli/report_command_test.cpp cli/fault_test.cpp cli/falsify_command_test.cpp cli/export_command_test.cpp
  cli/unreachable_goal_test.cpp cli/escape_planner_choice_test.cpp cli/falsify_options_test.cpp cli/range_input_test.cpp
  cli/duplicate_key_test.cpp cli/command_line_test.cpp cli/check_prove_test.cpp cli/parameter_defaults_test.cpp)
# (certnav_lib for file_sha256: the tamper test rehashes the manifests it edits)
target_link_libraries(certnav_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json certnav_lib yaml-cpp)
target_include_directories(certnav_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(certnav_cli_tests PRIVATE CERTNAV_BINARY="$<TARGET_FILE:certnav>"
                                                     CERTNAV_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
                                                     CERTNAV_RESULTS_DIR="${PROJECT_SOURCE_DIR}/results")
if(CERTNAV_SANITIZE)
  # (whole-run checks there leave the closed-loop proof out: test_utilities/run_certnav.hpp)
  target_compile_definitions(certnav_cli_tests PRIVATE CERTNAV_TESTS_SANITIZED=1)
endif()
add_dependencies(certnav_cli_tests certnav)
certnav_warnings(certnav_cli_tests)
gtest_discover_tests(certnav_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The installed package: cmake --install into a fresh prefix, the example consumer built against it, the
# Python module's suite and example run from it (not under the sanitizers: Python is not built with them).
if(CERTNAV_PACKAGE_TEST AND CERTNAV_PYTHON AND NOT CERTNAV_SANITIZE)
  add_test(NAME package.install_and_use
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CERTNAV_PYTHON_EXECUTABLE})
  set_tests_properties(package.install_and_use PROPERTIES LABELS package TIMEOUT 900)
endif()

# bench/four-methods.py on records with and without makespan and flowtime (tests/bench/four_methods_test.py).
find_program(CERTNAV_TEST_PYTHON NAMES python3)
if(CERTNAV_TEST_PYTHON)
  add_test(NAME bench.four_methods COMMAND ${CERTNAV_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/four_methods_test.py
                                           ${PROJECT_SOURCE_DIR})
endif()

# bench/slurm/ on a real Slurm: the script starts Debian's munged, slurmctld and slurmd as root for one
# node on localhost, submits a small sharded sweep, requeues a shard mid-sweep and compares the merge
# with the same sweep in one process; exit 77, a skip, where the daemons cannot start. Not under the
# sanitizers: what it tests is the scripts and the scheduler's requeue, not certnav's code, which the
# bench tests above already run sanitized.
if(NOT CERTNAV_SANITIZE)
  add_test(NAME slurm.sweep
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep_test.sh $<TARGET_FILE:certnav> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm.sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
