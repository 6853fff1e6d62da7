find_package(GTest 1.12 REQUIRED CONFIG)
include(GoogleTest)
add_executable(certnav_tests
  lib/clearance_test.cpp)
target_link_libraries(certnav_tests PRIVATE certnav_lib GTest::gtest_main)
target_include_directories(certnav_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
certnav_warnings(certnav_tests)
gtest_discover_tests(certnav_tests DISCOVERY_TIMEOUT 60)
