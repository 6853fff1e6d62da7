# reports/: figures and verification reports; reads outputs, depends on lib and analysis only.
# Plots are rendered by gnuplot (Debian's gnuplot-nox) at report time.
add_library(certnav_reports SHARED src/run_section.cpp src/run_figures.cpp src/glossary.cpp src/falsify_section.cpp src/approx_figure.cpp src/svg_writer.cpp src/gnuplot.cpp src/report.cpp)
target_link_libraries(certnav_reports PUBLIC certnav_lib PRIVATE certnav_analysis certnav_stb fmt::fmt)
certnav_module(certnav_reports reports)
