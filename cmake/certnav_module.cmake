# One of certnav's six libraries (docs/architecture.md): certnav_<module>, a shared library, known to
# consumers of the installed package as certnav::<module> (find_package(certnav)). Its public headers
# are <module>/include/certnav/<module>/*.hpp; <module>/src is private. Dependencies the module links
# PRIVATE (CGAL, OMPL, SUNDIALS, ...) stay implementation details: a shared library carries them itself,
# so certnavConfig.cmake needs to find only the public ones (Eigen, nlohmann_json).
function(certnav_module target module)
  add_library(certnav::${module} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${module}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  # -fPIC makes every global function interposable, which stops GCC inlining it within its own file;
  # nothing interposes certnav's functions, so keep the static build's inlining.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  certnav_warnings(${target})
  install(TARGETS ${target} EXPORT certnavTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
endfunction()
