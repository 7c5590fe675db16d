#include "dualpick/core/planning/ompl_planners.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <iostream>

#include "core/planning/table1.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::planning {
namespace {

constexpr int kRrtSeeds = 10;
constexpr int kMinRrtSolved = 9;
constexpr int kProjectedSeeds = 5;
constexpr int kMinProjectedSolved = 4;
constexpr double kRrtTimeLimit = 5.0;        // s per run
constexpr double kProjectedTimeLimit = 3.0;  // s per run
constexpr double kEndpointTol = 1e-12;       // rad

const kinematics::RobotModel& robot() {
  static const auto model = kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf);
  return model;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Under the sanitizers the planners run several times slower: the same search gets its time.
// GCC says so with __SANITIZE_ADDRESS__, clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kTimeScale = 8.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kTimeScale = 8.0;
#else
constexpr double kTimeScale = 1.0;
#endif
#else
constexpr double kTimeScale = 1.0;
#endif

Termination limit(double seconds) {
  Termination t;
  t.time_limit_s = kTimeScale * seconds;
  return t;
}




// A valid answer: the common dense check passes, the keyframes and the timed trajectory run from
// the start to the goal.
void expectValidPath(const DualArmProblem& p, const PlanResult& r, const PlanningOptions& o) {
  ASSERT_GE(r.keyframes.size(), 2u);
  DualArmCosts costs(p, o.costs);
  const PathCheck check = checkPath(costs, r.keyframes, o);
  EXPECT_TRUE(check.valid) << describeViolations(check.violations);
  EXPECT_LT((r.keyframes.front() - p.start).norm(), kEndpointTol);
  EXPECT_LT((r.keyframes.back() - p.goal).norm(), kEndpointTol);
  ASSERT_NO_THROW(r.trajectory.validate());
  ASSERT_EQ(r.trajectory.joint_names, p.joints);
  EXPECT_LT((r.trajectory.positions.front() - p.start).norm(), kEndpointTol);
  EXPECT_LT((r.trajectory.positions.back() - p.goal).norm(), kEndpointTol);
}

TEST(OmplRrtConnect, Table1WithoutClosure) {
  const auto p = test::table1Problem(robot(), false);
  std::vector<double> times;
  int solved = 0;
  for (int seed = 1; seed <= kRrtSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveOmplRrtConnect(p, o, {}, limit(kRrtTimeLimit));
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << toString(r.status) << ": " << r.reason << "\n";
      continue;
    }
    ++solved;
    times.push_back(r.planning_time_s);
    expectValidPath(p, r, o);
  }
  EXPECT_GE(solved, kMinRrtSolved);
  std::cout << "[ info ] rrtconnect table1: " << solved << "/" << kRrtSeeds << " valid, median " << median(times)
            << " s\n";
}

TEST(OmplRrtConnect, AvoidsASphereOnTheStraightPath) {
  auto p = test::table1Problem(robot(), false);
  test::PalmSphere sphere(robot(), test::palmPose(p, 0.5 * (p.start + p.goal), "left_hand_palm").translation(), 0.04);
  p.obstacles = &sphere;
  PlanningOptions o;
  o.seed = 3;
  const PlanResult r = solveOmplRrtConnect(p, o, {}, limit(kRrtTimeLimit));
  ASSERT_TRUE(r.valid()) << toString(r.status) << ": " << r.reason;
  expectValidPath(p, r, o);
  EXPECT_GT(r.keyframes.size(), 2u);  // the straight motion is blocked
}

TEST(OmplProjected, Table1WithClosure) {
  const auto p = test::table1Problem(robot(), true);
  std::vector<double> times;
  int solved = 0;
  for (int seed = 1; seed <= kProjectedSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveOmplProjected(p, o, {}, limit(kProjectedTimeLimit));
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << toString(r.status) << ": " << r.reason << "\n";
      continue;
    }
    ++solved;
    times.push_back(r.planning_time_s);
    expectValidPath(p, r, o);
    EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
    EXPECT_LT(r.max_closure_rotation, o.costs.closure_o_max);
  }
  EXPECT_GE(solved, kMinProjectedSolved);
  std::cout << "[ info ] projected table1 with closure: " << solved << "/" << kProjectedSeeds << " valid, median "
            << median(times) << " s\n";
}

TEST(OmplProjected, ClosureAroundASphereOnTheStraightPath) {
  auto p = test::table1Problem(robot(), true);
  // On the manifold's straight-ahead path (what simplification returns without the sphere).
  Eigen::VectorXd theta_mid = 0.5 * (p.start + p.goal);
  DualArmCosts(p).projectClosure(theta_mid, 20);
  test::PalmSphere sphere(robot(), test::palmPose(p, theta_mid, "left_hand_palm").translation(), 0.03);
  p.obstacles = &sphere;
  std::vector<double> times;
  int solved = 0;
  for (int seed = 1; seed <= kProjectedSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveOmplProjected(p, o, {}, limit(kProjectedTimeLimit));
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << toString(r.status) << ": " << r.reason << "\n";
      continue;
    }
    ++solved;
    times.push_back(r.planning_time_s);
    expectValidPath(p, r, o);
    EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
    EXPECT_LT(r.max_closure_rotation, o.costs.closure_o_max);
  }
  EXPECT_GE(solved, kMinProjectedSolved);
  std::cout << "[ info ] projected table1 with closure around a sphere: " << solved << "/" << kProjectedSeeds
            << " valid, median " << median(times) << " s\n";
}

TEST(OmplPlanners, WrongClosureTypeIsInvalidProblem) {
  const PlanResult a = solveOmplRrtConnect(test::table1Problem(robot(), true), {}, {});
  EXPECT_EQ(a.status, PlannerStatus::kInvalidProblem);
  EXPECT_NE(a.reason.find("closure"), std::string::npos) << a.reason;
  const PlanResult b = solveOmplProjected(test::table1Problem(robot(), false), {}, {});
  EXPECT_EQ(b.status, PlannerStatus::kInvalidProblem);
  EXPECT_NE(b.reason.find("closure"), std::string::npos) << b.reason;
}

TEST(OmplPlanners, InvalidOptionsAndGoal) {
  OmplOptions bad;
  bad.manifold_delta = 0.0;
  const PlanResult r = solveOmplProjected(test::table1Problem(robot(), true), {}, bad);
  EXPECT_EQ(r.status, PlannerStatus::kInvalidProblem);
  EXPECT_NE(r.reason.find("manifold_delta"), std::string::npos) << r.reason;
  auto p = test::table1Problem(robot(), false);
  p.goal[3] = 10.0;
  EXPECT_EQ(solveOmplRrtConnect(p, {}, {}).status, PlannerStatus::kInvalidGoal);
}

TEST(OmplRrtConnect, SameSeedSameKeyframes) {
  auto p = test::table1Problem(robot(), false);
  test::PalmSphere sphere(robot(), test::palmPose(p, 0.5 * (p.start + p.goal), "left_hand_palm").translation(), 0.04);
  p.obstacles = &sphere;
  PlanningOptions o;
  o.seed = 11;
  const PlanResult a = solveOmplRrtConnect(p, o, {}, limit(kRrtTimeLimit));
  const PlanResult b = solveOmplRrtConnect(p, o, {}, limit(kRrtTimeLimit));
  ASSERT_TRUE(a.valid()) << a.reason;
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (size_t i = 0; i < a.keyframes.size(); ++i) EXPECT_EQ(a.keyframes[i], b.keyframes[i]) << "keyframe " << i;
  o.seed = 12;
  const PlanResult c = solveOmplRrtConnect(p, o, {}, limit(kRrtTimeLimit));
  ASSERT_TRUE(c.valid()) << c.reason;
  const bool same = c.keyframes.size() == a.keyframes.size() &&
                    std::equal(a.keyframes.begin(), a.keyframes.end(), c.keyframes.begin());
  EXPECT_FALSE(same) << "another seed gave the same path";
}

TEST(OmplBiEst, AvoidsASphereOnTheStraightPathFromMostSeeds) {
  auto p = test::table1Problem(robot(), false);
  test::PalmSphere sphere(robot(), test::palmPose(p, 0.5 * (p.start + p.goal), "left_hand_palm").translation(), 0.04);
  p.obstacles = &sphere;
  int solved = 0;
  for (int seed = 1; seed <= kRrtSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveOmplBiEst(p, o, {}, limit(kRrtTimeLimit));
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << r.reason << "\n";
      continue;
    }
    ++solved;
    expectValidPath(p, r, o);
    EXPECT_NE(r.reason.find("ompl_biest"), std::string::npos) << r.reason;
  }
  EXPECT_GE(solved, kMinRrtSolved);
}

TEST(OmplBiEst, SameSeedSameKeyframes) {
  auto p = test::table1Problem(robot(), false);
  test::PalmSphere sphere(robot(), test::palmPose(p, 0.5 * (p.start + p.goal), "left_hand_palm").translation(), 0.04);
  p.obstacles = &sphere;
  PlanningOptions o;
  o.seed = 11;
  const PlanResult a = solveOmplBiEst(p, o, {}, limit(kRrtTimeLimit));
  const PlanResult b = solveOmplBiEst(p, o, {}, limit(kRrtTimeLimit));
  ASSERT_TRUE(a.valid()) << a.reason;
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (size_t i = 0; i < a.keyframes.size(); ++i) EXPECT_EQ(a.keyframes[i], b.keyframes[i]) << "keyframe " << i;
}

TEST(OmplProjectedBiEst, Table1WithClosure) {
  const auto p = test::table1Problem(robot(), true);
  int solved = 0;
  for (int seed = 1; seed <= kProjectedSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveOmplProjectedBiEst(p, o, {}, limit(kProjectedTimeLimit));
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << r.reason << "\n";
      continue;
    }
    ++solved;
    expectValidPath(p, r, o);
    EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
    EXPECT_LT(r.max_closure_rotation, o.costs.closure_o_max);
  }
  EXPECT_GE(solved, kMinProjectedSolved);
  // The wrong kind of problem is refused as for RRTConnect.
  EXPECT_EQ(solveOmplProjectedBiEst(test::table1Problem(robot(), false), {}, {}).status, PlannerStatus::kInvalidProblem);
  EXPECT_EQ(solveOmplBiEst(p, {}, {}).status, PlannerStatus::kInvalidProblem);
}

TEST(OmplPlanners, BlockedProblemTimesOutOrIsCancelled) {
  auto p = test::table1Problem(robot(), false);
  const double z0 = test::palmPose(p, p.start, "left_hand_palm").translation().z();
  const double z1 = test::palmPose(p, p.goal, "left_hand_palm").translation().z();
  test::PalmSlab slab(robot(), 0.5 * (z0 + z1), 0.25 * std::abs(z1 - z0));
  p.obstacles = &slab;
  constexpr double kTinyLimit = 0.2;  // s, not scaled: the limit itself is what is tested
  const double overrun = 0.5 * kTimeScale;  // s to notice the limit and return
  Termination tiny;
  tiny.time_limit_s = kTinyLimit;
  PlanResult r = solveOmplRrtConnect(p, {}, {}, tiny);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout) << r.reason;
  EXPECT_NE(r.reason.find("no path"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.keyframes.empty());
  EXPECT_LT(r.planning_time_s, kTinyLimit + overrun);

  std::atomic<bool> cancel{true};
  Termination t{1e9, 1 << 30, &cancel};
  EXPECT_EQ(solveOmplRrtConnect(p, {}, {}, t).status, PlannerStatus::kCancelled);

  auto pc = test::table1Problem(robot(), true);
  pc.obstacles = &slab;
  r = solveOmplProjected(pc, {}, {}, tiny);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout) << r.reason;
  EXPECT_LT(r.planning_time_s, kTinyLimit + overrun);
}

}  // namespace
}  // namespace dualpick::planning
