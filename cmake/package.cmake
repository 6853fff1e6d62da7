# `cmake --install build --prefix P` puts certnav into P:
#   bin/certnav, lib/libcertnav_<module>.so, include/certnav/<module>/*.hpp, include/certnav/version.hpp,
#   lib/cmake/certnav/certnav{Config,ConfigVersion,Targets}.cmake (targets certnav::lib, certnav::planner,
#   certnav::certificates, certnav::analysis, certnav::sim, certnav::reports),
#   share/certnav/scenes (the bundled scenes and maps: `certnav demo` of an installed binary uses them),
#   share/doc/certnav (README, LICENSE, CITATION.cff, the docs), and the Python module (python/CMakeLists.txt).
include(CMakePackageConfigHelpers)

install(TARGETS certnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/certnav/scenes)
install(FILES README.md LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")

set(CERTNAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/certnav)
install(EXPORT certnavTargets NAMESPACE certnav:: DESTINATION ${CERTNAV_CMAKE_DIR})
configure_package_config_file(cmake/certnavConfig.cmake.in ${CMAKE_BINARY_DIR}/certnavConfig.cmake
                              INSTALL_DESTINATION ${CERTNAV_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/certnavConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/certnavConfig.cmake ${CMAKE_BINARY_DIR}/certnavConfigVersion.cmake
        DESTINATION ${CERTNAV_CMAKE_DIR})
