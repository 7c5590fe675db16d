#include "dualpick/core/planning/planner.h"

#include <gtest/gtest.h>

#include "core/planning/table1.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::planning {
namespace {

constexpr double kExactTol = 1e-12;

const kinematics::RobotModel& robot() {
  static const auto model = kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf);
  return model;
}

std::vector<Eigen::VectorXd> straightKeyframes(const DualArmProblem& p, int n) {
  std::vector<Eigen::VectorXd> k;
  for (int i = 0; i < n; ++i) k.push_back(p.start + (p.goal - p.start) * (static_cast<double>(i) / (n - 1)));
  return k;
}

TEST(Planner, PruneKeepsOnlyTheEndsOfAStraightValidPath) {
  const auto p = test::table1Problem(robot(), false);
  DualArmCosts costs(p);
  auto k = straightKeyframes(p, 12);
  pruneKeyframes(costs, k, PlanningOptions{});
  ASSERT_EQ(k.size(), 2u);
  EXPECT_LT((k.front() - p.start).norm(), kExactTol);
  EXPECT_LT((k.back() - p.goal).norm(), kExactTol);
}

TEST(Planner, PruneNeverJoinsAcrossAnInvalidStretch) {
  const auto p = test::table1Problem(robot(), false);
  DualArmCosts costs(p);
  PlanningOptions o;
  // A detour: start -> up (joint 2 +0.4) -> goal, straight segments valid, the direct one not
  // (the obstacle rejects configurations near the straight line's middle).
  auto k = straightKeyframes(p, 3);
  k[1][1] += 0.4;
  class MiddleWall : public ObstacleDistance {
   public:
    explicit MiddleWall(Eigen::Vector3d mid) : mid_(std::move(mid)) {}
    double minDistance(const std::vector<Eigen::Isometry3d>& T) override {
      // Distance of the left palm to where the straight path's middle puts it.
      const double r = (T[static_cast<size_t>(robot().linkIndex("left_hand_palm"))].translation() - mid_).norm();
      return std::min(1.0, r - 0.05);
    }
    Eigen::Vector3d mid_;
  };
  Eigen::VectorXd q = p.fixed_q;
  const Eigen::VectorXd mid = 0.5 * (p.start + p.goal);
  for (size_t i = 0; i < p.joints.size(); ++i)
    q[robot().joints()[robot().jointIndex(p.joints[i])].q_index] = mid[static_cast<Eigen::Index>(i)];
  MiddleWall wall(kinematics::linkPose(robot(), q, robot().linkIndex("left_hand_palm")).translation());
  auto pw = p;
  pw.obstacles = &wall;
  DualArmCosts walled(pw);
  ASSERT_FALSE(checkPath(walled, straightKeyframes(p, 2), o).valid);
  ASSERT_TRUE(checkPath(walled, k, o).valid);
  pruneKeyframes(walled, k, o);
  EXPECT_EQ(k.size(), 3u);
  EXPECT_TRUE(checkPath(walled, k, o).valid);
}

// A zigzag about the straight path (joint 2 +-0.3 rad at alternate keyframes): smoothing
// straightens it to the two ends (validity around obstacles: stomp_new_test).
TEST(Planner, InitialKeyframesFollowTheInitialPathEvenly) {
  DualArmProblem p;
  p.joints = {"a", "b"};
  p.start = Eigen::Vector2d(0.0, 0.0);
  p.goal = Eigen::Vector2d(2.0, 0.0);
  // Without a path: the straight line.
  const auto line = initialKeyframes(p, 5);
  ASSERT_EQ(line.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR((line[i] - Eigen::Vector2d(0.5 * i, 0.0)).norm(), 0.0, 1e-12);
  // Up 1, across 2, down 1: length 4, a keyframe every 1.
  p.initial_path = {Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(2.0, 1.0)};
  const auto bent = initialKeyframes(p, 5);
  ASSERT_EQ(bent.size(), 5u);
  const Eigen::Vector2d expected[] = {{0.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}, {2.0, 1.0}, {2.0, 0.0}};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR((bent[i] - expected[i]).norm(), 0.0, 1e-12) << i;
}

TEST(Planner, SmoothingStraightensAZigzag) {
  const auto p = test::table1Problem(robot(), false);
  DualArmCosts costs(p);
  const PlanningOptions o;
  auto zigzag = straightKeyframes(p, 9);
  for (size_t i = 1; i + 1 < zigzag.size(); ++i) zigzag[i][1] += i % 2 ? 0.3 : -0.3;
  ASSERT_TRUE(checkPath(costs, zigzag, o).valid);
  auto k = zigzag;
  smoothKeyframes(costs, k, o, 10, false, 0);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_LT((k.front() - p.start).norm(), kExactTol);
  EXPECT_LT((k.back() - p.goal).norm(), kExactTol);
}

TEST(Planner, AnInvalidPathIsNeverReportedSolved) {
  auto p = test::table1Problem(robot(), false);
  DualArmCosts costs(p);
  auto k = straightKeyframes(p, 4);
  k[1][3] = 10.0;  // far outside j_arm1_4's limits
  const PathCheck check = checkPath(costs, k, PlanningOptions{});
  EXPECT_FALSE(check.valid);
  EXPECT_TRUE(check.violations & kViolationJointLimits);
  PlanResult r;
  finishPlan(r, p, costs, PlanningOptions{}, k, check, PlannerStatus::kSolved, "claimed", PlannerStatus::kTimeout);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_NE(r.reason.find("joint limits"), std::string::npos) << r.reason;
}

TEST(Planner, RejectRequestNamesTheProblem) {
  auto p = test::table1Problem(robot(), false);
  std::optional<DualArmCosts> costs;
  EXPECT_FALSE(rejectRequest(p, PlanningOptions{}, costs).has_value());
  EXPECT_TRUE(costs.has_value());
  PlanningOptions bad;
  bad.acceleration_limit = -1.0;
  auto r = rejectRequest(p, bad, costs);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, PlannerStatus::kInvalidProblem);
  EXPECT_NE(r->reason.find("acceleration_limit"), std::string::npos) << r->reason;
  p.joints[2] = "no_such_joint";
  r = rejectRequest(p, PlanningOptions{}, costs);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->reason.find("no_such_joint"), std::string::npos) << r->reason;
}

TEST(Planner, TimedPlanRespectsVelocityAndAccelerationLimits) {
  const auto p = test::table1Problem(robot(), false);
  DualArmCosts costs(p);
  PlanningOptions o;
  o.acceleration_limit = 1.5;
  const auto tr = timePlan(p.joints, straightKeyframes(p, 5), costs.velocityLimits(), o);
  Eigen::VectorXd q, qd, qdd;
  for (double t = 0.0; t <= tr.duration(); t += 1e-3) {
    tr.sample(t, q, qd, qdd);
    ASSERT_LE(qdd.cwiseAbs().maxCoeff(), o.acceleration_limit * (1 + 1e-9)) << t;
    ASSERT_TRUE((qd.array().abs() <= o.velocity_scale * costs.velocityLimits().array() * (1 + 1e-9)).all()) << t;
  }
}

}  // namespace
}  // namespace dualpick::planning
