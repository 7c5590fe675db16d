#include "dualpick/sim/mjcf_writer.h"

#include <gtest/gtest.h>

#include "dualpick/sim/mujoco_handles.h"

namespace dualpick::sim {
namespace {

// Two arms on a body, a hand with one coupled joint, capsule and box geometry.
constexpr const char* kUrdf = R"(<robot name="mini">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="world"/>
  <link name="base"><inertial><mass value="5"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="torso"><geometry><box size="0.2 0.3 0.4"/></geometry></collision>
    <visual name="torso"><geometry><box size="0.2 0.3 0.4"/></geometry><material name="grey"/></visual></link>
  <joint name="fix" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0 0 1"/></joint>
  <link name="spine"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="yaw" type="revolute"><parent link="base"/><child link="spine"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="147" velocity="2"/></joint>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="upper_capsule"><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.04" length="0.2"/></geometry></collision></link>
  <joint name="lj1" type="revolute"><parent link="spine"/><child link="l1"/><origin xyz="0 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="147" velocity="2"/></joint>
  <link name="lhand"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="palm"><geometry><box size="0.05 0.08 0.02"/></geometry></collision></link>
  <joint name="lwrist" type="fixed"><parent link="l1"/><child link="lhand"/><origin xyz="0 0 -0.25"/></joint>
  <link name="lf1"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="lfinger" type="revolute"><parent link="lhand"/><child link="lf1"/><axis xyz="1 0 0"/><limit lower="0" upper="1.5" effort="2" velocity="1"/></joint>
  <link name="lf2"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="lfinger_tip" type="revolute"><parent link="lf1"/><child link="lf2"/><axis xyz="1 0 0"/><limit lower="0" upper="2" effort="2" velocity="1"/><mimic joint="lfinger" multiplier="1.2" offset="0.1"/></joint>
  <link name="r1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision name="upper_capsule"><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.04" length="0.2"/></geometry></collision></link>
  <joint name="rj1" type="revolute"><parent link="spine"/><child link="r1"/><origin xyz="0 -0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="55" velocity="2"/></joint>
  <link name="rhand"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="rwrist" type="fixed"><parent link="r1"/><child link="rhand"/><origin xyz="0 0 -0.25"/></joint>
  <link name="cam"/>
  <joint name="camj" type="fixed"><parent link="spine"/><child link="cam"/><origin xyz="0.1 0 0.4" rpy="-2 0 -1.5708"/></joint>
</robot>)";

SimOptions miniOptions() {
  SimOptions o;
  o.left_arm_root = "l1";
  o.right_arm_root = "r1";
  o.left_hand_root = "lhand";
  o.right_hand_root = "rhand";
  o.torso_joint = "yaw";
  o.kinect_frame = "cam";
  o.home.clear();
  o.hands.left = {{"open", {}}};
  o.hands.right = {{"open", {}}};
  return o;
}

TEST(MjcfWriter, CompilesWithEveryLinkABodyAndTheRightElements) {
  const auto robot = kinematics::RobotModel::fromUrdfString(kUrdf, "mini");
  const SimOptions o = miniOptions();
  const auto layout = RobotLayout::make(robot, o);
  const std::string xml = writeMjcf(robot, layout, o);
  const ModelPtr m = loadModelFromXmlString(xml, "mini");
  for (const auto& link : robot.links()) EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, link.name.c_str()), 0) << link.name;
  EXPECT_EQ(m->njnt, robot.dof());
  EXPECT_EQ(m->neq, 1);   // the one mimic coupling
  EXPECT_EQ(m->nu, 4);    // yaw, lj1, rj1 and the finger motor; the mimic joint has none
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_CAMERA, "kinect2"), 0);
  const int capsule = mj_name2id(m.get(), mjOBJ_GEOM, "l1_c0");
  ASSERT_GE(capsule, 0);
  EXPECT_EQ(m->geom_type[capsule], mjGEOM_CAPSULE);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * capsule + 1], 0.1);  // half of the cylinder part
  // Arm groups: left collides with right, not with itself.
  const int r = mj_name2id(m.get(), mjOBJ_GEOM, "r1_c0");
  EXPECT_TRUE(m->geom_contype[capsule] & m->geom_conaffinity[r]);
  EXPECT_FALSE(m->geom_contype[capsule] & m->geom_conaffinity[capsule]);
  // The effort scaling: rj1 (55 N m) is softer than lj1 (147 N m).
  const int a_l = mj_name2id(m.get(), mjOBJ_ACTUATOR, "lj1"), a_r = mj_name2id(m.get(), mjOBJ_ACTUATOR, "rj1");
  EXPECT_GT(m->actuator_gainprm[a_l * mjNGAIN], m->actuator_gainprm[a_r * mjNGAIN]);
  EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a_r + 1], 55.0);
}

TEST(MjcfWriter, TheSolverOptionsReachTheModel) {
  const auto robot = kinematics::RobotModel::fromUrdfString(kUrdf, "mini");
  SimOptions o = miniOptions();
  o.physics.solver = "cg";
  o.physics.iterations = 25;
  o.physics.tolerance = 1e-6;
  const ModelPtr m = loadModelFromXmlString(writeMjcf(robot, RobotLayout::make(robot, o), o), "mini");
  EXPECT_EQ(m->opt.solver, mjSOL_CG);
  EXPECT_EQ(m->opt.iterations, 25);
  EXPECT_DOUBLE_EQ(m->opt.tolerance, 1e-6);
}

TEST(MjcfWriter, ExcludesShoulderAgainstBody) {
  const auto robot = kinematics::RobotModel::fromUrdfString(kUrdf, "mini");
  const SimOptions o = miniOptions();
  const std::string xml = writeMjcf(robot, RobotLayout::make(robot, o), o);
  EXPECT_NE(xml.find("<exclude body1=\"base\" body2=\"l1\"/>"), std::string::npos);
}

TEST(MjcfWriter, MovingLinkWithoutMassIsNamed) {
  std::string urdf = kUrdf;
  const std::string moving = "<link name=\"lf2\"><inertial><mass value=\"0.05\"/>";
  urdf.replace(urdf.find(moving), moving.size(), "<link name=\"lf2\"><inertial><mass value=\"0\"/>");
  const auto robot = kinematics::RobotModel::fromUrdfString(urdf, "mini");
  const SimOptions o = miniOptions();
  try {
    writeMjcf(robot, RobotLayout::make(robot, o), o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lf2"), std::string::npos) << e.what();
  }
}

TEST(RobotLayout, MissingRootLinkNamesTheOption) {
  const auto robot = kinematics::RobotModel::fromUrdfString(kUrdf, "mini");
  SimOptions o = miniOptions();
  o.right_hand_root = "nope";
  try {
    RobotLayout::make(robot, o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("right_hand_root"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::sim
