cmake_minimum_required(VERSION 3.25)
project(certnav VERSION 0.1.0 LANGUAGES C CXX)

# certnav: safe multi-robot navigation with evidence. Module map and dependency rules: docs/architecture.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # CGAL is far too slow (and warns) in Debug; Release is the default.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CERTNAV_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(CERTNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CERTNAV_BUILD_TESTS "Build the test suite" ON)
option(CERTNAV_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; see scripts/fuzz.sh)" OFF)
option(CERTNAV_PYTHON "Build the Python module (python/, pybind11)" ON)
option(CERTNAV_PACKAGE_TEST "Test the installed package: the example consumer and the Python suite against an install" ON)

include(GNUInstallDirs)
# The libraries are shared (cmake/certnav_module.cmake): the installed binary, the example consumer and
# the Python module find them next to themselves, wherever the prefix is.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

set(CERTNAV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Wunused -Woverloaded-virtual -Wconversion -Wsign-conversion -Wdouble-promotion
    # GCC 12 reports false -Wrestrict in std::string at -O3 (GCC bug 105329).
    -Wno-restrict)
if(CERTNAV_WERROR)
  list(APPEND CERTNAV_WARNINGS -Werror)
endif()
if(CERTNAV_FUZZ)
  # Coverage instrumentation everywhere, the fuzzer's main only in the fuzz targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CERTNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Applies the project's warnings to one of our own targets (never to third-party code).
function(certnav_warnings target)
  target_compile_options(${target} PRIVATE ${CERTNAV_WARNINGS})
endfunction()
include(cmake/certnav_module.cmake)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(fmt 9 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(CGAL 5.5 REQUIRED CONFIG)
find_package(Ceres 2.1 REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)  # the bench command's task arena
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of the run manifest (lib/src/file_digest.cpp)
find_package(ZLIB REQUIRED)  # the compressed trace (lib/src/gzip_file.cpp)

# stb (Debian's libstb-dev) ships a compiled libstb plus headers under include/stb.
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
find_library(STB_LIBRARY NAMES stb REQUIRED)
add_library(certnav_stb INTERFACE IMPORTED)
target_include_directories(certnav_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
target_link_libraries(certnav_stb INTERFACE ${STB_LIBRARY})

configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/certnav/version.hpp @ONLY)

add_subdirectory(lib)
add_subdirectory(planner)
add_subdirectory(certificates)
add_subdirectory(analysis)
add_subdirectory(sim)
add_subdirectory(reports)
add_subdirectory(cli)
if(CERTNAV_PYTHON AND NOT CERTNAV_FUZZ)
  add_subdirectory(python)
endif()
include(cmake/package.cmake)  # cmake --install: binary, headers, libraries, scenes, certnavConfig.cmake
if(NOT CERTNAV_FUZZ)
  add_subdirectory(bench/micro)
endif()

if(CERTNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
