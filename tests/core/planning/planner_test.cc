#include "dualpick/core/planning/planner.h"

#include <gtest/gtest.h>

#include "core/planning/table1.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::planning {
namespace {

constexpr double kExactTol = 1e-12;
constexpr double kRoundingTol = 1e-6;  // relative, on timed peaks (the cubic pieces' rounding)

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
    ASSERT_LE(qdd.cwiseAbs().maxCoeff(), o.acceleration_limit * (1 + kRoundingTol)) << t;
    ASSERT_TRUE((qd.array().abs() <= o.velocity_scale * costs.velocityLimits().array() * (1 + kRoundingTol)).all()) << t;
  }
}

TEST(Planner, ContinuousTimingStopsOnlyWhereTheBlendFailsTheCheck) {
  // A detour start -> up -> goal: the continuous timing cuts the corner at the top.
  const auto p = test::table1Problem(robot(), false);
  auto k = straightKeyframes(p, 3);
  k[1][1] += 0.4;
  PlanningOptions o;
  DualArmCosts free_costs(p);
  const PathCheck free_check = checkPath(free_costs, k, o);
  ASSERT_TRUE(free_check.valid);
  const TimedPath passing = timeCheckedPath(free_costs, p.joints, k, free_check, o);
  EXPECT_TRUE(passing.check.valid);
  EXPECT_EQ(passing.stops, 0);
  EXPECT_FALSE(passing.rest_to_rest);

  // A ball where the cut corner puts the palm, smaller than its distance from the keyframes'
  // segments: the segments stay valid, the blend does not, so the arms stop at the top.
  std::vector<BlendInterval> blends;
  blendedTiming(p.joints, k, {true, false, true}, free_costs.velocityLimits() * o.velocity_scale, o.acceleration_limit,
                {}, &blends);
  const Eigen::VectorXd cut = passing.trajectory.positionAt(0.5 * (blends[1].begin + blends[1].end));
  const Eigen::Vector3d centre = test::palmPose(p, cut).translation();
  double clearance = 1e9;
  for (size_t i = 1; i < k.size(); ++i)
    for (int s = 0; s <= 200; ++s)
      clearance = std::min(clearance, (test::palmPose(p, k[i - 1] + (k[i] - k[i - 1]) * (s / 200.0)).translation() - centre).norm());
  ASSERT_GT(clearance, 0.005);
  test::PalmSphere ball(robot(), centre, 0.5 * clearance);
  auto pb = p;
  pb.obstacles = &ball;
  DualArmCosts costs(pb);
  const PathCheck check = checkPath(costs, k, o);
  ASSERT_TRUE(check.valid);
  const TimedPath stopping = timeCheckedPath(costs, p.joints, k, check, o);
  EXPECT_TRUE(stopping.check.valid);
  EXPECT_EQ(stopping.stops, 1);
  EXPECT_FALSE(stopping.rest_to_rest);
  EXPECT_GT(stopping.trajectory.duration(), passing.trajectory.duration());
  // Still faster than resting rest to rest at every keyframe: no slowing inside a segment.
  PlanningOptions rest = o;
  rest.timing = Timing::kRestToRest;
  EXPECT_LT(stopping.trajectory.duration(), timePlan(p.joints, k, costs.velocityLimits(), rest).duration());
}

TEST(Planner, PlannedTrajectoriesAreContinuousByDefault) {
  const auto p = test::table1Problem(robot(), false);
  DualArmCosts costs(p);
  PlanResult r;
  auto k = straightKeyframes(p, 3);
  k[1][1] += 0.4;
  const PlanningOptions o;
  ASSERT_EQ(o.timing, Timing::kContinuous);
  finishPlan(r, p, costs, o, k, checkPath(costs, k, o), PlannerStatus::kSolved, "");
  ASSERT_TRUE(r.valid());
  EXPECT_EQ(r.trajectory_stops, 0);
  PlanResult rest;
  PlanningOptions ro = o;
  ro.timing = Timing::kRestToRest;
  finishPlan(rest, p, costs, ro, k, checkPath(costs, k, ro), PlannerStatus::kSolved, "");
  EXPECT_EQ(rest.trajectory_stops, 1);
  EXPECT_LT(r.trajectory.duration(), 0.7 * rest.trajectory.duration());
}

}  // namespace
}  // namespace dualpick::planning
