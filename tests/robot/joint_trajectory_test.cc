#include "dualpick/robot/joint_trajectory.h"

#include <gtest/gtest.h>

namespace dualpick::robot {
namespace {

constexpr double kTol = 1e-12;

TEST(JointTrajectory, InterpolatesThroughWaypointsWithRestAtEnds) {
  JointTrajectory tr;
  tr.joint_names = {"a", "b"};
  tr.times = {0.0, 1.0, 3.0};
  tr.positions = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, -1), Eigen::Vector2d(2, 0)};
  tr.validate();
  Eigen::VectorXd q, qd;
  for (size_t i = 0; i < tr.times.size(); ++i) {
    tr.sample(tr.times[i], q, qd);
    EXPECT_LT((q - tr.positions[i]).norm(), kTol);
  }
  tr.sample(0.0, q, qd);
  EXPECT_LT(qd.norm(), kTol);
  tr.sample(3.0, q, qd);
  EXPECT_LT(qd.norm(), kTol);
  tr.sample(1.0, q, qd);
  EXPECT_GT(qd[0], 0.0);             // monotone joint keeps moving through the waypoint
  EXPECT_NEAR(qd[1], 0.0, kTol);     // joint b turns at the waypoint: zero velocity, no overshoot
  tr.sample(10.0, q, qd);
  EXPECT_LT((q - tr.positions.back()).norm(), kTol);
}

TEST(JointTrajectory, VelocityIsTheDerivativeOfPosition) {
  JointTrajectory tr;
  tr.joint_names = {"a"};
  tr.times = {0.0, 0.7, 1.5};
  tr.positions = {Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 0.4), Eigen::VectorXd::Constant(1, 1.0)};
  constexpr double h = 1e-6;
  for (double t = 0.05; t < 1.5; t += 0.1) {
    Eigen::VectorXd q, qd;
    tr.sample(t, q, qd);
    const double fd = (tr.positionAt(t + h)[0] - tr.positionAt(t - h)[0]) / (2 * h);
    EXPECT_NEAR(qd[0], fd, 1e-6) << t;
  }
}

TEST(JointTrajectory, TimeParametrisedRespectsVelocityLimits) {
  const std::vector<Eigen::VectorXd> wp = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1.0, 0.2), Eigen::Vector2d(-0.5, 0.9)};
  const Eigen::Vector2d vmax(1.0, 0.5);
  const auto tr = JointTrajectory::timeParametrised({"a", "b"}, wp, vmax, 0.8);
  double peak_a = 0, peak_b = 0;
  for (double t = 0; t <= tr.duration(); t += 1e-3) {
    Eigen::VectorXd q, qd;
    tr.sample(t, q, qd);
    peak_a = std::max(peak_a, std::abs(qd[0]));
    peak_b = std::max(peak_b, std::abs(qd[1]));
  }
  EXPECT_LE(peak_a, 0.8 * vmax[0] + 1e-9);
  EXPECT_LE(peak_b, 0.8 * vmax[1] + 1e-9);
  EXPECT_GT(peak_a, 0.7 * 0.8 * vmax[0]);  // and is not needlessly slow on the limiting joint
}

TEST(JointTrajectory, TimeParametrisedRespectsAccelerationLimits) {
  // Short segments at generous velocity limits: acceleration decides the timing.
  const std::vector<Eigen::VectorXd> wp = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.3, -0.1), Eigen::Vector2d(0.2, 0.2)};
  const Eigen::Vector2d vmax(10.0, 10.0);
  constexpr double kAccel = 2.0;
  const auto tr = JointTrajectory::timeParametrised({"a", "b"}, wp, vmax, 1.0, 0.0, kAccel);
  double peak = 0;
  for (double t = 0; t <= tr.duration(); t += 1e-4) {
    Eigen::VectorXd q, qd, qdd;
    tr.sample(t, q, qd, qdd);
    peak = std::max(peak, qdd.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(peak, kAccel * (1.0 + 1e-6));
  EXPECT_GT(peak, 0.9 * kAccel);
  EXPECT_THROW(JointTrajectory::timeParametrised({"a", "b"}, wp, vmax, 1.0, 0.0, 0.0), std::invalid_argument);
}

TEST(JointTrajectory, ValidateNamesTheProblem) {
  JointTrajectory tr;
  tr.joint_names = {"a"};
  tr.times = {0.0, 0.0};
  tr.positions = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)};
  try {
    tr.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("increase"), std::string::npos);
  }
  tr.times = {0.0, 1.0};
  tr.positions[1] = Eigen::VectorXd::Constant(1, std::nan(""));
  EXPECT_THROW(tr.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::robot
