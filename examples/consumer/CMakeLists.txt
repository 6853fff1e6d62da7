# An example consumer of the installed certnav package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
cmake_minimum_required(VERSION 3.25)
project(certnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(certnav 0.1 REQUIRED CONFIG)

add_executable(certify_map_corridor certify_map_corridor.cpp)
target_link_libraries(certify_map_corridor PRIVATE certnav::lib certnav::certificates)
