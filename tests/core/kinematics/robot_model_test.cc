#include "dualpick/core/kinematics/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "dualpick/core/geometry/transforms.h"
#include "dualpick_test_paths.h"

namespace dualpick::kinematics {
namespace {

constexpr double kParseTol = 1e-12;  // values read from the XML (printed with enough digits)

// Branching tree: base -> a -> {b -> c -> d, e -> f}; j3 fixed, j4 continuous, j6 mimics j5.
const char* const kTreeUrdf = R"(
<robot name="tree">
  <material name="red"><color rgba="1 0 0 0.5"/></material>
  <link name="base"/>
  <link name="a">
    <inertial><origin xyz="0.05 -0.1 0.2" rpy="0 0 1.5707963267948966"/><mass value="2.5"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial>
    <collision name="upper_capsule"><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
    <collision name="upper_cyl"><geometry><cylinder radius="0.04" length="0.2"/></geometry></collision>
    <collision name="block"><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
    <visual name="ball"><geometry><sphere radius="0.07"/></geometry><material name="red"/></visual>
  </link>
  <link name="b"/><link name="c"/><link name="d"/><link name="e"/><link name="f"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="a"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/><axis xyz="0.3 0.5 0.8"/>
    <limit lower="-2.5" upper="1.5" effort="40" velocity="2"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0.1 0.4"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.4" effort="100" velocity="0.5"/>
  </joint>
  <joint name="j3" type="fixed">
    <parent link="b"/><child link="c"/><origin xyz="0.2 0 0"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="c"/><child link="d"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="a"/><child link="e"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="e"/><child link="f"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <mimic joint="j5" multiplier="-0.5" offset="0.1"/>
  </joint>
</robot>)";

// A two-link robot whose link "arm" holds `geometry` as its only collision.
std::string withCollision(const std::string& geometry) {
  return R"(<robot name="one"><link name="base"/><link name="arm"><collision name="shape"><geometry>)" + geometry +
         R"(</geometry></collision></link>
    <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
}

template <typename Exception, typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception of the expected type";
  return "";
}

TEST(RobotModel, TreeIsInDepthFirstPreOrder) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  EXPECT_EQ(model.name(), "tree");
  EXPECT_EQ(model.source(), "tree.urdf");
  const auto& links = model.links();
  const auto& joints = model.joints();
  ASSERT_EQ(links.size(), 7u);
  ASSERT_EQ(joints.size(), 6u);
  EXPECT_EQ(links[0].name, "base");
  EXPECT_EQ(links[0].parent_joint, -1);
  std::set<std::string> names;
  for (const auto& l : links) names.insert(l.name);
  EXPECT_EQ(names, (std::set<std::string>{"base", "a", "b", "c", "d", "e", "f"}));
  for (size_t i = 0; i < joints.size(); ++i) {
    EXPECT_EQ(joints[i].child_link, static_cast<int>(i) + 1) << joints[i].name;
    EXPECT_LT(joints[i].parent_link, joints[i].child_link) << joints[i].name;
    EXPECT_EQ(links[joints[i].child_link].parent_joint, static_cast<int>(i));
  }
  // Pre-order: every subtree occupies a contiguous index range starting at its root.
  std::vector<int> subtree_size(links.size(), 1);
  for (int i = static_cast<int>(links.size()) - 1; i > 0; --i)
    subtree_size[joints[links[i].parent_joint].parent_link] += subtree_size[i];
  for (int i = 1; i < static_cast<int>(links.size()); ++i) {
    const int parent = joints[links[i].parent_joint].parent_link;
    EXPECT_GT(i, parent);
    EXPECT_LE(i + subtree_size[i], parent + subtree_size[parent]) << links[i].name << " escapes its parent's range";
  }
  // Parent/child relations from the XML.
  auto parentOf = [&](const std::string& link) {
    return links[joints[links[model.linkIndex(link)].parent_joint].parent_link].name;
  };
  EXPECT_EQ(parentOf("a"), "base");
  EXPECT_EQ(parentOf("b"), "a");
  EXPECT_EQ(parentOf("c"), "b");
  EXPECT_EQ(parentOf("d"), "c");
  EXPECT_EQ(parentOf("e"), "a");
  EXPECT_EQ(parentOf("f"), "e");
  EXPECT_EQ(links[model.linkIndex("a")].child_joints.size(), 2u);
}

TEST(RobotModel, MovableJointsDefineTheCoordinates) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  ASSERT_EQ(model.dof(), 5);
  int previous = -1;
  for (int k = 0; k < model.dof(); ++k) {
    const Joint& joint = model.joints()[model.movableJoints()[k]];
    EXPECT_TRUE(joint.movable());
    EXPECT_EQ(joint.q_index, k);
    EXPECT_GT(model.movableJoints()[k], previous);  // tree order
    previous = model.movableJoints()[k];
  }
  const Joint& fixed = model.joints()[model.jointIndex("j3")];
  EXPECT_EQ(fixed.type, JointType::kFixed);
  EXPECT_EQ(fixed.q_index, -1);
  EXPECT_EQ(model.joints()[model.jointIndex("j2")].type, JointType::kPrismatic);
  EXPECT_EQ(model.joints()[model.jointIndex("j4")].type, JointType::kContinuous);

  const auto chain = model.movableChainTo("f");
  ASSERT_EQ(chain.size(), 3u);
  EXPECT_EQ(model.joints()[chain[0]].name, "j1");
  EXPECT_EQ(model.joints()[chain[1]].name, "j5");
  EXPECT_EQ(model.joints()[chain[2]].name, "j6");
  const auto chain_d = model.movableChainTo("d");  // skips the fixed j3
  ASSERT_EQ(chain_d.size(), 3u);
  EXPECT_EQ(model.joints()[chain_d[2]].name, "j4");
  EXPECT_TRUE(model.movableChainTo("base").empty());
}

TEST(RobotModel, LimitsAxesAndOrigins) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  const Joint& j1 = model.joints()[model.jointIndex("j1")];
  EXPECT_DOUBLE_EQ(j1.lower, -2.5);
  EXPECT_DOUBLE_EQ(j1.upper, 1.5);
  EXPECT_DOUBLE_EQ(j1.effort, 40.0);
  EXPECT_DOUBLE_EQ(j1.velocity, 2.0);
  EXPECT_NEAR(j1.axis.norm(), 1.0, kParseTol);
  EXPECT_LT((j1.axis - Eigen::Vector3d(0.3, 0.5, 0.8).normalized()).norm(), kParseTol);
  const Eigen::Isometry3d expected = geometry::fromXyzRpy({0.1, 0.2, 0.3}, {0.3, -0.2, 0.5});
  EXPECT_LT((j1.T_parent_joint.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), kParseTol);

  const Eigen::VectorXd lo = model.lowerLimits(), hi = model.upperLimits();
  const int j2 = model.joints()[model.jointIndex("j2")].q_index;
  const int j4 = model.joints()[model.jointIndex("j4")].q_index;
  EXPECT_DOUBLE_EQ(lo[j2], -0.2);
  EXPECT_DOUBLE_EQ(hi[j2], 0.4);
  EXPECT_DOUBLE_EQ(lo[j4], -M_PI);  // continuous joints span one turn
  EXPECT_DOUBLE_EQ(hi[j4], M_PI);
  EXPECT_EQ(model.zeroConfiguration().size(), 5);
  EXPECT_TRUE((lo.array() < hi.array()).all());
}

TEST(RobotModel, InertialIsExpressedInLinkAxes) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  const auto& inertial = model.links()[model.linkIndex("a")].inertial;
  ASSERT_TRUE(inertial.has_value());
  EXPECT_DOUBLE_EQ(inertial->mass, 2.5);
  EXPECT_LT((inertial->com_link - Eigen::Vector3d(0.05, -0.1, 0.2)).norm(), kParseTol);
  // The inertial frame is yawed by 90 deg: its x (ixx = 1) lies along the link's y.
  EXPECT_LT((inertial->inertia_link - Eigen::Vector3d(2, 1, 3).asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff(),
            kParseTol)
      << inertial->inertia_link;
  EXPECT_FALSE(model.links()[model.linkIndex("b")].inertial.has_value());
}

TEST(RobotModel, MimicIsResolvedAndApplied) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  const Joint& j6 = model.joints()[model.jointIndex("j6")];
  ASSERT_TRUE(j6.mimic.has_value());
  EXPECT_EQ(j6.mimic->master_joint, model.jointIndex("j5"));
  EXPECT_DOUBLE_EQ(j6.mimic->multiplier, -0.5);
  EXPECT_DOUBLE_EQ(j6.mimic->offset, 0.1);
  EXPECT_FALSE(model.joints()[model.jointIndex("j5")].mimic.has_value());

  Eigen::VectorXd q(5);
  q << 0.1, 0.2, 0.3, 0.8, 9.0;
  const int master = model.joints()[model.jointIndex("j5")].q_index;
  const int slave = j6.q_index;
  Eigen::VectorXd expected = q;
  expected[slave] = -0.5 * q[master] + 0.1;
  model.applyMimic(q);
  EXPECT_LT((q - expected).cwiseAbs().maxCoeff(), kParseTol) << q.transpose();
  Eigen::VectorXd wrong(4);
  EXPECT_THROW(model.applyMimic(wrong), std::invalid_argument);
}

TEST(RobotModel, CapsuleNamingConvention) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  const Link& a = model.links()[model.linkIndex("a")];
  ASSERT_EQ(a.collisions.size(), 3u);
  const Shape& capsule = a.collisions[0];
  EXPECT_EQ(capsule.name, "upper_capsule");
  EXPECT_EQ(capsule.type, ShapeType::kCapsule);
  EXPECT_DOUBLE_EQ(capsule.radius, 0.05);
  EXPECT_DOUBLE_EQ(capsule.length, 0.3);
  EXPECT_LT((capsule.T_link_shape.translation() - Eigen::Vector3d(0, 0, 0.1)).norm(), kParseTol);
  const Shape& cylinder = a.collisions[1];
  EXPECT_EQ(cylinder.name, "upper_cyl");
  EXPECT_EQ(cylinder.type, ShapeType::kCylinder);
  EXPECT_DOUBLE_EQ(cylinder.radius, 0.04);
  const Shape& box = a.collisions[2];
  EXPECT_EQ(box.type, ShapeType::kBox);
  EXPECT_LT((box.box_size - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), kParseTol);
  ASSERT_EQ(a.visuals.size(), 1u);
  EXPECT_EQ(a.visuals[0].type, ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(a.visuals[0].radius, 0.07);
  EXPECT_LT((a.visuals[0].rgba - Eigen::Vector4d(1, 0, 0, 0.5)).norm(), kParseTol);
  // A box or sphere named *_capsule is not a capsule: only cylinders are promoted.
  const RobotModel box_named = RobotModel::fromUrdfString(
      R"(<robot name="r"><link name="base"><collision name="lid_capsule"><geometry><box size="1 1 1"/></geometry></collision></link></robot>)",
      "r.urdf");
  EXPECT_EQ(box_named.links()[0].collisions[0].type, ShapeType::kBox);
}

TEST(RobotModel, LookupsThrowNamingTheMissingEntry) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  EXPECT_TRUE(model.hasLink("e"));
  EXPECT_FALSE(model.hasLink("zz"));
  EXPECT_TRUE(model.hasJoint("j4"));
  EXPECT_FALSE(model.hasJoint("jj"));
  EXPECT_NE(messageOf<std::out_of_range>([&] { model.linkIndex("no_such_link"); }).find("no_such_link"),
            std::string::npos);
  EXPECT_NE(messageOf<std::out_of_range>([&] { model.jointIndex("no_such_joint"); }).find("no_such_joint"),
            std::string::npos);
}

TEST(RobotModel, MissingFileThrowsWithThePath) {
  const std::string path = "/nonexistent/dualpick/robot_missing.urdf";
  const std::string message = messageOf<std::runtime_error>([&] { RobotModel::fromUrdfFile(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

TEST(RobotModel, MalformedXmlThrowsNamingTheSource) {
  const std::string message = messageOf<std::runtime_error>(
      [] { RobotModel::fromUrdfString(R"(<robot name="x"><link name="base"></robot)", "broken_source.urdf"); });
  EXPECT_NE(message.find("broken_source.urdf"), std::string::npos) << message;
}

TEST(RobotModel, PrimitivesAcceptedMeshRejected) {
  EXPECT_NO_THROW(RobotModel::fromUrdfString(withCollision(R"(<sphere radius="0.1"/>)"), "sphere.urdf"));
  const std::string message = messageOf<std::runtime_error>(
      [] { RobotModel::fromUrdfString(withCollision(R"(<mesh filename="arm.stl"/>)"), "mesh_robot.urdf"); });
  EXPECT_NE(message.find("mesh_robot.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("mesh"), std::string::npos) << message;
  EXPECT_NE(message.find("arm"), std::string::npos) << message;  // the offending link
}

TEST(RobotModel, MimicOfMissingJointRejected) {
  const std::string xml = R"(<robot name="m"><link name="base"/><link name="finger"/>
    <joint name="finger_joint" type="revolute"><parent link="base"/><child link="finger"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="ghost_joint"/></joint></robot>)";
  const std::string message = messageOf<std::runtime_error>([&] { RobotModel::fromUrdfString(xml, "mimic.urdf"); });
  EXPECT_NE(message.find("mimic.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("ghost_joint"), std::string::npos) << message;
}

TEST(RobotModel, ProjectUrdfParses) {
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP() << "not present yet: " << test::kRobotUrdf;
  const RobotModel model = RobotModel::fromUrdfFile(test::kRobotUrdf);
  std::vector<std::string> expected{"torso_yaw"};
  for (const char* arm : {"j_arm1_", "j_arm2_"})
    for (int i = 1; i <= 7; ++i) expected.push_back(arm + std::to_string(i));
  for (const auto& name : expected) {
    ASSERT_TRUE(model.hasJoint(name)) << name;
    const Joint& joint = model.joints()[model.jointIndex(name)];
    EXPECT_TRUE(joint.movable()) << name;
    EXPECT_LT(joint.lower, joint.upper) << name;
  }
}

}  // namespace
}  // namespace dualpick::kinematics
