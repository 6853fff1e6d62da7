# Fuzz targets. With CERTNAV_FUZZ=ON and clang: libFuzzer binaries (scripts/fuzz.sh runs
# them). Always: a replay test per target that runs its corpus (seeds and past findings) in ctest.
set(CERTNAV_FUZZ_TARGETS scene certificate ros_map run_record)
# How many files of each corpus/<target> the parser must at least accept (its valid seeds, with
# edge-workspace.json and origin-at-edge.bin at the edge of the world's range; every duplicate-key and
# extreme-number document is refused).
set(CERTNAV_FUZZ_VALID_scene 4)
set(CERTNAV_FUZZ_VALID_certificate 2)
set(CERTNAV_FUZZ_VALID_ros_map 4)
set(CERTNAV_FUZZ_VALID_run_record 5)
foreach(target IN LISTS CERTNAV_FUZZ_TARGETS)
  if(CERTNAV_FUZZ)
    add_executable(certnav_fuzz_${target} ${target}_fuzzer.cpp)
    target_compile_options(certnav_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(certnav_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(certnav_fuzz_${target} ${target}_fuzzer.cpp replay_main.cpp)
    add_test(NAME FuzzCorpusReplay.${target}
             COMMAND certnav_fuzz_${target} --expect-accepted ${CERTNAV_FUZZ_VALID_${target}} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(FuzzCorpusReplay.${target} PROPERTIES LABELS fuzz)
  endif()
  target_link_libraries(certnav_fuzz_${target} PRIVATE certnav_analysis certnav_certificates certnav_lib nlohmann_json::nlohmann_json)
  target_include_directories(certnav_fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  certnav_warnings(certnav_fuzz_${target})
endforeach()
