// The falsification's optional coordinates (sim/falsify.hpp, FalsifySpace): starts moved inside discs that
// keep every start condition, plant gains within 1 ± γ, and the blocks exploration scales; and the two
// lib mechanisms they and the funnel stress mode drive (parameters.plant.input_gain,
// parameters.ppc.stress_funnel_factor), which must leave every scene without them byte for byte as it was.
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/sim/falsify.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace certnav {
namespace {

// Two robots in a 10 m room with one square post between them.
Scene room_with_post() {
  Scene s;
  s.file = "(test)";
  s.name = "post";
  s.workspace = Box{{0.0, 0.0}, {10.0, 10.0}};
  s.polygons.push_back(Polygon{{{4.5, 4.5}, {5.5, 4.5}, {5.5, 5.5}, {4.5, 5.5}}, {}});
  s.robots = {{0.3, {2.0, 5.0}, {8.0, 5.0}, ""}, {0.3, {8.0, 2.0}, {2.0, 8.0}, ""}};
  s.parameters.approx.max_disc_depth_m = 2.0;
  return s;
}

FalsifySpace space_of(std::size_t robots, double radius, double gamma) {
  FalsifySpace space;
  space.robots = robots;
  space.harmonics = 0;
  space.start_radius_m = radius;
  space.gain_mismatch = gamma;
  return space;
}

TEST(FalsifySpace, OptionalCoordinatesFollowTheDisturbanceBlocks) {
  EXPECT_EQ(space_of(2, 0.0, 0.0).dimension(), 4U);
  EXPECT_EQ(space_of(2, 0.5, 0.0).dimension(), 8U);
  EXPECT_EQ(space_of(2, 0.5, 0.2).dimension(), 10U);
  const std::vector<CoordinateBlock> blocks = space_of(2, 0.5, 0.2).blocks();
  ASSERT_EQ(blocks.size(), 6U);  // 2 disturbances, 2 starts, 2 gains
  EXPECT_EQ(blocks[0].size, 2U);
  EXPECT_DOUBLE_EQ(blocks[0].reach, 1.0);  // H = 0: reach 1 + 2H
  EXPECT_EQ(blocks[2].size, 2U);
  EXPECT_EQ(blocks[4].size, 1U);
  FalsifySpace h1 = space_of(1, 0.0, 0.0);
  h1.harmonics = 1;
  EXPECT_DOUBLE_EQ(h1.blocks()[0].reach, 3.0);
}

TEST(FalsifySpace, MovesEachStartInsideItsDiscAndOntoTheRimFromTheBoxSurface) {
  const Scene base = room_with_post();
  const FalsifySpace space = space_of(2, 0.4, 0.0);
  std::mt19937_64 engine(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);  // beyond the box too: the refinement may step there
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> z(space.dimension());
    for (double& v : z) v = u(engine);
    const Scene moved = space.apply(z, base);
    for (std::size_t i = 0; i < 2; ++i)
      EXPECT_LE((moved.robots[i].start - base.robots[i].start).norm(), 0.4 * (1.0 + 1e-12));
    EXPECT_EQ(moved.robots[0].goal, base.robots[0].goal);
  }
  // robot 0's offset coordinates (after the 2 × 2 disturbance ones) on the box's surface: on the rim
  std::vector<double> z(space.dimension(), 0.0);
  z[4] = 1.0;
  z[5] = -0.3;
  const Vec2 offset = space.apply(z, base).robots[0].start - base.robots[0].start;
  EXPECT_NEAR(offset.norm(), 0.4, 1e-12);
  EXPECT_GT(offset.x(), 0.0);
  EXPECT_LT(offset.y(), 0.0);
  EXPECT_EQ(space.apply(z, base).robots[1].start, base.robots[1].start);  // z = 0: not moved
}

TEST(FalsifySpace, SetsPlantGainsWithinTheMismatchBound) {
  const FalsifySpace space = space_of(2, 0.0, 0.25);
  std::vector<double> z(space.dimension(), 0.0);
  z[4] = 5.0;  // clamped to the bound
  z[5] = -0.5;
  const Scene s = space.apply(z, room_with_post());
  ASSERT_EQ(s.parameters.plant.input_gain.size(), 2U);
  EXPECT_DOUBLE_EQ(s.parameters.plant.input_gain[0], 1.25);
  EXPECT_DOUBLE_EQ(s.parameters.plant.input_gain[1], 0.875);
  EXPECT_TRUE(space_of(2, 0.0, 0.0).apply({0, 0, 0, 0}, room_with_post()).parameters.plant.input_gain.empty());
}

TEST(FalsifySpace, RefusesAStartRadiusThatWouldTouchAnObstacleOrAnotherRobot) {
  const PreparedScene prepared = prepare_scene(room_with_post());
  EXPECT_NO_THROW(check_start_radius(prepared, 0.3, "--start-perturbation"));
  // robot 0 stands 2.5 m from the post's face: a 2.3 m radius reaches it with the robot's own 0.3 m
  try {
    check_start_radius(prepared, 2.3, "--start-perturbation");
    FAIL() << "a start disc reaching the post was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--start-perturbation"), std::string::npos) << what;
    EXPECT_NE(what.find("robot 0"), std::string::npos) << what;
  }
  EXPECT_THROW(check_start_radius(prepared, 1.9, "--start-perturbation"),
               InputError);  // leaves the room (robot 1, 2 m from the wall)
}

// The plant gain scales u (ẍ = g u + f), nothing else; the law's own funnel widens in the stress mode
// while the roots keep the certified ρ.
TEST(ClosedLoopPlant, InputGainScalesTheControlAndTheStressFunnelOnlyTheLaw) {
  Scene scene = room_with_post();
  scene.parameters.disturbance.model = "none";
  const PreparedScene prepared = prepare_scene(scene);
  const FieldPolicy policy(scene.parameters.field, {0.3, 0.3}, {scene.robots[0].goal, scene.robots[1].goal},
                           prepared.cover.discs);
  const Disturbance none(scene.parameters.disturbance, 2, 1);
  const std::vector<Vec2> goals{scene.robots[0].goal, scene.robots[1].goal};
  const std::vector<double> y{2.0, 5.0, 0.1, 0.0, 8.0, 2.0, 0.0, 0.2};
  std::vector<double> plain(8), scaled(8);
  ClosedLoop model(policy, none, ControlLaw::kCorrected, scene.parameters, goals, 0.01);
  model.evaluate(0.0, y.data(), plain);
  Parameters mismatch = scene.parameters;
  mismatch.plant.input_gain = {0.5};  // robot 1 past the list: gain 1
  ClosedLoop plant(policy, none, ControlLaw::kCorrected, mismatch, goals, 0.01);
  plant.evaluate(0.0, y.data(), scaled);
  EXPECT_EQ(scaled[0], plain[0]);
  EXPECT_DOUBLE_EQ(scaled[2], 0.5 * plain[2]);
  EXPECT_DOUBLE_EQ(scaled[3], 0.5 * plain[3]);
  for (std::size_t k = 4; k < 8; ++k) EXPECT_EQ(scaled[k], plain[k]);

  // an escape holding robot 0 at (2, 5.006): 6 mm off in y, outside a 5 mm funnel, inside a 5 cm one
  Parameters wide = scene.parameters;
  wide.ppc.stress_funnel_factor = 10.0;
  const auto hold = [&](ClosedLoop& loop) {
    loop.begin_escape(
        escape_motion({{Vec2{8.0, 2.0}}, {Vec2{8.0, 2.5}}}, {1}, {Vec2{2.0, 5.006}, Vec2{8.0, 2.0}}, 0.0, 0.5));
  };
  const std::vector<double> off{2.0, 5.0, 0.0, 0.0, 8.0, 2.0, 0.0, 0.0};
  ClosedLoop certified(policy, none, ControlLaw::kCorrected, scene.parameters, goals, 0.005);
  ClosedLoop stressed(policy, none, ControlLaw::kCorrected, wide, goals, 0.005);
  hold(certified);
  hold(stressed);
  std::vector<double> ydot(8), g(4);
  EXPECT_FALSE(certified.derivative(0.0, off.data(), ydot.data()));  // outside the law's funnel: undefined
  EXPECT_TRUE(stressed.derivative(0.0, off.data(), ydot.data()));    // inside the wider one
  EXPECT_GT(ydot[3], 0.0);                                           // pulled back towards y = 5.006
  stressed.roots(0.0, off.data(), g.data());
  EXPECT_NEAR(g[1], 0.005 - 0.006, 1e-12);  // the root keeps the certified ρ: crossed
}

TEST(PlantParameters, AppearOnlyWhenGivenAndBadGainsNameTheField) {
  Parameters p;
  const nlohmann::json plain = parameters_to_json(p);
  EXPECT_FALSE(plain.contains("plant"));
  EXPECT_FALSE(plain.at("ppc").contains("stress_funnel_factor"));
  p.plant.input_gain = {0.9, 1.1};
  p.ppc.stress_funnel_factor = 40.0;
  const nlohmann::json written = parameters_to_json(p);
  JsonObjectReader reader(written, "(test)", "parameters");
  const Parameters back = parameters_from_json(reader);
  EXPECT_EQ(back.plant.input_gain, p.plant.input_gain);
  EXPECT_EQ(back.ppc.stress_funnel_factor, 40.0);
  for (const char* bad : {R"({"plant": {"input_gain": [1.0, -0.5]}})", R"({"plant": {"input_gain": [1.0, "x"]}})",
                          R"({"plant": {"gain": [1.0]}})", R"({"ppc": {"stress_funnel_factor": 0.5}})"}) {
    const nlohmann::json j = nlohmann::json::parse(bad);
    JsonObjectReader r(j, "s.json", "parameters");
    try {
      (void)parameters_from_json(r);
      FAIL() << bad;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("s.json"), std::string::npos) << what;
      EXPECT_TRUE(what.find("plant") != std::string::npos || what.find("stress_funnel_factor") != std::string::npos)
          << what;
    }
  }
}

}  // namespace
}  // namespace certnav
