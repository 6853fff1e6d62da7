# reports/: figures and verification reports; reads outputs, depends on lib (and later analysis) only.
add_library(certnav_reports STATIC src/approx_figure.cpp src/svg_writer.cpp)
target_include_directories(certnav_reports PUBLIC include PRIVATE src)
target_link_libraries(certnav_reports PUBLIC certnav_lib PRIVATE certnav_stb fmt::fmt)
certnav_warnings(certnav_reports)
