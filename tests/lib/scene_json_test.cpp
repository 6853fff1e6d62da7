// A scene written as JSON (lib/scene.hpp's scene_to_json): records leave a knob out at its neutral value
// (they are read with record_defaults(), which has it), and a scene written to be read again as input writes
// every value, so that it reads back the same at any edition of the defaults.
#include "certnav/lib/scene.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

Scene one_robot(double goal_speed_m_s) {
  Scene scene;
  scene.name = "open";
  scene.workspace = Box{{0, 0}, {10, 10}};
  scene.robots = {RobotSpec{.radius_m = 0.2, .start = {1, 1}, .goal = {9, 9}, .label = ""}};
  scene.parameters.field.goal_speed_m_s = goal_speed_m_s;
  return scene;
}

TEST(SceneJson, AnInputCopyReadsBackTheSameAtEveryEditionAndARecordAtTheRecordsEdition) {
  const Scene unbounded = one_robot(0.0);  // the goal pull unbounded (the neutral value of goal_speed_m_s)
  const nlohmann::json record = scene_to_json(unbounded);
  const nlohmann::json input = scene_to_json(unbounded, NeutralValues::kWritten);
  EXPECT_FALSE(record["parameters"]["field"].contains("goal_speed_m_s"));
  EXPECT_EQ(input["parameters"]["field"]["goal_speed_m_s"], 0.0);
  for (int edition = 1; edition <= kParameterDefaults; ++edition) {
    EXPECT_EQ(scene_from_json(input, "copy.json", edition).parameters.field.goal_speed_m_s, 0.0) << edition;
  }
  EXPECT_EQ(scene_from_json(record, "scene.resolved.json", kRecordDefaults).parameters.field.goal_speed_m_s, 0.0);
  // (the record read as an input at today's edition would take today's bound: why inputs write every value)
  EXPECT_EQ(scene_from_json(record, "scene.resolved.json", kParameterDefaults).parameters.field.goal_speed_m_s,
            default_parameters().field.goal_speed_m_s);
  EXPECT_NE(default_parameters().field.goal_speed_m_s, 0.0);
  // Values away from the neutral one are written either way.
  EXPECT_EQ(scene_to_json(one_robot(0.5))["parameters"]["field"]["goal_speed_m_s"], 0.5);
}

}  // namespace
}  // namespace certnav
