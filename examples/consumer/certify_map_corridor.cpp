// Loads a ROS map_server map, covers its obstacles by discs and certifies the cover (coverage proven,
// Hausdorff error bounded, exact arithmetic), then certifies a straight-line escape tube for one robot
// through the map: certnav's pieces inside someone else's program, through the installed package.
//
//   certify_map_corridor MAP.yaml X0 Y0 X1 Y1 [RADIUS_M] [RHO_M]
//
// Exit code 0 when both the cover and the tube are certified, 1 when either is not, 2 on bad input.
#include <certnav/certificates/tube_certificate.hpp>
#include <certnav/lib/disc_cover.hpp>
#include <certnav/lib/input_error.hpp>
#include <certnav/lib/scene.hpp>
#include <certnav/lib/world.hpp>
#include <certnav/version.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 6 && argc != 7 && argc != 8) {
    std::cerr << "usage: " << argv[0] << " MAP.yaml X0 Y0 X1 Y1 [RADIUS_M=0.3] [RHO_M=0.05]\n";
    return 2;
  }
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    const certnav::Vec2 from(std::stod(args[1]), std::stod(args[2]));
    const certnav::Vec2 to(std::stod(args[3]), std::stod(args[4]));
    const double radius_m = args.size() > 5 ? std::stod(args[5]) : 0.3;
    const double rho_m = args.size() > 6 ? std::stod(args[6]) : 0.05;

    const certnav::World world = certnav::build_world(certnav::scene_from_ros_map(args[0]));
    const certnav::DiscCover cover = certnav::build_disc_cover(world.geometry, certnav::DiscCoverOptions{});
    const certnav::CoverCertificate cover_proof = certnav::certify_disc_cover(world.geometry, cover);
    std::cout << "certnav " << certnav::kVersion << ": " << world.geometry.segments().size() << " boundary segments, "
              << cover.discs.size() << " discs, coverage "
              << (cover_proof.coverage_certified ? "certified" : "NOT certified")
              << ", Hausdorff error <= " << cover_proof.hausdorff_bound_m << " m\n";

    certnav::EscapeRequest tube;
    tube.moving = {0};
    tube.path = {{from}, {to}};
    tube.radii = {radius_m};
    tube.rho_m = rho_m;
    tube.tau_m = std::sqrt(2.0) * rho_m;  // MinClearance τ = √2 ρ (DESIGN §1.4)
    tube.workspace = world.workspace;
    const certnav::TubeCertificate proof = certnav::certify_tube(world.geometry, tube);
    std::cout << "tube (" << from.x() << ", " << from.y() << ") -> (" << to.x() << ", " << to.y()
              << "), r = " << radius_m << " m, tau = " << tube.tau_m
              << " m: " << (proof.certified ? "certified" : "rejected") << ", margin " << proof.min_margin_m << " m ("
              << proof.worst.kind << ")\n";
    return cover_proof.coverage_certified && proof.certified ? 0 : 1;
  } catch (const certnav::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument&) {
    std::cerr << "error: X0 Y0 X1 Y1 RADIUS_M RHO_M must be numbers\n";
    return 2;
  }
}
