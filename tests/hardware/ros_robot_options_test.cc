// The ROS backend's options: the shipped YAML equals the built-in defaults, the defaults name
// the simulated robot's joints in its order with its hand postures, and bad files are named.
#include "dualpick/hardware/ros_robot_options.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dualpick/sim/mujoco_robot.h"
#include "dualpick_test_paths.h"

namespace dualpick::hardware {
namespace {

const std::string kConfig = std::string(DUALPICK_SOURCE_DIR) + "/hardware/config/centauro_ros.yaml";

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("dualpick_ros_options_" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

std::string errorOf(const std::string& text) {
  try {
    loadRosRobotOptions(writeTemp("bad", text));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void expectSameGroup(const ControllerGroup& a, const ControllerGroup& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.topic, b.topic);
  EXPECT_EQ(a.joints, b.joints);
}

TEST(RosRobotOptions, ShippedFileEqualsTheDefaults) {
  const RosRobotOptions file = loadRosRobotOptions(kConfig), defaults;
  EXPECT_EQ(file.urdf, defaults.urdf);
  EXPECT_EQ(file.joint_states_topic, defaults.joint_states_topic);
  ASSERT_EQ(file.groups.size(), defaults.groups.size());
  for (size_t g = 0; g < file.groups.size(); ++g) expectSameGroup(file.groups[g], defaults.groups[g]);
  expectSameGroup(file.left_hand.controller, defaults.left_hand.controller);
  expectSameGroup(file.right_hand.controller, defaults.right_hand.controller);
  EXPECT_EQ(file.left_hand.postures, defaults.left_hand.postures);
  EXPECT_EQ(file.right_hand.postures, defaults.right_hand.postures);
  EXPECT_EQ(file.camera.color_topic, defaults.camera.color_topic);
  EXPECT_EQ(file.camera.depth_topic, defaults.camera.depth_topic);
  EXPECT_EQ(file.camera.info_topic, defaults.camera.info_topic);
  EXPECT_EQ(file.camera.base_frame, defaults.camera.base_frame);
  EXPECT_EQ(file.safety.max_state_age, defaults.safety.max_state_age);
  EXPECT_EQ(file.safety.connection_timeout, defaults.safety.connection_timeout);
  EXPECT_EQ(file.safety.acceleration_limit, defaults.safety.acceleration_limit);
  EXPECT_NO_THROW(defaults.validate());
}

TEST(RosRobotOptions, DefaultsMatchTheSimulatedRobot) {
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP() << "no robot URDF at " << test::kRobotUrdf;
  const RosRobotOptions ros;
  sim::MujocoRobot sim(sim::SimOptions{});
  EXPECT_EQ(ros.bodyJoints(), sim.jointState().names);
  EXPECT_EQ(ros.left_hand.controller.joints, sim.handState(robot::Arm::kLeft).names);
  EXPECT_EQ(ros.right_hand.controller.joints, sim.handState(robot::Arm::kRight).names);
  const sim::HandOptions hands;
  EXPECT_EQ(ros.left_hand.postures, hands.left);
  EXPECT_EQ(ros.right_hand.postures, hands.right);
  EXPECT_EQ(ros.left_hand.close_time, hands.close_time);
  EXPECT_EQ(ros.left_hand.blocked_error, hands.blocked_error);
  EXPECT_EQ(ros.safety.start_tolerance, sim::ExecutionOptions{}.start_tolerance);
}

TEST(RosRobotOptions, FieldsOverrideAndListsReplace) {
  const auto o = loadRosRobotOptions(writeTemp("override",
                                               "joint_states_topic: /robot/joint_states\n"
                                               "groups:\n  - {name: arm, topic: /arm/command, joints: [j_arm1_1]}\n"
                                               "safety: {max_state_age: 0.5, acceleration_limits: {j_arm1_1: 10}}\n"
                                               "camera: {base_frame: base_link}\n"));
  EXPECT_EQ(o.joint_states_topic, "/robot/joint_states");
  ASSERT_EQ(o.groups.size(), 1u);
  EXPECT_EQ(o.groups[0].topic, "/arm/command");
  EXPECT_EQ(o.bodyJoints(), std::vector<std::string>{"j_arm1_1"});
  EXPECT_EQ(o.safety.max_state_age, 0.5);
  EXPECT_EQ(o.safety.acceleration_limits.at("j_arm1_1"), 10.0);
  EXPECT_EQ(o.safety.connection_timeout, RosSafetyOptions{}.connection_timeout);  // untouched
  EXPECT_EQ(o.camera.base_frame, "base_link");
}

TEST(RosRobotOptions, ErrorsNameTheFileAndTheKey) {
  EXPECT_NE(errorOf("safety:\n  max_state_aeg: 0.2\n").find("'safety.max_state_aeg' is not a known option"),
            std::string::npos);
  EXPECT_NE(errorOf("groups:\n  - {name: a, topic: /a, joints: [x], typo: 1}\n").find("groups[0].typo"),
            std::string::npos);
  EXPECT_NE(errorOf("safety: {connection_timeout: fast}\n").find("'safety.connection_timeout' has the wrong type"),
            std::string::npos);
  EXPECT_NE(errorOf("safety: {connection_timeout: -1}\n").find("safety.connection_timeout"), std::string::npos);
  EXPECT_NE(errorOf("left_hand: {postures: {power: {left_hand_motor_finger1: 0.5}}}\n").find("'open'"),
            std::string::npos);
  EXPECT_NE(errorOf("left_hand: {postures: {open: {}, grip: {j_arm1_1: 0.5}}}\n").find("left_hand.postures.grip"),
            std::string::npos);
  EXPECT_NE(errorOf("groups:\n  - {name: a, topic: /a, joints: [torso_yaw]}\n  - {name: b, topic: /b, joints: [torso_yaw]}\n")
                .find("twice"),
            std::string::npos);
  const std::string broken = errorOf("groups: [1, 2\n");
  EXPECT_NE(broken.find("not valid YAML"), std::string::npos);
  EXPECT_NE(broken.find("dualpick_ros_options_bad.yaml"), std::string::npos);
  try {
    loadRosRobotOptions("/nonexistent/ros.yaml");
    FAIL() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ros.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace dualpick::hardware
