#include "dualpick/core/planning/costs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/planning/table1.h"
#include "dualpick/core/geometry/transforms.h"
#include "dualpick/core/kinematics/dynamics.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::planning {
namespace {

constexpr double kExact = 1e-12;
constexpr double kTorqueTol = 1e-9;    // N m, chain-only torques vs the full static RNEA
constexpr double kJacobianTol = 1e-5;  // finite-difference agreement
constexpr double kProjectionTol = 1e-7;
constexpr double kC = 1000.0;

const kinematics::RobotModel& robot() {
  static const auto model = kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf);
  return model;
}

TEST(CostTerms, ObstacleMatchesHandValues) {
  EXPECT_NEAR(obstacleTermCost(0.10, 0.05, kC), 0.0, kExact);
  EXPECT_NEAR(obstacleTermCost(0.05, 0.05, kC), 0.0, kExact);
  EXPECT_NEAR(obstacleTermCost(0.025, 0.05, kC), 0.5, kExact);
  EXPECT_NEAR(obstacleTermCost(0.0, 0.05, kC), 1.0, kExact);
  EXPECT_NEAR(obstacleTermCost(-0.01, 0.05, kC), kC + kC * 0.01, kExact);
}

TEST(CostTerms, JointLimitsMatchHandValues) {
  EXPECT_NEAR(jointLimitTermCost(0.0, -1.0, 1.0, 0.1, kC), 0.0, kExact);
  EXPECT_NEAR(jointLimitTermCost(-0.95, -1.0, 1.0, 0.1, kC), 0.5, 1e-9);
  EXPECT_NEAR(jointLimitTermCost(1.0, -1.0, 1.0, 0.1, kC), 1.0, kExact);
  EXPECT_NEAR(jointLimitTermCost(1.1, -1.0, 1.0, 0.1, kC), kC + kC * 0.1, 1e-9);
  EXPECT_GT(jointLimitTermCost(-1.001, -1.0, 1.0, 0.1, kC), 1.0);
}

TEST(CostTerms, OrientationDurationTorque) {
  EXPECT_NEAR(orientationTermCost(0.05, 0.1, kC), 0.5, kExact);
  EXPECT_NEAR(orientationTermCost(0.2, 0.1, kC), kC + kC * 0.2, kExact);
  EXPECT_NEAR(durationTermCost(1.0, 3.0), 0.25, kExact);
  EXPECT_NEAR(durationTermCost(0.0, 3.0), 0.0, kExact);
  EXPECT_LT(durationTermCost(1e6, 3.0), 1.0);
  EXPECT_NEAR(torqueTermCost(0.7, kC), 0.7, kExact);
  EXPECT_NEAR(torqueTermCost(1.5, kC), kC + kC * 0.5, kExact);
}

TEST(ClosureCost, Equations3And4) {
  constexpr double t_max = 0.005, o_max = 0.01;
  // Inside: linear in [0, 1).
  EXPECT_NEAR(closureTranslationCost(0.0, t_max, kC), 0.0, kExact);
  EXPECT_NEAR(closureTranslationCost(0.0025, t_max, kC), 0.5, kExact);
  EXPECT_NEAR(closureOrientationCost(0.0075, o_max, kC), 0.75, kExact);
  // At and beyond the maximum: C + C * dev >> 1.
  EXPECT_NEAR(closureTranslationCost(t_max, t_max, kC), kC + kC * t_max, kExact);
  EXPECT_NEAR(closureTranslationCost(0.02, t_max, kC), kC + kC * 0.02, kExact);
  EXPECT_NEAR(closureOrientationCost(0.3, o_max, kC), kC + kC * 0.3, kExact);
  EXPECT_GT(closureOrientationCost(o_max, o_max, kC), 100.0);
  // Eq. 2: half the max of each over the transition's configurations.
  EXPECT_NEAR(closureTransitionCost({0.2, 0.4, 0.1}, {0.6, 0.3}), 0.5 * 0.4 + 0.5 * 0.6, kExact);
}

TEST(ClosureCost, DeviationIsLargestComponent) {
  Eigen::Isometry3d T1 = geometry::fromXyzRpy({0.9, 0.2, 0.2}, {0.1, -0.2, 0.3});
  Eigen::Isometry3d T12 = geometry::fromXyzRpy({0.0, -0.4, 0.05}, {0.2, 0.1, 3.0});
  const RelativePose desired = relativePose(T1, T1 * T12);
  Eigen::Isometry3d T12_moved = geometry::fromXyzRpy({0.001, -0.403, 0.052}, {0.2, 0.1, 3.0 + 0.004});
  const ClosureDeviation d = closureDeviation(desired, relativePose(T1, T1 * T12_moved));
  EXPECT_NEAR(d.t_dev, 0.003, 1e-12);
  EXPECT_NEAR(d.o_dev, 0.004, 1e-9);
  EXPECT_NEAR(d.angle, 0.004, 1e-9);
  // Yaw wrapping across +-pi counts the short way round.
  Eigen::Isometry3d A = geometry::fromXyzRpy({0, 0, 0}, {0, 0, M_PI - 0.001});
  Eigen::Isometry3d B = geometry::fromXyzRpy({0, 0, 0}, {0, 0, -M_PI + 0.001});
  EXPECT_NEAR(closureDeviation(relativePose(Eigen::Isometry3d::Identity(), A), relativePose(Eigen::Isometry3d::Identity(), B)).o_dev,
              0.002, 1e-9);
}

TEST(DualArmCosts, ChainTorquesMatchFullModel) {
  auto p = test::table1Problem(robot(), false);
  DualArmCosts costs(p);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd theta(14);
    for (int i = 0; i < 14; ++i)
      theta[i] = std::uniform_real_distribution<double>(costs.lower()[i], costs.upper()[i])(rng);
    Eigen::VectorXd q = p.fixed_q;
    for (int i = 0; i < 14; ++i) q[robot().joints()[robot().jointIndex(p.joints[i])].q_index] = theta[i];
    const Eigen::VectorXd full = kinematics::gravityTorques(robot(), q);
    const Eigen::VectorXd mine = costs.plannedGravityTorques(theta);
    for (int i = 0; i < 14; ++i)
      EXPECT_NEAR(mine[i], full[robot().joints()[robot().jointIndex(p.joints[i])].q_index], kTorqueTol) << p.joints[i];
  }
}

TEST(DualArmCosts, Table1StartAndGoalAreValidAndClosureHolds) {
  auto p = test::table1Problem(robot(), true);
  DualArmCosts costs(p);
  const auto start = costs.configuration(p.start);
  EXPECT_EQ(start.violations, kViolationNone);
  EXPECT_NEAR(start.deviation.t_dev, 0.0, 1e-12);
  const auto goal = costs.configuration(p.goal);
  EXPECT_EQ(goal.violations, kViolationNone) << describeViolations(goal.violations);
  EXPECT_LT(goal.deviation.t_dev, costs.options().closure_t_max);
  // Hands 0.40 m apart, palms facing.
  EXPECT_NEAR(costs.closureReference().t.norm(), 0.40, 0.01);
  // The straight line violates closure in the middle (why the problem is hard).
  const auto mid = costs.configuration(0.5 * (p.start + p.goal));
  EXPECT_NE(mid.violations & (kViolationClosureTranslation | kViolationClosureOrientation), 0u);
  // Transition totals follow Eq. 1 with default weights.
  const auto t = costs.transition(p.start, p.start, 3);
  EXPECT_TRUE(t.valid());
  EXPECT_NEAR(t.total, t.obstacle + t.joint_limits + t.orientation + t.duration + t.torque + t.closure, kExact);
  EXPECT_NEAR(t.duration, 0.0, kExact);
}

TEST(DualArmCosts, ClosureJacobianAndProjection) {
  auto p = test::table1Problem(robot(), true);
  DualArmCosts costs(p);
  Eigen::VectorXd theta = 0.5 * (p.start + p.goal);
  Eigen::Matrix<double, 6, 1> e, e2;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 14), J2(6, 14);
  costs.closureError(theta, e, J);
  constexpr double h = 1e-6;
  for (int i = 0; i < 14; ++i) {
    Eigen::VectorXd t2 = theta;
    t2[i] += h;
    costs.closureError(t2, e2, J2);
    // J is -de/dtheta (a Newton step is J^+ e); the translation rows exactly, the rotation rows
    // only on the manifold (the rotation-vector error's derivative is omega at e = 0).
    EXPECT_LT((-(e2 - e).head<3>() / h - J.col(i).head<3>()).norm(), kJacobianTol) << "column " << i;
  }
  costs.closureError(p.start, e, J);
  for (int i = 0; i < 14; ++i) {
    Eigen::VectorXd t2 = p.start;
    t2[i] += h;
    costs.closureError(t2, e2, J2);
    EXPECT_LT((-(e2 - e) / h - J.col(i)).norm(), kJacobianTol) << "column " << i << " at the start";
  }
  EXPECT_LT(costs.projectClosure(theta, 20, 1e-9), kProjectionTol);
  const auto c = costs.configuration(theta);
  EXPECT_LT(c.deviation.t_dev, 1e-6);
  EXPECT_LT(c.deviation.o_dev, 1e-6);
}

class SphereAtPoint : public ObstacleDistance {
 public:
  SphereAtPoint(int link, Eigen::Vector3d centre, double radius) : link_(link), centre_(centre), radius_(radius) {}
  double minDistance(const std::vector<Eigen::Isometry3d>& T) override {
    return std::min(1.0, (T[link_].translation() - centre_).norm() - radius_);
  }

 private:
  int link_;
  Eigen::Vector3d centre_;
  double radius_;
};

TEST(DualArmCosts, ObstacleAndOrientationTermsOnTheRobot) {
  auto p = test::table1Problem(robot(), false);
  const int palm = robot().linkIndex("left_hand_palm");
  const Eigen::Vector3d at = kinematics::linkPose(robot(), [&] {
    Eigen::VectorXd q = p.fixed_q;
    for (int i = 0; i < 14; ++i) q[robot().joints()[robot().jointIndex(p.joints[i])].q_index] = p.start[i];
    return q;
  }(), palm).translation();
  SphereAtPoint sphere(palm, at + Eigen::Vector3d(0.025, 0, 0), 0.0);  // 25 mm away: half of d_safe
  p.obstacles = &sphere;
  {
    DualArmCosts costs(p);
    EXPECT_NEAR(costs.configuration(p.start).obstacle, 0.5, 1e-9);
  }
  SphereAtPoint inside(palm, at, 0.01);
  p.obstacles = &inside;
  {
    DualArmCosts costs(p);
    const auto c = costs.configuration(p.start);
    EXPECT_NEAR(c.obstacle, kC + kC * 0.01, 1e-9);
    EXPECT_EQ(c.violations, kViolationObstacle);
  }
  p.obstacles = nullptr;
  // Orientation: the palm's x axis vs itself rotated by 0.05 rad, max 0.1 -> 0.5.
  const Eigen::Matrix3d R = kinematics::linkPose(robot(), [&] {
    Eigen::VectorXd q = p.fixed_q;
    for (int i = 0; i < 14; ++i) q[robot().joints()[robot().jointIndex(p.joints[i])].q_index] = p.start[i];
    return q;
  }(), palm).linear();
  p.orientation.push_back({"left_hand_palm", Eigen::Vector3d::UnitX(),
                           geometry::axisAngle(R.col(2), 0.05) * R.col(0), 0.1});
  DualArmCosts costs(p);
  EXPECT_NEAR(costs.configuration(p.start).orientation, 0.5, 1e-9);
}

}  // namespace
}  // namespace dualpick::planning
