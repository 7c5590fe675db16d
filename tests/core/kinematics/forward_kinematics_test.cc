#include "dualpick/core/kinematics/forward_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"
#include "test_robots.h"

namespace dualpick::kinematics {
namespace {

constexpr double kExactTol = 1e-12;      // poses that are products of exact elementary rotations
constexpr double kFdStep = 1e-6;         // central-difference step [rad or m]
constexpr double kJacobianFdTol = 1e-7;  // Jacobian vs central differences (truncation + round-off)
constexpr int kRandomConfigurations = 200;
constexpr unsigned kSeed = 20240611;

// Hand-computable chain: yaw about z at 1 m height, a slider along the rotated x, a fixed tool.
const char* const kChainUrdf = R"(
<robot name="chain">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="tool"/>
  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="l2"/><child link="tool"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>
</robot>)";



Eigen::Matrix3d rotZ(double a) {
  Eigen::Matrix3d R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}


void expectPoseNear(const Eigen::Isometry3d& actual, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double tol,
                    const std::string& what) {
  EXPECT_LT((actual.linear() - R).cwiseAbs().maxCoeff(), tol) << what << " rotation\n" << actual.linear();
  EXPECT_LT((actual.translation() - t).cwiseAbs().maxCoeff(), tol)
      << what << " translation " << actual.translation().transpose();
}

TEST(ForwardKinematics, ChainAtZeroIsTheStackedOrigins) {
  const RobotModel model = RobotModel::fromUrdfString(kChainUrdf, "chain.urdf");
  const auto T = linkPoses(model, Eigen::VectorXd::Zero(2));
  ASSERT_EQ(T.size(), 4u);
  expectPoseNear(T[0], Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), kExactTol, "base");
  expectPoseNear(T[1], Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1), kExactTol, "l1");
  expectPoseNear(T[2], rotZ(M_PI / 2), Eigen::Vector3d(0.5, 0, 1), kExactTol, "l2");
  expectPoseNear(T[3], rotZ(M_PI / 2), Eigen::Vector3d(0.5, 0, 1.2), kExactTol, "tool");
}

TEST(ForwardKinematics, ChainAtHandComputedConfiguration) {
  const RobotModel model = RobotModel::fromUrdfString(kChainUrdf, "chain.urdf");
  // yaw = pi/2 turns the arm to +y; the slider moves 0.3 m along l2's x, which is l1's y, i.e. root -x.
  const Eigen::Vector2d q(M_PI / 2, 0.3);
  const auto T = linkPoses(model, q);
  expectPoseNear(T[1], rotZ(M_PI / 2), Eigen::Vector3d(0, 0, 1), kExactTol, "l1");
  expectPoseNear(T[2], rotZ(M_PI), Eigen::Vector3d(-0.3, 0.5, 1), kExactTol, "l2");
  expectPoseNear(T[3], rotZ(M_PI), Eigen::Vector3d(-0.3, 0.5, 1.2), kExactTol, "tool");
}

TEST(ForwardKinematics, ChainJacobianHandComputed) {
  const RobotModel model = RobotModel::fromUrdfString(kChainUrdf, "chain.urdf");
  const Eigen::Vector2d q(M_PI / 2, 0.3);
  const Eigen::Vector3d point_tool(0.1, 0, 0);  // 0.1 m along the tool's x = root -x
  const Jacobian6 J = jacobian(model, q, 3, point_tool);
  // The point sits at (-0.4, 0.5, 1.2); yaw about root z through (0,0,1): v = z x (-0.4, 0.5, 0.2).
  Jacobian6 expected = Jacobian6::Zero(6, 2);
  expected.col(0) << -0.5, -0.4, 0, 0, 0, 1;
  expected.col(1) << -1, 0, 0, 0, 0, 0;
  EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), kExactTol) << J;
}

TEST(ForwardKinematics, MotionIsAboutTheAxisInTheRotatedJointFrame) {
  // The joint frame is rolled by 90 deg, so its z axis is the parent's -y; a slider follows.
  const RobotModel model = RobotModel::fromUrdfString(R"(
    <robot name="rolled"><link name="base"/><link name="arm"/><link name="slider"/>
      <joint name="turn" type="revolute"><parent link="base"/><child link="arm"/>
        <origin xyz="0 0 0.5" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
        <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
      <joint name="push" type="prismatic"><parent link="arm"/><child link="slider"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>)",
                                                      "rolled.urdf");
  const auto T = linkPoses(model, Eigen::Vector2d(M_PI / 2, 0.2));
  // Rx(pi/2) Rz(pi/2): arm x -> root z, arm y -> root -x, arm z -> root -y.
  Eigen::Matrix3d R_root_arm;
  R_root_arm.col(0) << 0, 0, 1;
  R_root_arm.col(1) << -1, 0, 0;
  R_root_arm.col(2) << 0, -1, 0;
  expectPoseNear(T[1], R_root_arm, Eigen::Vector3d(0, 0, 0.5), kExactTol, "arm");
  expectPoseNear(T[2], R_root_arm, Eigen::Vector3d(0, 0, 0.7), kExactTol, "slider");
}

TEST(ForwardKinematics, LinkPoseMatchesLinkPoses) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed);
  for (int n = 0; n < kRandomConfigurations; ++n) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const auto T = linkPoses(model, q);
    ASSERT_EQ(T.size(), model.links().size());
    for (int link = 0; link < static_cast<int>(T.size()); ++link)
      EXPECT_LT((linkPose(model, q, link).matrix() - T[link].matrix()).cwiseAbs().maxCoeff(), kExactTol)
          << "link " << model.links()[link].name;
  }
}

TEST(ForwardKinematics, LinkPosesIntoReusedBufferMatches) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed + 1);
  std::vector<Eigen::Isometry3d> buffer(2, Eigen::Isometry3d::Identity());  // wrong size on purpose
  for (int n = 0; n < 10; ++n) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    linkPoses(model, q, buffer);
    const auto T = linkPoses(model, q);
    ASSERT_EQ(buffer.size(), T.size());
    for (size_t i = 0; i < T.size(); ++i) EXPECT_TRUE(buffer[i].isApprox(T[i], kExactTol));
  }
}

TEST(ForwardKinematics, JacobianMatchesCentralDifferences) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed + 2);
  std::uniform_real_distribution<double> offset(-0.3, 0.3);
  double max_error = 0.0;
  for (int n = 0; n < kRandomConfigurations; ++n) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const auto T = linkPoses(model, q);
    for (int link = 0; link < static_cast<int>(model.links().size()); ++link) {
      const Eigen::Vector3d point_link(offset(rng), offset(rng), offset(rng));
      const Jacobian6 J = jacobian(model, T, link, point_link);
      ASSERT_EQ(J.cols(), model.dof());
      for (int k = 0; k < model.dof(); ++k) {
        Eigen::VectorXd q_plus = q, q_minus = q;
        q_plus[k] += kFdStep;
        q_minus[k] -= kFdStep;
        const Eigen::Isometry3d T_plus = linkPose(model, q_plus, link), T_minus = linkPose(model, q_minus, link);
        Eigen::Matrix<double, 6, 1> fd;
        fd.head<3>() = (T_plus * point_link - T_minus * point_link) / (2 * kFdStep);
        const Eigen::AngleAxisd dR(T_plus.linear() * T_minus.linear().transpose());
        fd.tail<3>() = dR.angle() * dR.axis() / (2 * kFdStep);
        const double error = (J.col(k) - fd).cwiseAbs().maxCoeff();
        max_error = std::max(max_error, error);
        EXPECT_LT(error, kJacobianFdTol) << "link " << model.links()[link].name << " coordinate " << k << "\nJ "
                                         << J.col(k).transpose() << "\nfd " << fd.transpose();
      }
    }
  }
  std::ostringstream max_error_text;
  max_error_text << std::scientific << max_error;
  RecordProperty("max_jacobian_fd_error", max_error_text.str());
}

TEST(ForwardKinematics, JacobianOverloadsAgreeAndOffChainColumnsAreZero) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed + 3);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const int d = model.linkIndex("d");
  const Eigen::Vector3d point(0.1, -0.2, 0.05);
  const Jacobian6 J_q = jacobian(model, q, d, point);
  const Jacobian6 J_poses = jacobian(model, linkPoses(model, q), d, point);
  Jacobian6 J_into = Jacobian6::Constant(6, 1, 42.0);  // wrong size and garbage on purpose
  jacobian(model, linkPoses(model, q), d, point, J_into);
  EXPECT_LT((J_q - J_poses).cwiseAbs().maxCoeff(), kExactTol);
  ASSERT_EQ(J_into.cols(), model.dof());
  EXPECT_LT((J_q - J_into).cwiseAbs().maxCoeff(), kExactTol);
  // d hangs off j1 -> j2 -> j3 (fixed) -> j4; the branch j5/j6 does not move it.
  for (const char* off_chain : {"j5", "j6"})
    EXPECT_EQ(J_q.col(model.joints()[model.jointIndex(off_chain)].q_index).cwiseAbs().maxCoeff(), 0.0) << off_chain;
  for (const char* on_chain : {"j1", "j2", "j4"})
    EXPECT_GT(J_q.col(model.joints()[model.jointIndex(on_chain)].q_index).norm(), 0.1) << on_chain;
  // A prismatic column has no angular part; the root link has an all-zero Jacobian.
  EXPECT_EQ(J_q.col(model.joints()[model.jointIndex("j2")].q_index).tail<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(jacobian(model, q, 0, point).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ForwardKinematics, MimicCoordinateIsAnIndependentColumn) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed + 4);
  Eigen::VectorXd q = randomConfiguration(model, rng);
  const int f = model.linkIndex("f");
  const int j6 = model.joints()[model.jointIndex("j6")].q_index;
  // Moving only the mimic coordinate moves f: FK reads q as given and does not re-apply the mimic.
  Eigen::VectorXd q_moved = q;
  q_moved[j6] += 0.5;
  EXPECT_FALSE(linkPose(model, q, f).isApprox(linkPose(model, q_moved, f), 1e-3));
  EXPECT_GT(jacobian(model, q, f).col(j6).tail<3>().norm(), 0.99);
}

TEST(ForwardKinematics, WrongConfigurationSizeThrows) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  const Eigen::VectorXd q_short = Eigen::VectorXd::Zero(model.dof() - 1);
  try {
    linkPoses(model, q_short);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(std::to_string(model.dof() - 1)), std::string::npos) << message;
    EXPECT_NE(message.find(std::to_string(model.dof())), std::string::npos) << message;
  }
  EXPECT_THROW(linkPose(model, q_short, 1), std::invalid_argument);
  EXPECT_THROW(jacobian(model, q_short, 1), std::invalid_argument);
  EXPECT_THROW(linkPose(model, Eigen::VectorXd::Zero(model.dof() + 1), 1), std::invalid_argument);
}

TEST(ForwardKinematics, BadLinkIndexOrPoseCountThrows) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  const Eigen::VectorXd q = model.zeroConfiguration();
  const int n_links = static_cast<int>(model.links().size());
  EXPECT_THROW(linkPose(model, q, n_links), std::out_of_range);
  EXPECT_THROW(linkPose(model, q, -1), std::out_of_range);
  EXPECT_THROW(jacobian(model, q, n_links), std::out_of_range);
  std::vector<Eigen::Isometry3d> too_few(2, Eigen::Isometry3d::Identity());
  EXPECT_THROW(jacobian(model, too_few, 1), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::kinematics
