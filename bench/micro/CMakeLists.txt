# Google Benchmark micro-benchmarks: build/bench/micro/certnav_micro.
find_package(benchmark REQUIRED CONFIG)
add_executable(certnav_micro micro_benchmarks.cpp)
target_link_libraries(certnav_micro PRIVATE certnav_analysis certnav_certificates certnav_lib benchmark::benchmark)
target_compile_definitions(certnav_micro PRIVATE CERTNAV_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
certnav_warnings(certnav_micro)
