// Every task and constraint is built from YAML by name; bad parameters name file, line, key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mrqp/error.hpp"
#include "mrqp/model/objects.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using ::testing::HasSubstr;

class PluginYaml : public ::testing::Test {
 protected:
  void SetUp() override { scene_ = testing::standingScene(0.005); }
  std::string taskError(const std::string& yaml) {
    try {
      scene_->registry.createTask(ConfigNode::loadString(yaml, "tasks.yaml"), scene_->context());
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::string constraintError(const std::string& yaml) {
    try {
      scene_->registry.createConstraint(ConfigNode::loadString(yaml, "constraints.yaml"),
                                        scene_->context());
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::unique_ptr<testing::Scene> scene_;
};

TEST_F(PluginYaml, EveryTypeLoadsByName) {
  const std::vector<std::string> tasks = scene_->registry.typeNames(PluginKind::Task);
  for (const char* t :
       {"posture", "com", "transform", "surface_orientation", "surface_transform", "torque_rate"})
    EXPECT_NE(std::find(tasks.begin(), tasks.end(), t), tasks.end()) << t;
  EXPECT_EQ(taskError("type: torque_rate\nentity: robot\n"), "(no error)");
  EXPECT_EQ(taskError("type: torque_rate\nentity: robto\n"),
            taskError("type: posture\nentity: robto\n"));
  EXPECT_EQ(taskError("type: transform\nentity: robot\nframe: RightHand\n"), "(no error)");
  EXPECT_EQ(
      taskError("type: surface_transform\nentity: robot\nsurface: LeftFoot\ntarget_entity: ground\n"
                "target_surface: Ground\n"),
      "(no error)");
  EXPECT_EQ(
      taskError(
          "type: surface_orientation\nentity: robot\nsurface: LeftFoot\ntarget_entity: ground\n"
          "target_surface: Ground\n"),
      "(no error)");
  for (const char* c : {"dynamics", "torque_limits", "contact", "friction_cone", "joint_limits"})
    EXPECT_EQ(constraintError(std::string("type: ") + c + "\n"), "(no error)") << c;
}

TEST_F(PluginYaml, MissingLinkListsTheKnownFrames) {
  const std::string e = taskError("type: transform\nentity: robot\nframe: RightHnad\n");
  EXPECT_THAT(
      e, HasSubstr(
             "tasks.yaml:3:8: frame: entity 'robot' has no link or surface 'RightHnad' (known: "));
  EXPECT_THAT(e, HasSubstr("RightHand"));
}

TEST_F(PluginYaml, UnknownEntityListsTheEntities) {
  EXPECT_EQ(taskError("type: posture\nentity: robto\n"),
            "tasks.yaml:2:9: entity: unknown entity 'robto' (entities: robot, ground)");
}

TEST_F(PluginYaml, NegativeStiffnessIsRejected) {
  EXPECT_EQ(taskError("type: com\nentity: robot\nstiffness: -5\n"),
            "tasks.yaml:3:12: stiffness: expected a non-negative number, got -5");
}

TEST_F(PluginYaml, UnknownKeyIsRejectedWithTheAllowedOnes) {
  EXPECT_THAT(taskError("type: com\nentity: robot\nweigth: 3\n"),
              HasSubstr("tasks.yaml:3:1: weigth: unknown key 'weigth' (expected one of: type, "
                        "name, weight, stiffness"));
}

TEST_F(PluginYaml, UnknownTypeListsTheKnownTypes) {
  EXPECT_EQ(taskError("type: cmo\n"),
            "tasks.yaml:1:7: type: unknown task type 'cmo' (known task types: com, posture, "
            "surface_orientation, "
            "surface_transform, torque_rate, transform); a plugin outside the build and install "
            "folders is "
            "found through MRQP_PLUGIN_PATH or plugin_paths: in the scenario");
}

TEST_F(PluginYaml, BadReferencesAndValuesAreNamed) {
  EXPECT_EQ(taskError("type: com\nentity: robot\nreference: [1, 2]\n"),
            "tasks.yaml:3:12: reference: expected a list of 3 numbers, got 2");
  EXPECT_EQ(taskError("type: com\nentity: robot\nreference: middle\n"),
            "tasks.yaml:3:12: reference: expected 'current', 'support_polygon' or a point [x, y, "
            "z], got 'middle'");
  EXPECT_EQ(taskError("type: com\nentities: [robot, ground]\n"),
            "tasks.yaml:2:19: entities[1]: entity 'ground' has a fixed base: its CoM cannot be "
            "moved by a CoM task");
  EXPECT_EQ(taskError("type: posture\nentity: robot\nposture: squat\n"),
            "tasks.yaml:3:10: posture: entity 'robot' has no posture 'squat'");
  EXPECT_EQ(taskError("type: posture\nentity: robot\njoints: {R_KNEE: 1}\n"),
            "tasks.yaml:3:18: joints.R_KNEE: entity 'robot' has no joint 'R_KNEE'");
  EXPECT_EQ(taskError("type: transform\nentity: robot\nframe: RightHand\ndimensions: [1, 1, 1]\n"),
            "tasks.yaml:4:13: dimensions: expected 6 non-negative weights [x, y, z, rx, ry, rz]");
  EXPECT_EQ(
      taskError("type: surface_transform\nentity: robot\nsurface: LeftFoot\ntarget_entity: ground\n"
                "target_surface: Floor\n"),
      "tasks.yaml:5:17: target_surface: entity 'ground' has no surface 'Floor' (surfaces: Ground)");
  EXPECT_EQ(
      constraintError("type: joint_limits\ninteraction_distance: 0.01\nsafety_distance: 0.02\n"),
      "constraints.yaml:3:18: safety_distance: must be smaller than interaction_distance");
  EXPECT_EQ(constraintError("type: torque_limits\nscale: 0\n"),
            "constraints.yaml:2:8: scale: expected a positive number, got 0");
  EXPECT_EQ(constraintError("type: friction_cone\nmin_normal_force: -1\n"),
            "constraints.yaml:2:19: min_normal_force: expected a non-negative number, got -1");
}

// surface_transform's region: inside it the in-plane offset is not driven (damping only);
// outside it the stiffness pulls to its border, not to the centre. error() stays the offset
// from the centre.
TEST_F(PluginYaml, SurfaceTransformRegionDrivesOnlyTheOffsetBeyondIt) {
  auto check = [&](const std::string& region, const Eigen::Vector2d& half) {
    scene_->qp->removeTask("t");
    const Task& t = scene_->addTask(
        "type: surface_transform\nname: t\nentity: robot\nsurface: RightFoot\n"
        "target_entity: ground\ntarget_surface: Ground\nstiffness: 25\n" +
        region);
    scene_->qp->tick();
    const double kp = 25, kd = 10;
    for (int i = 0; i < 2; ++i) {
      const double e = t.error()[i];
      const double excess = std::copysign(std::max(0.0, std::abs(e) - half[i]), e);
      EXPECT_NEAR(t.rows().desired()[i], -kd * t.errorSpeed()[i] - kp * excess, 1e-12)
          << region << " dimension " << i;
    }
    // Out of the plane, as without a region.
    EXPECT_NEAR(t.rows().desired()[2], -kd * t.errorSpeed()[2] - kp * t.error()[2], 1e-12);
    return t.error();
  };
  // The right sole stands 0.1 m to the side of the ground's centre.
  const Eigen::VectorXd e = check("", Eigen::Vector2d::Zero());
  ASSERT_GT(std::abs(e[1]), 0.06);
  check("region: [0, 0.05]\n", Eigen::Vector2d(0, 0.05));
  check("region: [1, 1]\n", Eigen::Vector2d(1, 1));
  EXPECT_EQ(taskError("type: surface_transform\nentity: robot\nsurface: LeftFoot\n"
                      "target_entity: ground\ntarget_surface: Ground\nregion: [0.1]\n"),
            "tasks.yaml:6:9: region: expected 2 non-negative half-extents [x, y] in the target "
            "frame (m)");
}

TEST_F(PluginYaml, PostureOnAnEntityWithoutJointsIsRejected) {
  EXPECT_EQ(taskError("type: posture\nentity: ground\n"),
            "tasks.yaml:2:9: entity: entity 'ground' has no joints for a posture task");
}

TEST_F(PluginYaml, TaskOnAnEntityOutsideTheQpFailsAtLayoutWithItsName) {
  // The world gains a free box that single-robot mode leaves out of the QP.
  scene_->world.addEntity(
      Entity("box", std::make_shared<const Model>(makeBox("box", {})), EntityKind::Object));
  scene_->qp->setMode(ControllerMode::SingleRobot);
  scene_->addTask("type: transform\nname: box_pose\nentity: box\nframe: Top\n");
  try {
    scene_->qp->tick();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "task 'box_pose': entity 'box' is not in the QP");
  }
}

}  // namespace
}  // namespace mrqp
