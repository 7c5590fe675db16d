// The real robot's pre-motion checks: limits at dense samples, start against the measured
// state, freshness and the form of joint-state messages; every refusal names joint, time, limit.
#include "dualpick/hardware/trajectory_safety.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace dualpick::hardware {
namespace {

constexpr double kTimeTol = 0.01;  // s: where a refusal says the violation happens

JointLimits twoJoints() {
  JointLimits l;
  l.names = {"a", "b"};
  l.lower = Eigen::Vector2d(-1.0, -2.0);
  l.upper = Eigen::Vector2d(1.0, 2.0);
  l.velocity = Eigen::Vector2d(2.0, 2.0);
  l.acceleration = Eigen::Vector2d(20.0, 20.0);
  return l;
}

// Only the positions matter (velocities and accelerations all but unlimited).
JointLimits positionsOnly() {
  JointLimits l = twoJoints();
  l.velocity *= 100.0;
  l.acceleration *= 1e4;
  return l;
}

robot::JointTrajectory line(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double duration) {
  robot::JointTrajectory tr;
  tr.joint_names = {"a", "b"};
  tr.times = {0.0, duration};
  tr.positions = {from, to};
  return tr;
}

TEST(TrajectorySafety, AcceptsATrajectoryWithinAllLimits) {
  // Rest-to-rest cubic over 0.5 rad in 1 s: peak velocity 0.75 rad/s, acceleration 3 rad/s^2.
  const auto r = checkTrajectoryLimits(line({0, 0}, {0.5, -0.5}, 1.0), twoJoints());
  EXPECT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.status, SafetyStatus::kOk);
}

TEST(TrajectorySafety, RefusesAPositionBeyondALimitNamingJointTimeAndLimit) {
  robot::JointTrajectory tr;
  tr.joint_names = {"a", "b"};
  tr.times = {0.0, 1.0, 2.0};
  tr.positions = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1.98), Eigen::Vector2d(0, 0)};
  tr.velocities = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1.0), Eigen::Vector2d(0, 0)};  // overshoots 2.0
  const auto r = checkTrajectoryLimits(tr, positionsOnly());
  ASSERT_EQ(r.status, SafetyStatus::kPositionLimit) << r.reason;
  EXPECT_EQ(r.joint, "b");
  EXPECT_DOUBLE_EQ(r.limit, 2.0);
  EXPECT_GT(r.value, 2.0);
  EXPECT_GT(r.time, 1.0);  // between the waypoints: only dense samples see it
  EXPECT_LT(r.time, 2.0);
  EXPECT_NE(r.reason.find("joint 'b'"), std::string::npos);
  EXPECT_NE(r.reason.find("upper limit 2"), std::string::npos);
  EXPECT_NE(r.reason.find("t = "), std::string::npos);
}

TEST(TrajectorySafety, RefusesAWaypointBelowTheLowerLimit) {
  const auto r = checkTrajectoryLimits(line({0, 0}, {-1.2, 0}, 2.0), twoJoints());
  ASSERT_EQ(r.status, SafetyStatus::kPositionLimit);
  EXPECT_EQ(r.joint, "a");
  EXPECT_DOUBLE_EQ(r.limit, -1.0);
  EXPECT_NE(r.reason.find("lower limit"), std::string::npos);
}

TEST(TrajectorySafety, RefusesADiscontinuityAsAVelocityViolation) {
  // 0.8 rad in 10 ms: a jump, not a motion.
  robot::JointTrajectory tr;
  tr.joint_names = {"a", "b"};
  tr.times = {0.0, 1.0, 1.01, 2.0};
  tr.positions = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0.1), Eigen::Vector2d(0, 0.9), Eigen::Vector2d(0, 1.0)};
  tr.velocities.assign(4, Eigen::Vector2d::Zero());  // at rest at each waypoint: only the jump is fast
  JointLimits limits = twoJoints();
  limits.acceleration *= 1e4;  // else the acceleration check refuses it first (as it should)
  EXPECT_EQ(checkTrajectoryLimits(tr, twoJoints()).joint, "b");
  const auto r = checkTrajectoryLimits(tr, limits);
  ASSERT_EQ(r.status, SafetyStatus::kVelocityLimit) << r.reason;
  EXPECT_EQ(r.joint, "b");
  EXPECT_DOUBLE_EQ(r.limit, 2.0);
  EXPECT_GT(r.time, 1.0);
  EXPECT_LT(r.time, 1.01);
  EXPECT_NE(r.reason.find("velocity"), std::string::npos);
}

TEST(TrajectorySafety, RefusesAnAccelerationBeyondItsLimit) {
  // 0.1 rad in 0.15 s: peak velocity 1 rad/s (fine), acceleration 26.7 rad/s^2 (> 20) at t = 0.
  const auto r = checkTrajectoryLimits(line({0, 0}, {0.1, 0}, 0.15), twoJoints());
  ASSERT_EQ(r.status, SafetyStatus::kAccelerationLimit) << r.reason;
  EXPECT_EQ(r.joint, "a");
  EXPECT_DOUBLE_EQ(r.limit, 20.0);
  EXPECT_NEAR(r.time, 0.0, kTimeTol);
}

TEST(TrajectorySafety, MarginsScaleTheLimits) {
  const auto tr = line({0, 0}, {1.0, 0}, 1.0);  // peak 1.5 rad/s
  TrajectorySafetyOptions o;
  EXPECT_TRUE(checkTrajectoryLimits(tr, twoJoints(), o).ok());
  o.velocity_margin = 0.5;  // 1 rad/s allowed
  EXPECT_EQ(checkTrajectoryLimits(tr, twoJoints(), o).status, SafetyStatus::kVelocityLimit);
}

TEST(TrajectorySafety, RefusesUnknownJointsAndMalformedTrajectories) {
  auto tr = line({0, 0}, {0.1, 0.1}, 1.0);
  tr.joint_names = {"a", "c"};
  const auto unknown = checkTrajectoryLimits(tr, twoJoints());
  EXPECT_EQ(unknown.status, SafetyStatus::kUnknownJoint);
  EXPECT_EQ(unknown.joint, "c");
  auto nan = line({0, 0}, {0.1, std::numeric_limits<double>::quiet_NaN()}, 1.0);
  EXPECT_EQ(checkTrajectoryLimits(nan, twoJoints()).status, SafetyStatus::kInvalid);
  auto sizes = line({0, 0}, {0.1, 0.1}, 1.0);
  sizes.positions.pop_back();
  EXPECT_EQ(checkTrajectoryLimits(sizes, twoJoints()).status, SafetyStatus::kInvalid);
}

TEST(TrajectorySafety, ChecksTheStartAgainstTheMeasuredState) {
  const auto tr = line({0.0, 0.5}, {0.1, 0.5}, 1.0);
  const std::vector<std::string> measured_names = {"x", "b", "a"};  // any order, a superset
  EXPECT_TRUE(checkTrajectoryStart(tr, measured_names, Eigen::Vector3d(9.0, 0.51, 0.02)).ok());
  const auto r = checkTrajectoryStart(tr, measured_names, Eigen::Vector3d(9.0, 0.3, 0.0));
  ASSERT_EQ(r.status, SafetyStatus::kStartMismatch);
  EXPECT_EQ(r.joint, "b");
  EXPECT_NEAR(r.value, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(r.limit, TrajectorySafetyOptions{}.start_tolerance);
  EXPECT_NE(r.reason.find("joint 'b'"), std::string::npos);
  const auto missing = checkTrajectoryStart(tr, {"a"}, Eigen::VectorXd::Zero(1));
  EXPECT_EQ(missing.status, SafetyStatus::kUnknownJoint);
  EXPECT_EQ(missing.joint, "b");
  // A NaN measurement never passes.
  EXPECT_FALSE(checkTrajectoryStart(tr, measured_names, Eigen::Vector3d(0, std::nan(""), 0)).ok());
}

TEST(TrajectorySafety, FreshnessRefusesOldFutureAndNonFiniteStamps) {
  EXPECT_TRUE(checkStateFresh(10.0, 10.05, 0.1).ok());
  const auto old = checkStateFresh(9.0, 10.0, 0.1);
  EXPECT_EQ(old.status, SafetyStatus::kStale);
  EXPECT_NEAR(old.value, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(old.limit, 0.1);
  EXPECT_NE(old.reason.find("1 s old"), std::string::npos);
  EXPECT_EQ(checkStateFresh(11.0, 10.0, 0.1).status, SafetyStatus::kStale);
  EXPECT_EQ(checkStateFresh(std::nan(""), 10.0, 0.1).status, SafetyStatus::kStale);
}

TEST(TrajectorySafety, StateMessagesNeedMatchingCountsFiniteValuesAndEveryJoint) {
  const std::vector<std::string> names = {"a", "b"};
  EXPECT_TRUE(checkStateMessage(names, {0, 1}, {}, {}, {"a", "b"}).ok());
  EXPECT_TRUE(checkStateMessage(names, {0, 1}, {0, 0}, {0, 0}, {"b"}).ok());
  const auto count = checkStateMessage(names, {0}, {}, {}, {"a"});
  EXPECT_EQ(count.status, SafetyStatus::kInvalid);
  EXPECT_NE(count.reason.find("2 names but 1 positions"), std::string::npos);
  EXPECT_NE(checkStateMessage(names, {0, 1}, {0}, {}, {}).reason.find("velocities"), std::string::npos);
  const auto nan = checkStateMessage(names, {0, std::nan("")}, {}, {}, {});
  EXPECT_EQ(nan.joint, "b");
  EXPECT_NE(nan.reason.find("nan"), std::string::npos);
  EXPECT_EQ(checkStateMessage(names, {0, 1}, {}, {}, {"c"}).joint, "c");
  EXPECT_EQ(checkStateMessage({"a", "a"}, {0, 1}, {}, {}, {}).joint, "a");
}

}  // namespace
}  // namespace dualpick::hardware
