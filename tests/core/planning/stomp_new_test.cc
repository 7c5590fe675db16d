#include "dualpick/core/planning/stomp_new.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "core/planning/table1.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::planning {
namespace {

constexpr int kSeeds = 20;
constexpr double kMinClosureSuccessRate = 0.95;
constexpr double kLimitTol = 1e-9;         // rad
constexpr double kVelocityTol = 1e-6;      // relative
constexpr double kExactObstacleTol = 1e-12;  // the same terms summed in another order
constexpr double kSampleDt = 0.002;        // s, dense sampling of the executed trajectory
constexpr double kExecutedClosureSlack = 1.0;  // executed path == checked path: no extra slack

const kinematics::RobotModel& robot() {
  static const auto model = kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf);
  return model;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Checks the executed trajectory densely: limits, velocity limits and (with closure) the
// closure deviation; returns false with a message on failure.
void expectExecutable(const DualArmProblem& p, const PlanResult& r, const PlanningOptions& o) {
  DualArmCosts costs(p, o.costs);
  ASSERT_NO_THROW(r.trajectory.validate());
  ASSERT_EQ(r.trajectory.joint_names, p.joints);
  EXPECT_LT((r.trajectory.positions.front() - p.start).norm(), 1e-12);
  EXPECT_LT((r.trajectory.positions.back() - p.goal).norm(), 1e-12);
  Eigen::VectorXd q, qd, qdd;
  double max_t = 0.0, max_o = 0.0;
  for (double t = 0.0; t <= r.trajectory.duration(); t += kSampleDt) {
    r.trajectory.sample(t, q, qd, qdd);
    ASSERT_LE(qdd.cwiseAbs().maxCoeff(), o.acceleration_limit * (1.0 + kVelocityTol)) << "acceleration limit at t=" << t;
    ASSERT_TRUE(((q - costs.lower()).array() >= -kLimitTol).all()) << "below a limit at t=" << t;
    ASSERT_TRUE(((costs.upper() - q).array() >= -kLimitTol).all()) << "above a limit at t=" << t;
    ASSERT_TRUE((qd.array().abs() <= costs.velocityLimits().array() * (1.0 + kVelocityTol)).all())
        << "velocity limit exceeded at t=" << t;
    if (p.closure) {
      const auto d = closureDeviation(costs.closureReference(), costs.handRelativePose(q));
      max_t = std::max(max_t, d.t_dev);
      max_o = std::max(max_o, d.o_dev);
    }
  }
  if (p.closure) {
    EXPECT_LT(max_t, o.costs.closure_t_max * kExecutedClosureSlack);
    EXPECT_LT(max_o, o.costs.closure_o_max * kExecutedClosureSlack);
  }
}

TEST(StompNew, Table1WithoutClosureAlwaysValid) {
  const auto p = test::table1Problem(robot(), false);
  std::vector<double> times;
  int solved = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveStompNew(p, o, {});
    EXPECT_EQ(r.status, PlannerStatus::kSolved) << "seed " << seed << ": " << r.reason;
    if (!r.valid()) continue;
    ++solved;
    times.push_back(r.planning_time_s);
    // Smoothed and pruned: the ends and at most the optimised keyframes between.
    ASSERT_GE(r.keyframes.size(), 2u);
    ASSERT_LE(static_cast<int>(r.keyframes.size()), StompNewOptions{}.keyframes);
    expectExecutable(p, r, o);
  }
  EXPECT_EQ(solved, kSeeds);
  std::cout << "[ info ] table1 without closure: " << solved << "/" << kSeeds << " valid, median "
            << median(times) << " s\n";
}

TEST(StompNew, Table1WithClosureMostlyValidAndWithinTolerances) {
  const auto p = test::table1Problem(robot(), true);
  std::vector<double> times;
  std::vector<int> iterations;
  int solved = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveStompNew(p, o, {});
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << toString(r.status) << ": " << r.reason << "\n";
      continue;
    }
    ++solved;
    times.push_back(r.planning_time_s);
    iterations.push_back(r.iterations);
    EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
    EXPECT_LT(r.max_closure_rotation, o.costs.closure_o_max);
    expectExecutable(p, r, o);
  }
  EXPECT_GE(solved, static_cast<int>(kMinClosureSuccessRate * kSeeds));
  std::cout << "[ info ] table1 with closure: " << solved << "/" << kSeeds << " valid, median " << median(times)
            << " s\n";
}

TEST(StompNew, PaperSamplerWithoutProjectionStillReportsHonestly) {
  // Without our projection the plain sampler rarely meets a 5 mm closure quickly; whatever it
  // returns must be consistent: solved only with the deviations inside the tolerances.
  auto p = test::table1Problem(robot(), true);
  PlanningOptions o;
  o.seed = 7;
  StompNewOptions plain;
  plain.closure_projection = false;
  Termination t;
  t.max_iterations = 30;
  const PlanResult r = solveStompNew(p, o, plain, t);
  if (r.valid()) {
    EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
  } else {
    EXPECT_EQ(r.status, PlannerStatus::kIterationLimit);
    EXPECT_NE(r.reason.find("closure"), std::string::npos) << r.reason;
  }
}

TEST(StompNew, InvalidGoalOutsideLimits) {
  auto p = test::table1Problem(robot(), false);
  p.goal[3] = 10.0;
  const PlanResult r = solveStompNew(p, {}, {});
  EXPECT_EQ(r.status, PlannerStatus::kInvalidGoal);
  EXPECT_NE(r.reason.find("j_arm1_4"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("limits"), std::string::npos) << r.reason;
}

TEST(StompNew, InvalidProblemSizes) {
  auto p = test::table1Problem(robot(), false);
  p.fixed_q.resize(3);
  EXPECT_EQ(solveStompNew(p, {}, {}).status, PlannerStatus::kInvalidProblem);
  p = test::table1Problem(robot(), false);
  p.joints.push_back("no_such_joint");
  const PlanResult r = solveStompNew(p, {}, {});
  EXPECT_EQ(r.status, PlannerStatus::kInvalidProblem);
  EXPECT_NE(r.reason.find("no_such_joint"), std::string::npos);
  p = test::table1Problem(robot(), false);
  p.start.resize(5);
  EXPECT_EQ(solveStompNew(p, {}, {}).status, PlannerStatus::kInvalidStart);
}

TEST(StompNew, GoalBreakingTheClosureIsRejected) {
  auto p = test::table1Problem(robot(), true);
  p.goal[0] += 0.3;  // left hand moves, right does not: the relative pose changes
  const PlanResult r = solveStompNew(p, {}, {});
  EXPECT_EQ(r.status, PlannerStatus::kInvalidGoal);
  EXPECT_NE(r.reason.find("closure"), std::string::npos) << r.reason;
}


TEST(StompNew, StartViolatingOrientationConstraintIsRejected) {
  auto p = test::table1Problem(robot(), false);
  const Eigen::Matrix3d R = test::palmPose(p, p.start, "left_hand_palm").linear();
  // Palm normal must point along -x of its start direction: violated at the start.
  p.orientation.push_back({"left_hand_palm", Eigen::Vector3d::UnitX(), -R.col(0), 0.1});
  const PlanResult r = solveStompNew(p, {}, {});
  EXPECT_EQ(r.status, PlannerStatus::kInvalidStart);
  EXPECT_NE(r.reason.find("orientation"), std::string::npos) << r.reason;
}



TEST(StompNew, StartInsideObstacleIsRejected) {
  auto p = test::table1Problem(robot(), false);
  test::PalmSphere sphere(robot(), test::palmPose(p, p.start, "left_hand_palm").translation(), 0.05);
  p.obstacles = &sphere;
  const PlanResult r = solveStompNew(p, {}, {});
  EXPECT_EQ(r.status, PlannerStatus::kInvalidStart);
  EXPECT_NE(r.reason.find("obstacle"), std::string::npos) << r.reason;
}

// Table I's left-hand lift without closure, a 4 cm sphere where the straight path's palm passes
// halfway (owned by the fixture, which outlives the problem's pointer to it).
struct SphereOnTheStraightPath {
  DualArmProblem p = test::table1Problem(robot(), false);
  test::PalmSphere sphere{robot(), test::palmPose(p, 0.5 * (p.start + p.goal), "left_hand_palm").translation(), 0.04};
  SphereOnTheStraightPath() { p.obstacles = &sphere; }
};

TEST(StompNew, AvoidsASphereOnTheStraightPath) {
  SphereOnTheStraightPath fixture;
  auto& p = fixture.p;
  int solved = 0;
  constexpr int kObstacleSeeds = 10;
  for (int seed = 1; seed <= kObstacleSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveStompNew(p, o, {});
    if (r.valid()) ++solved;
    // A valid answer keeps the palm out of the sphere at every checked configuration.
    if (r.valid()) {
      DualArmCosts costs(p, o.costs);
      std::vector<TransitionCost> t;
      costs.trajectory(r.keyframes, o.dense_checks_per_transition, t, o.max_check_step);
      for (const auto& tc : t) EXPECT_LE(tc.obstacle, 1.0);
    }
  }
  EXPECT_GE(solved, kObstacleSeeds * 9 / 10);
}

// A valid path round the sphere given as the initial path: STOMP-New answers from it at its first
// evaluation; the straight line it would start from otherwise runs through the sphere.
TEST(StompNew, StartsFromTheProblemsInitialPath) {
  SphereOnTheStraightPath fixture;
  auto& p = fixture.p;
  PlanningOptions o;
  o.seed = 1;
  const PlanResult found = solveStompNew(p, o, {});
  ASSERT_TRUE(found.valid()) << found.reason;
  ASSERT_GT(found.iterations, 0) << "the straight line was already valid: no test";
  p.initial_path.assign(found.keyframes.begin() + 1, found.keyframes.end() - 1);
  const PlanResult r = solveStompNew(p, o, {});
  ASSERT_TRUE(r.valid()) << r.reason;
  EXPECT_EQ(r.iterations, 0) << r.reason;
  expectExecutable(p, r, o);
  p.initial_path.push_back(Eigen::VectorXd::Zero(3));
  EXPECT_EQ(solveStompNew(p, o, {}).status, PlannerStatus::kInvalidProblem);
}

double jointPathLength(const std::vector<Eigen::VectorXd>& k) {
  double length = 0.0;
  for (size_t i = 1; i < k.size(); ++i) length += (k[i] - k[i - 1]).norm();
  return length;
}

// The first valid rollout carries its noise; the smoothing sweeps shorten it, on every seed, and
// it stays valid and clear of the obstacle (the result's keyframes are checked again here).
TEST(StompNew, SmoothingShortensTheFoundTrajectory) {
  SphereOnTheStraightPath fixture;
  auto& p = fixture.p;
  StompNewOptions raw;
  raw.smoothing_passes = 0;
  int compared = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult a = solveStompNew(p, o, raw), b = solveStompNew(p, o, {});
    ASSERT_EQ(a.valid(), b.valid()) << "seed " << seed;  // the search is the same
    if (!a.valid()) continue;
    ++compared;
    DualArmCosts costs(p, o.costs);
    const PathCheck raw_check = checkPath(costs, a.keyframes, o), smooth_check = checkPath(costs, b.keyframes, o);
    EXPECT_TRUE(smooth_check.valid) << "seed " << seed;
    EXPECT_LT(jointPathLength(b.keyframes), jointPathLength(a.keyframes)) << "seed " << seed;
    // No nearer the sphere than the raw answer (the obstacle term counts distances below d_safe).
    double raw_obstacle = 0.0, smooth_obstacle = 0.0;
    for (const auto& t : raw_check.transitions) raw_obstacle += t.obstacle;
    for (const auto& t : smooth_check.transitions) smooth_obstacle += t.obstacle;
    EXPECT_LE(smooth_obstacle, raw_obstacle + kExactObstacleTol) << "seed " << seed;
    EXPECT_LE(b.trajectory.duration(), a.trajectory.duration()) << "seed " << seed;
    expectExecutable(p, b, o);
  }
  EXPECT_GE(compared, 8);
}

TEST(StompNew, TimeLimitGivesTimeout) {
  auto p = test::table1Problem(robot(), false);
  const double z0 = test::palmPose(p, p.start, "left_hand_palm").translation().z();
  const double z1 = test::palmPose(p, p.goal, "left_hand_palm").translation().z();
  test::PalmSlab slab(robot(), 0.5 * (z0 + z1), 0.25 * std::abs(z1 - z0));
  p.obstacles = &slab;
  PlanningOptions o;
  Termination t{0.2, 1 << 30, nullptr};
  const PlanResult r = solveStompNew(p, o, {}, t);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout) << r.reason;
  EXPECT_NE(r.reason.find("obstacle"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.keyframes.empty());

  t = Termination{1e9, 3, nullptr};
  EXPECT_EQ(solveStompNew(p, o, {}, t).status, PlannerStatus::kIterationLimit);
  std::atomic<bool> cancel{true};
  t = Termination{1e9, 1 << 30, &cancel};
  EXPECT_EQ(solveStompNew(p, o, {}, t).status, PlannerStatus::kCancelled);
}

TEST(StompNew, SameSeedSameResult) {
  auto p = test::table1Problem(robot(), true);
  PlanningOptions o;
  o.seed = 11;
  const PlanResult a = solveStompNew(p, o, {}), b = solveStompNew(p, o, {});
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (size_t i = 0; i < a.keyframes.size(); ++i) EXPECT_EQ(a.keyframes[i], b.keyframes[i]);
}

}  // namespace
}  // namespace dualpick::planning

namespace dualpick::planning {
namespace {

TEST(StompNew, ClosureAroundASphereOnTheStraightPath) {
  auto p = test::table1Problem(robot(), true);
  // On the path the initial (projected) trajectory takes, so the optimiser has to work.
  Eigen::VectorXd theta_mid = 0.5 * (p.start + p.goal);
  DualArmCosts(p).projectClosure(theta_mid, 20);
  const Eigen::Vector3d mid = test::palmPose(p, theta_mid, "left_hand_palm").translation();
  test::PalmSphere sphere(robot(), mid, 0.03);
  p.obstacles = &sphere;
  int solved = 0;
  constexpr int kObstacleSeeds = 10;
  std::vector<double> times;
  for (int seed = 1; seed <= kObstacleSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveStompNew(p, o, {});
    if (!r.valid()) continue;
    ++solved;
    times.push_back(r.planning_time_s);
    EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
    EXPECT_LT(r.max_closure_rotation, o.costs.closure_o_max);
  }
  EXPECT_GE(solved, kObstacleSeeds * 9 / 10);
  std::cout << "[ info ] table1 with closure around a sphere: " << solved << "/" << kObstacleSeeds << ", median "
            << median(times) << " s\n";
}

}  // namespace
}  // namespace dualpick::planning
