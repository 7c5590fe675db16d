#include "dualpick/core/planning/stomp.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <iostream>

#include "core/planning/table1.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::planning {
namespace {

constexpr int kSeeds = 10;
constexpr int kMinSolved = 9;                 // of kSeeds, table1 without closure
constexpr double kEndpointTol = 1e-12;        // rad, trajectory ends vs start / goal
constexpr int kSmallInterior = 7;             // free keyframes of the matrix tests
constexpr double kMatrixTol = 1e-12;          // exact identities (R = A^T A, column maxima)
constexpr int kNoiseSamples = 40000;          // draws of the covariance test (each kNoiseJoints columns)
constexpr int kNoiseJoints = 4;
constexpr double kCovarianceTol = 0.02;       // |empirical - expected|, relative to the largest variance
constexpr double kNoiseStddev = 0.3;          // rad, of the covariance test
constexpr unsigned kClosureSeed = 3;          // solves table1 with closure in about 1300 iterations
constexpr int kClosureIterations = 5000;

const kinematics::RobotModel& robot() {
  static const auto model = kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf);
  return model;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// A sphere on the palm's straight path, so that the optimiser has to work (table1 alone is
// solved by the initial linear interpolation).
constexpr double kSphereRadius = 0.12;  // m; the palm starts and ends 0.15 m from its middle

// Every valid answer: ends at start and goal, passes the common dense check.
void expectConsistent(const DualArmProblem& p, const PlanningOptions& o, const PlanResult& r, int seed) {
  ASSERT_EQ(static_cast<int>(r.keyframes.size()), StompOptions{}.keyframes);
  EXPECT_LT((r.keyframes.front() - p.start).norm(), kEndpointTol);
  EXPECT_LT((r.keyframes.back() - p.goal).norm(), kEndpointTol);
  ASSERT_NO_THROW(r.trajectory.validate());
  EXPECT_LT((r.trajectory.positions.front() - p.start).norm(), kEndpointTol);
  EXPECT_LT((r.trajectory.positions.back() - p.goal).norm(), kEndpointTol);
  DualArmCosts costs(p, o.costs);
  const PathCheck check = checkPath(costs, r.keyframes, o);
  EXPECT_TRUE(check.valid) << "seed " << seed << ": " << describeViolations(check.violations);
}

TEST(Stomp, Table1WithoutClosureSolvedForMostSeeds) {
  const auto p = test::table1Problem(robot(), false);
  std::vector<double> times;
  int solved = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveStomp(p, o, {});
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << toString(r.status) << ": " << r.reason << "\n";
      continue;
    }
    ++solved;
    times.push_back(r.planning_time_s);
    expectConsistent(p, o, r, seed);
  }
  EXPECT_GE(solved, kMinSolved);
  std::cout << "[ info ] stomp, table1 without closure: " << solved << "/" << kSeeds << " valid, median "
            << median(times) << " s\n";
}

TEST(Stomp, Table1AroundASphereOnTheStraightPath) {
  auto p = test::table1Problem(robot(), false);
  test::PalmSphere sphere(robot(), test::palmPose(p, 0.5 * (p.start + p.goal)).translation(), kSphereRadius);
  p.obstacles = &sphere;
  std::vector<double> times;
  std::vector<int> iterations;
  int solved = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    PlanningOptions o;
    o.seed = static_cast<unsigned>(seed);
    const PlanResult r = solveStomp(p, o, {});
    if (!r.valid()) {
      std::cout << "[ info ] seed " << seed << " failed (allowed below the rate): " << toString(r.status) << ": " << r.reason << "\n";
      continue;
    }
    ++solved;
    times.push_back(r.planning_time_s);
    iterations.push_back(r.iterations);
    EXPECT_GE(r.iterations, 1) << "the straight path goes through the sphere";
    expectConsistent(p, o, r, seed);
  }
  EXPECT_GE(solved, kMinSolved);
  std::vector<double> its(iterations.begin(), iterations.end());
  std::cout << "[ info ] stomp, table1 around a sphere: " << solved << "/" << kSeeds << " valid, median "
            << median(times) << " s, median " << median(its) << " iterations\n";
}

TEST(Stomp, ControlMatrixIsSumOfSquaredAccelerations) {
  const Eigen::MatrixXd A = stompDifferenceMatrix(kSmallInterior);
  const Eigen::MatrixXd R = stompControlMatrix(kSmallInterior);
  ASSERT_EQ(A.rows(), kSmallInterior + 2);
  ASSERT_EQ(R.rows(), kSmallInterior);
  EXPECT_LT((R - A.transpose() * A).cwiseAbs().maxCoeff(), kMatrixTol);
  // Interior rows: the 1 -4 6 -4 1 stencil.
  EXPECT_DOUBLE_EQ(R(3, 3), 6.0);
  EXPECT_DOUBLE_EQ(R(3, 2), -4.0);
  EXPECT_DOUBLE_EQ(R(3, 1), 1.0);
  EXPECT_DOUBLE_EQ(R(3, 0), 0.0);
  // A straight line at rest between fixed ends: only the start and stop accelerate.
  Eigen::VectorXd line(kSmallInterior);
  for (int i = 0; i < kSmallInterior; ++i) line[i] = i + 1.0;  // keyframes 0 .. n+1 at values 0 .. n+1
  Eigen::VectorXd b = Eigen::VectorXd::Zero(kSmallInterior + 2);
  b[kSmallInterior] = kSmallInterior + 1.0;       // goal in the acceleration at the last free keyframe
  b[kSmallInterior + 1] = -(kSmallInterior + 1.0);  // and at the goal (rest beyond it)
  const Eigen::VectorXd acc = A * line + b;
  EXPECT_NEAR(acc[0], 1.0, kMatrixTol);
  EXPECT_NEAR(acc[kSmallInterior + 1], -1.0, kMatrixTol);
  EXPECT_LT(acc.segment(1, kSmallInterior).cwiseAbs().maxCoeff(), kMatrixTol);
}

TEST(Stomp, SmoothingMatrixColumnsAndDefiniteness) {
  const Eigen::MatrixXd M = stompSmoothingMatrix(kSmallInterior);
  const Eigen::MatrixXd Rinv = stompControlMatrix(kSmallInterior).inverse();
  for (int j = 0; j < kSmallInterior; ++j) {
    EXPECT_NEAR(M.col(j).maxCoeff(), 1.0 / kSmallInterior, kMatrixTol) << "column " << j;
    // Each column a positive multiple of R^-1's.
    const double scale = M(j, j) / Rinv(j, j);
    EXPECT_GT(scale, 0.0);
    EXPECT_LT((M.col(j) - scale * Rinv.col(j)).cwiseAbs().maxCoeff(), kMatrixTol) << "column " << j;
  }
  // M = R^-1 D with D positive diagonal: persymmetric like R^-1, and M D^-1 is symmetric positive
  // definite, so M's eigenvalues are real and positive. M itself is not symmetric (the column
  // maxima differ: keyframes near the fixed ends move less), so definiteness is of M D^-1.
  EXPECT_LT((M - M.reverse()).cwiseAbs().maxCoeff(), kMatrixTol);
  Eigen::VectorXd d(kSmallInterior);
  for (int j = 0; j < kSmallInterior; ++j) d[j] = M(j, j) / Rinv(j, j);
  const Eigen::MatrixXd MDinv = M * d.cwiseInverse().asDiagonal();
  EXPECT_LT((MDinv - MDinv.transpose()).cwiseAbs().maxCoeff(), kMatrixTol);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> sym(0.5 * (MDinv + MDinv.transpose()));
  EXPECT_GT(sym.eigenvalues().minCoeff(), 0.0);
  const Eigen::EigenSolver<Eigen::MatrixXd> general(M);
  EXPECT_LT(general.eigenvalues().imag().cwiseAbs().maxCoeff(), kMatrixTol);
  EXPECT_GT(general.eigenvalues().real().minCoeff(), 0.0);
  // Smoothing: a unit spike in the update becomes a bump no higher than 1 / n.
  Eigen::VectorXd spike = Eigen::VectorXd::Zero(kSmallInterior);
  spike[kSmallInterior / 2] = 1.0;
  EXPECT_NEAR((M * spike).maxCoeff(), 1.0 / kSmallInterior, kMatrixTol);
  EXPECT_GT((M * spike).minCoeff(), 0.0);
}

TEST(Stomp, NoiseCovarianceIsScaledInverseControlMatrix) {
  const Eigen::MatrixXd L = stompNoiseFactor(kSmallInterior);
  const Eigen::MatrixXd Rinv = stompControlMatrix(kSmallInterior).inverse();
  const Eigen::MatrixXd expected = kNoiseStddev * kNoiseStddev * Rinv / Rinv.diagonal().maxCoeff();
  std::mt19937 rng(3);
  Eigen::MatrixXd eps(kSmallInterior, kNoiseJoints);
  Eigen::MatrixXd sum_outer = Eigen::MatrixXd::Zero(kSmallInterior, kSmallInterior);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(kSmallInterior);
  for (int s = 0; s < kNoiseSamples; ++s) {
    sampleStompNoise(L, kNoiseStddev, rng, eps);
    sum += eps.rowwise().sum();
    sum_outer += eps * eps.transpose();
  }
  const double count = static_cast<double>(kNoiseSamples) * kNoiseJoints;
  const Eigen::VectorXd mean = sum / count;
  const Eigen::MatrixXd cov = sum_outer / count - mean * mean.transpose();
  const double largest = expected.diagonal().maxCoeff();
  EXPECT_NEAR(largest, kNoiseStddev * kNoiseStddev, kMatrixTol);
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), kCovarianceTol * kNoiseStddev);
  EXPECT_LT((cov - expected).cwiseAbs().maxCoeff(), kCovarianceTol * largest) << "empirical\n"
                                                                              << cov << "\nexpected\n"
                                                                              << expected;
  // The largest standard deviation is the requested one.
  EXPECT_NEAR(std::sqrt(cov.diagonal().maxCoeff()), kNoiseStddev, kCovarianceTol * kNoiseStddev);
}

TEST(Stomp, SameSeedSameResult) {
  auto p = test::table1Problem(robot(), false);
  test::PalmSphere sphere(robot(), test::palmPose(p, 0.5 * (p.start + p.goal)).translation(), kSphereRadius);
  p.obstacles = &sphere;
  PlanningOptions o;
  o.seed = 11;
  const PlanResult a = solveStomp(p, o, {}), b = solveStomp(p, o, {});
  EXPECT_GE(a.iterations, 1);
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (size_t i = 0; i < a.keyframes.size(); ++i) EXPECT_EQ(a.keyframes[i], b.keyframes[i]);
  // The sampler alone, too.
  std::mt19937 r1(5), r2(5);
  const Eigen::MatrixXd L = stompNoiseFactor(kSmallInterior);
  Eigen::MatrixXd e1(kSmallInterior, 2), e2(kSmallInterior, 2);
  sampleStompNoise(L, 0.1, r1, e1);
  sampleStompNoise(L, 0.1, r2, e2);
  EXPECT_EQ(e1, e2);
}

TEST(Stomp, WithClosureReportsHonestly) {
  // No closure handling besides the cost term: whatever comes back is consistent with the dense
  // check (solved only inside the tolerances, else the reason names the closure).
  const auto p = test::table1Problem(robot(), true);
  PlanningOptions o;
  o.seed = 7;
  Termination t;
  t.max_iterations = 20;
  const PlanResult r = solveStomp(p, o, {}, t);
  if (r.valid()) {
    EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
    EXPECT_LT(r.max_closure_rotation, o.costs.closure_o_max);
  } else {
    EXPECT_EQ(r.status, PlannerStatus::kIterationLimit) << r.reason;
    EXPECT_NE(r.reason.find("closure"), std::string::npos) << r.reason;
    EXPECT_FALSE(r.keyframes.empty());
  }
  std::cout << "[ info ] stomp, table1 with closure, 20 iterations: " << toString(r.status) << ", max t_dev "
            << r.max_closure_translation << " m\n";
}

TEST(Stomp, Table1WithClosureSlowlySolvedForOneSeed) {
  // The cost term alone does get the closure inside 5 mm on table1, after some thousand
  // iterations (STOMP-New's projection: a few); bounded by iterations, so the result does not
  // depend on the machine's speed.
  const auto p = test::table1Problem(robot(), true);
  PlanningOptions o;
  o.seed = kClosureSeed;
  const Termination t{1e9, kClosureIterations, nullptr};
  const PlanResult r = solveStomp(p, o, {}, t);
  ASSERT_EQ(r.status, PlannerStatus::kSolved) << r.reason;
  EXPECT_GT(r.iterations, kClosureIterations / 10);
  EXPECT_LT(r.max_closure_translation, o.costs.closure_t_max);
  EXPECT_LT(r.max_closure_rotation, o.costs.closure_o_max);
  expectConsistent(p, o, r, kClosureSeed);
  std::cout << "[ info ] stomp, table1 with closure, seed " << kClosureSeed << ": " << r.iterations << " iterations, "
            << r.planning_time_s << " s\n";
}

TEST(Stomp, InvalidOptionsNameTheField) {
  const auto p = test::table1Problem(robot(), false);
  struct Case {
    const char* field;
    void (*spoil)(StompOptions&);
  };
  const Case cases[] = {
      {"keyframes", [](StompOptions& s) { s.keyframes = 2; }},
      {"rollouts", [](StompOptions& s) { s.rollouts = 0; }},
      {"reused_rollouts", [](StompOptions& s) { s.reused_rollouts = -1; }},
      {"noise_stddev", [](StompOptions& s) { s.noise_stddev = 0.0; }},
      {"noise_decay", [](StompOptions& s) { s.noise_decay = 1.5; }},
      {"min_noise_stddev", [](StompOptions& s) { s.min_noise_stddev = -1.0; }},
      {"sensitivity", [](StompOptions& s) { s.sensitivity = 0.0; }},
      {"control_cost_weight", [](StompOptions& s) { s.control_cost_weight = -1.0; }},
  };
  for (const auto& c : cases) {
    StompOptions s;
    c.spoil(s);
    const PlanResult r = solveStomp(p, {}, s);
    EXPECT_EQ(r.status, PlannerStatus::kInvalidProblem) << c.field;
    EXPECT_NE(r.reason.find(c.field), std::string::npos) << c.field << ": " << r.reason;
  }
  // The common options go through the same front.
  PlanningOptions o;
  o.velocity_scale = 0.0;
  const PlanResult r = solveStomp(p, o, {});
  EXPECT_EQ(r.status, PlannerStatus::kInvalidProblem);
  EXPECT_NE(r.reason.find("velocity_scale"), std::string::npos) << r.reason;
}

TEST(Stomp, TerminationByIterationsAndCancel) {
  // With closure the plain sampler does not finish in 2 iterations; cancel stops at once.
  const auto p = test::table1Problem(robot(), true);
  PlanningOptions o;
  Termination t{1e9, 2, nullptr};
  const PlanResult r = solveStomp(p, o, {}, t);
  if (!r.valid()) {
    EXPECT_EQ(r.status, PlannerStatus::kIterationLimit) << r.reason;
    EXPECT_EQ(r.iterations, 2);
  }
  std::atomic<bool> cancel{true};
  t = Termination{1e9, 1 << 30, &cancel};
  const PlanResult c = solveStomp(p, o, {}, t);
  EXPECT_EQ(c.status, PlannerStatus::kCancelled) << c.reason;
  EXPECT_EQ(c.keyframes.size(), static_cast<size_t>(StompOptions{}.keyframes));
  t = Termination{0.0, 1 << 30, nullptr};
  EXPECT_EQ(solveStomp(p, o, {}, t).status, PlannerStatus::kTimeout);
}

}  // namespace
}  // namespace dualpick::planning
