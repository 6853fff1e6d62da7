#include "approx_command.hpp"

#include "commands.hpp"
#include "warnings.hpp"

#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/reports/approx_figure.hpp"
#include "certnav/version.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>

namespace certnav::cli {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

nlohmann::json rings_json(const std::vector<Polygon>& polygons) {
  const auto ring = [](const Ring& r) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : r) out.push_back({p.x(), p.y()});
    return out;
  };
  nlohmann::json out = nlohmann::json::array();
  for (const Polygon& p : polygons) {
    nlohmann::json holes = nlohmann::json::array();
    for (const Ring& h : p.holes) holes.push_back(ring(h));
    out.push_back({{"outer", ring(p.outer)}, {"holes", holes}});
  }
  return out;
}

// The command line's overrides of the scene's approximation parameters, each range-checked first, so
// that a bad flag is an InputError naming it rather than a silent nonsense cover.
void apply_overrides(const ApproxRequest& request, Scene& scene) {
  if (request.epsilon_m) {
    // (the scene's own range: ε = 1e-300 overflowed the count of an edge's pieces, an int)
    constexpr double kMin = ApproxParameters::kMinEpsilon_m, kMax = ApproxParameters::kMaxEpsilon_m;
    if (!(*request.epsilon_m >= kMin && *request.epsilon_m <= kMax)) {
      throw InputError("(command line)", "--epsilon", fmt::format("a number in [{}, {}] metres", kMin, kMax),
                       fmt::format("{}", *request.epsilon_m));
    }
    scene.parameters.approx.epsilon_m = *request.epsilon_m;
  }
  if (request.max_depth_m) {
    if (!(*request.max_depth_m > 0.0)) throw InputError("(command line)", "--max-depth", "a number > 0 metres");
    scene.parameters.approx.max_disc_depth_m = *request.max_depth_m;
  }
  if (request.robot_radius_m && !(*request.robot_radius_m > 0.0)) {
    throw InputError("(command line)", "--robot-radius", "a number > 0 metres",
                     fmt::format("{}", *request.robot_radius_m));
  }
}

// The robot radius for σ̃_o: the command line's, else the scene's largest robot, else none (a bare map).
std::optional<double> robot_radius_of(const ApproxRequest& request, const Scene& scene) {
  std::optional<double> robot_radius = request.robot_radius_m;
  if (!robot_radius && !scene.robots.empty()) {
    robot_radius = 0.0;
    for (const RobotSpec& r : scene.robots) robot_radius = std::max(*robot_radius, r.radius_m);
  }
  return robot_radius;
}

// The cover, its certificate and the free-area estimate, with the wall times the report prints.
struct ApproxResult {
  DiscCover cover;
  CoverCertificate cert;
  double spacing = 0.0;  // of the free-area lattice
  double area_lost = 0.0;
  double import_s = 0.0, place_s = 0.0, certify_s = 0.0;
};

// Places the discs and certifies them independently (the two stages are timed apart: placement is
// heuristic and cheap, certification exact and the expensive part).
ApproxResult place_and_certify(const World& world, const Scene& scene) {
  ApproxResult r;
  const auto t1 = Clock::now();
  r.cover =
      build_disc_cover(world.geometry, {scene.parameters.approx.epsilon_m, scene.parameters.approx.max_disc_depth_m});
  r.place_s = seconds_since(t1);
  progress(fmt::format("{} discs; certifying coverage and error bound with exact arithmetic", r.cover.discs.size()));
  const auto t2 = Clock::now();
  r.cert = certify_disc_cover(world.geometry, r.cover);
  r.certify_s = seconds_since(t2);
  // A quarter pixel on maps, ε/8 on polygon scenes: fine enough to see the area the discs eat.
  r.spacing = world.geometry.map() ? (world.geometry.map()->mask.xs[1] - world.geometry.map()->mask.xs[0]) / 4.0
                                   : scene.parameters.approx.epsilon_m / 8.0;
  r.area_lost = free_area_lost_estimate(world.geometry, r.cover, r.spacing);
  return r;
}

// approx.json: the cover, its certificate with how each claim was proven, the inputs and the timings
// (`total` measured now, from t0).
nlohmann::json approx_json(const ApproxRequest& request, const Scene& scene, const World& world, const ApproxResult& r,
                           Clock::time_point t0) {
  const DiscCover& cover = r.cover;
  const CoverCertificate& cert = r.cert;
  const std::optional<double> robot_radius = robot_radius_of(request, scene);
  nlohmann::json out;
  out["format"] = "certnav-approx/1";
  out["input"] = request.input;
  out["scene"] = scene.name;
  out["epsilon_m"] = cover.epsilon_m;
  out["max_disc_depth_m"] = scene.parameters.approx.max_disc_depth_m;
  out["disc_count"] = cover.discs.size();
  out["exact_circle_count"] = cover.exact_circle_count;
  out["naive_disc_count"] = cover.naive_disc_count;
  out["naive_definition"] = world.geometry.map() ? "one disc per boundary pixel (+ one per scene-polygon piece)"
                                                 : "one disc per boundary piece";
  out["hausdorff_bound_m"] = cert.hausdorff_bound_m;
  out["hausdorff_bound_holds"] = cert.hausdorff_bound_m <= cover.epsilon_m;
  out["hausdorff_method"] =
      "per disc r - depth(c), depth = exact distance from the centre (inside O) to the boundary, outward-rounded";
  if (cert.coverage_certified) {
    out["coverage"] = "certified";
  } else {
    const CoverFailure& f = *cert.failure;
    out["coverage"] = {{"segment", f.segment}, {"piece", f.piece}, {"disc", f.disc}, {"reason", f.reason}};
  }
  out["coverage_method"] =
      "each boundary segment split into equal pieces (exact rational split points); both endpoints of every piece "
      "inside its claimed disc, by exact comparison (CGAL Epeck)";
  out["pieces_checked"] = cert.pieces_checked;
  out["free_area_lost_m2"] = r.area_lost;
  out["free_area_lost_method"] = fmt::format("lattice count, spacing {} m (an estimate)", r.spacing);
  out["sigma_o_m2"] = scene.parameters.field.sigma_o_m2;
  if (robot_radius) {
    out["robot_radius_m"] = *robot_radius;
    if (!cover.discs.empty())
      out["sigma_tilde_o_m"] = sigma_tilde_o(cover, *robot_radius, scene.parameters.field.sigma_o_m2);
  }
  nlohmann::json discs = nlohmann::json::array();
  for (const Disc& d : cover.discs) discs.push_back({d.center.x(), d.center.y(), d.radius_m});
  out["discs"] = discs;
  out["disc_bounds_m"] = cert.disc_bound_m;
  out["worst_disc"] = cert.worst_disc;
  nlohmann::json pieces = nlohmann::json::array();
  for (std::size_t s = 0; s < cover.pieces_per_segment.size(); ++s) pieces.push_back(cover.pieces_per_segment[s]);
  out["pieces_per_segment"] = pieces;
  out["piece_disc"] = cover.piece_disc;
  out["obstacles"] = rings_json(world.geometry.polygons());
  out["world"] = world_to_json(world);
  out["versions"] = {{"certnav", kVersion}, {"cgal", cgal_version()}};
  out["timing_s"] = {
      {"import", r.import_s}, {"placement", r.place_s}, {"certification", r.certify_s}, {"total", seconds_since(t0)}};
  return out;
}

// The output folder: the resolved scene, approx.json and the figure (each written atomically).
void write_approx_outputs(const std::filesystem::path& dir, const Scene& scene, const World& world,
                          const ApproxResult& r, const nlohmann::json& out) {
  nlohmann::json resolved = scene_to_json(scene);
  resolved["resolved"] = world_to_json(world);
  write_file_atomically(dir / "scene.resolved.json", resolved.dump(2) + "\n");
  write_file_atomically(dir / "approx.json", out.dump(1) + "\n");
  const std::string subtitle =
      fmt::format("epsilon = {} m, certified bound h <= {:.4g} m, coverage {}, {} discs (naive {})", r.cover.epsilon_m,
                  r.cert.hausdorff_bound_m, r.cert.coverage_certified ? "certified" : "FAILED", r.cover.discs.size(),
                  r.cover.naive_disc_count);
  write_file_atomically(dir / "approx.svg",
                        approx_svg(world, r.cover, scene.robots, {"certnav approx: " + scene.name, subtitle}));
}

// The cover's disc count against the naive cover's: "2.5x fewer", or "1.4x more" where the certified
// cover needs more discs than the naive one (small ε on long walls).
std::string against_naive(std::size_t discs, std::size_t naive) {
  const auto ratio = [](std::size_t a, std::size_t b) {
    return static_cast<double>(a) / static_cast<double>(std::max<std::size_t>(1, b));
  };
  if (discs == naive) return "as many";
  if (discs < naive) return fmt::format("{:.1f}x fewer", ratio(naive, discs));
  return fmt::format("{:.1f}x more", ratio(discs, naive));
}

// The two summary lines on stdout.
void print_summary(const Scene& scene, const ApproxResult& r, const std::filesystem::path& dir, Clock::time_point t0) {
  const DiscCover& cover = r.cover;
  const CoverCertificate& cert = r.cert;
  std::cout << fmt::format(
      "{}: {} discs (naive {}, {}), coverage {}, hausdorff bound {:.6g} m <= epsilon {} m: {}\n", scene.name,
      cover.discs.size(), cover.naive_disc_count,
      against_naive(cover.discs.size(), static_cast<std::size_t>(std::max(0L, cover.naive_disc_count))),
      cert.coverage_certified ? "certified" : "NOT certified", cert.hausdorff_bound_m, cover.epsilon_m,
      cert.hausdorff_bound_m <= cover.epsilon_m ? "yes" : "NO");
  std::cout << fmt::format("free area lost ~{:.4g} m2; wrote {}/approx.json, approx.svg ({:.2f} s)\n", r.area_lost,
                           dir.string(), seconds_since(t0));
}

}  // namespace

int run_approx(const ApproxRequest& request) {
  const auto t0 = Clock::now();
  // Before any work: the outputs need a folder.
  if (std::filesystem::exists(request.out_dir) && !std::filesystem::is_directory(request.out_dir)) {
    throw InputError(request.out_dir, "--out", "a folder (or a path to create)", "an existing file");
  }
  // The scene (or a bare map) with the command line's overrides.
  Scene scene = is_map_yaml(request.input) ? scene_from_ros_map(request.input) : load_scene(request.input);
  apply_overrides(request, scene);

  // Import, then placement and certification.
  progress("importing " + request.input);
  const World world = build_world(scene, {}, print_warning);
  const double import_s = seconds_since(t0);
  progress(fmt::format("{} boundary segments; placing discs (epsilon = {} m)", world.geometry.segments().size(),
                       scene.parameters.approx.epsilon_m));
  ApproxResult result = place_and_certify(world, scene);
  result.import_s = import_s;

  // The outputs, then the verdict: 0 only when coverage is certified and the bound is within ε.
  const nlohmann::json out = approx_json(request, scene, world, result, t0);
  const std::filesystem::path dir(request.out_dir);
  write_approx_outputs(dir, scene, world, result, out);
  print_summary(scene, result, dir, t0);
  return result.cert.coverage_certified && result.cert.hausdorff_bound_m <= result.cover.epsilon_m ? 0 : 1;
}

Runner add_approx_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("approx", "Certified disc cover of a scene's or a ROS map's obstacles");
  auto request = std::make_shared<ApproxRequest>();
  request->out_dir = "certnav-approx";
  cmd->add_option("INPUT", request->input, "Scene .json, a bundled scene's name or a ROS map_server .yaml")->required();
  cmd->add_option("--epsilon", request->epsilon_m, "Target Hausdorff error epsilon [m] (default: the scene's, 0.05)");
  cmd->add_option("--robot-radius", request->robot_radius_m,
                  "Robot radius [m] for sigma~_o (default: the scene's largest)");
  cmd->add_option("--max-depth", request->max_depth_m, "Deepest disc centre inside an obstacle [m] (default 1)");
  cmd->add_option("--out", request->out_dir, "Output folder (created if missing)")->capture_default_str();
  return [request] {
    // (a map .yaml is a path; anything else a scene: a path, else a bundled scene's name)
    if (!is_map_yaml(request->input)) request->input = scene_argument_as_given(request->input);
    return run_approx(*request);
  };
}

}  // namespace certnav::cli
