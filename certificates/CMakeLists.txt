# certificates/: exact tube certificates of escape paths, their file format and the re-check.
# CGAL is included only by src/tube_certificate.cpp.
add_library(certnav_certificates SHARED src/tube_certificate.cpp)
target_link_libraries(certnav_certificates PUBLIC certnav_lib nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL fmt::fmt)
certnav_module(certnav_certificates certificates)
