// Micro-benchmarks (Google Benchmark from Debian): the costs behind a run's wall time, on the
// UT GDC floor (its 15 robots, more sampled with a fixed seed for 50 and 100):
//  - FieldControl/N: the control law u (v_r, and v̇_r by forward-mode AD) for N robots — one RHS;
//  - ClearanceSnapshot/N: the exact clearance of every robot disc to the walls and to each other;
//  - CertifyTube: the exact certificate of one straight escape segment per robot;
//  - DiscCover: placing and certifying the disc cover of the Building 31 scan.
// Run: build/bench/micro/certnav_micro (see docs/benchmarks.md for the committed table).
#include "certnav/analysis/monitors.hpp"
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/scene_sampler.hpp"
#include "certnav/lib/world.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

namespace certnav {
namespace {

using Floor = PreparedScene;

// The GDC floor with N robots (built once per N).
const Floor& gdc(std::size_t robots) {
  static std::map<std::size_t, std::unique_ptr<Floor>> floors;
  auto& slot = floors[robots];
  if (!slot) {
    Scene scene = load_scene(std::string(CERTNAV_SCENES_DIR) + "/ut-gdc-3ne.json");
    World world = build_world(scene);
    if (robots <= scene.robots.size()) {
      keep_first_robots(scene, robots);
    } else {
      SampleOptions options;
      options.robots = robots;
      options.seed = 50;
      sample_robots(scene, world, options);
    }
    slot = std::make_unique<Floor>(prepare_scene(std::move(scene)));
  }
  return *slot;
}

void FieldControl(benchmark::State& state) {
  const Floor& f = gdc(static_cast<std::size_t>(state.range(0)));
  std::vector<double> radii;
  std::vector<Vec2> goals, x, v;
  for (const RobotSpec& r : f.scene.robots) {
    radii.push_back(r.radius_m);
    goals.push_back(r.goal);
    x.push_back(r.start);
    v.emplace_back(0.1, -0.05);
  }
  const FieldPolicy policy(f.scene.parameters.field, radii, goals, f.cover.discs);
  FieldPolicy::Control control;
  for (auto _ : state) {
    policy.control(ControlLaw::kCorrected, x, v, control);
    benchmark::DoNotOptimize(control.u.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(FieldControl)->Arg(15)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

void ClearanceSnapshot(benchmark::State& state) {
  const Floor& f = gdc(static_cast<std::size_t>(state.range(0)));
  std::vector<double> radii;
  std::vector<Vec2> x;
  for (const RobotSpec& r : f.scene.robots) {
    radii.push_back(r.radius_m);
    x.push_back(r.start);
  }
  for (auto _ : state) {
    const auto c = measure_clearances(f.world.geometry, x, radii);
    benchmark::DoNotOptimize(c.robot_m);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(ClearanceSnapshot)->Arg(15)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

void CertifyTube(benchmark::State& state) {
  // Robot 0 moves 1 m along a free direction from its start; the other 14 hold station.
  const Floor& f = gdc(15);
  EscapeRequest request;
  request.moving = {0};
  const Vec2 a = f.scene.robots[0].start;
  request.path = {{a}, {a + Vec2(0.0, 0.5)}, {a + Vec2(0.5, 0.5)}};
  for (std::size_t j = 1; j < f.scene.robots.size(); ++j) {
    request.stationary.push_back(static_cast<int>(j));
    request.stationary_positions.push_back(f.scene.robots[j].start);
  }
  for (const RobotSpec& r : f.scene.robots) request.radii.push_back(r.radius_m);
  request.tau_m = 0.004;
  request.rho_m = 0.004 / std::sqrt(2.0);
  request.workspace = f.world.workspace;
  for (auto _ : state) {
    const TubeCertificate c = certify_tube(f.world.geometry, request);
    benchmark::DoNotOptimize(c.min_margin_m);
  }
}
BENCHMARK(CertifyTube)->Unit(benchmark::kMicrosecond);

void DiscCoverBuildingThirtyOne(benchmark::State& state) {
  const Scene scene = load_scene(std::string(CERTNAV_SCENES_DIR) + "/mit-building31.json");
  const World world = build_world(scene);
  for (auto _ : state) {
    const DiscCover cover =
        build_disc_cover(world.geometry, {scene.parameters.approx.epsilon_m, scene.parameters.approx.max_disc_depth_m});
    const CoverCertificate certificate = certify_disc_cover(world.geometry, cover);
    benchmark::DoNotOptimize(certificate.hausdorff_bound_m);
    state.counters["discs"] = static_cast<double>(cover.discs.size());
  }
}
BENCHMARK(DiscCoverBuildingThirtyOne)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace certnav

BENCHMARK_MAIN();
