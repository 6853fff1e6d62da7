# python/: the Python module `certnav` (pybind11, included only here). The package is assembled in
# build/python/certnav (its pure-Python part from certnav/, the native _certnav beside it), so that
# PYTHONPATH=build/python imports the build tree's; `cmake --install` puts it into
# PREFIX/CERTNAV_PYTHON_INSTALL_DIR/certnav.
# Debian's interpreter, whose python3-numpy, -pytest and -matplotlib install-deps.sh installs (a pyenv or
# virtualenv python3 first on PATH has none of them).
set(CERTNAV_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for and tested with")
set(Python_EXECUTABLE ${CERTNAV_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
# NumPy is the package's one Python dependency (its arrays in and out): required here so that an interpreter
# without it is refused when configuring, and declared to Python's tools by the dist-info below.
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 REQUIRED CONFIG)

pybind11_add_module(certnav_python MODULE NO_EXTRAS src/module.cpp src/arrays.cpp src/bind_geometry.cpp src/bind_runs.cpp)
set(CERTNAV_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/certnav)
set_target_properties(certnav_python PROPERTIES OUTPUT_NAME _certnav LIBRARY_OUTPUT_DIRECTORY ${CERTNAV_PYTHON_PACKAGE_DIR})
target_link_libraries(certnav_python PRIVATE certnav_sim certnav_analysis certnav_certificates certnav_lib)
target_include_directories(certnav_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(certnav_python PRIVATE CERTNAV_DEFAULT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
certnav_warnings(certnav_python)
set(CERTNAV_PYTHON_SOURCES certnav/__init__.py certnav/_arguments.py)  # the package's pure-Python part
foreach(source ${CERTNAV_PYTHON_SOURCES})
  configure_file(${source} ${CMAKE_BINARY_DIR}/python/${source} COPYONLY)
endforeach()
# certnav-VERSION.dist-info beside the package: its METADATA (name, version, Requires-Dist: numpy) is what
# importlib.metadata and pip read (Requires-Python: the one minor version the native module is built for);
# INSTALLER says that cmake put it there (pip uninstalls none of it).
set(CERTNAV_DIST_INFO certnav-${PROJECT_VERSION}.dist-info)
configure_file(metadata/METADATA.in ${CMAKE_BINARY_DIR}/python/${CERTNAV_DIST_INFO}/METADATA @ONLY)
file(WRITE ${CMAKE_BINARY_DIR}/python/${CERTNAV_DIST_INFO}/INSTALLER "cmake\n")

set(CERTNAV_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the Python package certnav (relative to the prefix)")
# The installed module finds the installed libraries from where it is.
file(RELATIVE_PATH to_libdir ${CMAKE_INSTALL_PREFIX}/${CERTNAV_PYTHON_INSTALL_DIR}/certnav ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(certnav_python PROPERTIES INSTALL_RPATH "$ORIGIN/${to_libdir}")
install(TARGETS certnav_python LIBRARY DESTINATION ${CERTNAV_PYTHON_INSTALL_DIR}/certnav)
install(FILES ${CERTNAV_PYTHON_SOURCES} DESTINATION ${CERTNAV_PYTHON_INSTALL_DIR}/certnav)
install(DIRECTORY ${CMAKE_BINARY_DIR}/python/${CERTNAV_DIST_INFO} DESTINATION ${CERTNAV_PYTHON_INSTALL_DIR})
