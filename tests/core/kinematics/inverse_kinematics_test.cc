#include "dualpick/core/kinematics/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "dualpick/core/geometry/transforms.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick_test_paths.h"

namespace dualpick::kinematics {
namespace {

constexpr unsigned kSeed = 20240611;
constexpr int kRandomPoses = 200;              // per arm
constexpr double kMinSuccessRate = 0.95;       // of random reachable poses from random seeds
constexpr double kLimitSlack = 1e-12;          // [rad] solutions must lie within the limits
constexpr double kFkCheckSlack = 1e-9;         // FK re-check of the reported tolerance
constexpr double kUnreachableDistance = 5.0;   // [m] beyond any reach of the arms

const std::vector<std::string> kLeftJoints = {"j_arm1_1", "j_arm1_2", "j_arm1_3", "j_arm1_4",
                                              "j_arm1_5", "j_arm1_6", "j_arm1_7"};
const std::vector<std::string> kRightJoints = {"j_arm2_1", "j_arm2_2", "j_arm2_3", "j_arm2_4",
                                               "j_arm2_5", "j_arm2_6", "j_arm2_7"};

class IkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::filesystem::exists(test::kRobotUrdf))
      model_ = new RobotModel(RobotModel::fromUrdfFile(test::kRobotUrdf));
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  void SetUp() override {
    if (!model_) GTEST_SKIP() << "robot URDF missing: " << test::kRobotUrdf;
  }
  const RobotModel& model() const { return *model_; }

  Eigen::VectorXd withArms(const std::vector<double>& left, const std::vector<double>& right) const {
    Eigen::VectorXd q = model().zeroConfiguration();
    for (size_t i = 0; i < 7; ++i) {
      q[model().joints()[model().jointIndex(kLeftJoints[i])].q_index] = left[i];
      q[model().joints()[model().jointIndex(kRightJoints[i])].q_index] = right[i];
    }
    return q;
  }
  // DESIGN.md table1 start.
  Eigen::VectorXd table1() const {
    return withArms({-0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485},
                    {0.0841, 0.6598, 0.0445, 1.7198, -0.5771, -0.6331, 1.1797});
  }
  // The simulation's home (SimOptions::home): arms below the table top.
  Eigen::VectorXd home() const {
    return withArms({0.35, -0.43, 1.29, -0.77, -1.68, -1.13, -0.04}, {-0.35, 0.43, -1.29, 0.77, 1.68, 1.13, 0.04});
  }
  Eigen::VectorXd randomArms(std::mt19937& rng) const {
    Eigen::VectorXd q = model().zeroConfiguration();
    for (const auto* names : {&kLeftJoints, &kRightJoints})
      for (const auto& n : *names) {
        const Joint& j = model().joints()[model().jointIndex(n)];
        q[j.q_index] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
      }
    return q;
  }
  Eigen::Isometry3d pose(const Eigen::VectorXd& q, const std::string& link) const {
    return linkPose(model(), q, model().linkIndex(link));
  }
  void expectWithinLimits(const Eigen::VectorXd& q) const {
    for (const int j : model().movableJoints()) {
      const Joint& joint = model().joints()[j];
      if (joint.type == JointType::kContinuous) continue;
      EXPECT_GE(q[joint.q_index], joint.lower - kLimitSlack) << joint.name;
      EXPECT_LE(q[joint.q_index], joint.upper + kLimitSlack) << joint.name;
    }
  }
  // Position / rotation error of `link` at q against `target`, by the library FK.
  std::pair<double, double> fkError(const Eigen::VectorXd& q, const std::string& link,
                                    const Eigen::Isometry3d& target) const {
    const Eigen::Isometry3d T = pose(q, link);
    return {(T.translation() - target.translation()).norm(), geometry::rotationDistance(T.linear(), target.linear())};
  }

  static RobotModel* model_;
};
RobotModel* IkTest::model_ = nullptr;

TEST_F(IkTest, DefaultArmJointsAreTheSevenArmJointsWithoutTorso) {
  EXPECT_EQ(defaultArmJoints(model(), kLeftHandLink), kLeftJoints);
  EXPECT_EQ(defaultArmJoints(model(), kRightHandLink), kRightJoints);
  EXPECT_TRUE(defaultArmJoints(model(), "no_such_link").empty());
}

TEST_F(IkTest, RandomReachablePosesFromRandomSeedsAreSolvedWithinLimitsAndTolerance) {
  const IkOptions options;
  for (const char* tip : {kLeftHandLink, kRightHandLink}) {
    std::mt19937 rng(kSeed);
    int solved = 0;
    for (int i = 0; i < kRandomPoses; ++i) {
      const Eigen::Isometry3d target = pose(randomArms(rng), tip);
      const Eigen::VectorXd seed = randomArms(rng);
      const IkResult r = solveArm(model(), tip, target, seed, options);
      ASSERT_NE(r.status, IkStatus::kInvalidInput) << r.reason;
      ASSERT_EQ(r.q.size(), model().dof());
      expectWithinLimits(r.q);
      if (!r.ok()) {
        EXPECT_FALSE(r.reason.empty());
        continue;
      }
      ++solved;
      const auto [ep, er] = fkError(r.q, tip, target);
      EXPECT_LE(ep, options.position_tolerance + kFkCheckSlack) << tip << " pose " << i;
      EXPECT_LE(er, options.rotation_tolerance + kFkCheckSlack) << tip << " pose " << i;
      EXPECT_NEAR(ep, r.position_error, kFkCheckSlack);
      // Joints not solved keep their seed values.
      for (int k = 0; k < model().dof(); ++k) {
        const std::string& name = model().joints()[model().movableJoints()[k]].name;
        const auto& own = std::string(tip) == kLeftHandLink ? kLeftJoints : kRightJoints;
        if (std::find(own.begin(), own.end(), name) == own.end()) {
          EXPECT_EQ(r.q[k], seed[k]) << name;
        }
      }
    }
    const double rate = static_cast<double>(solved) / kRandomPoses;
    EXPECT_GE(rate, kMinSuccessRate) << tip << ": " << solved << "/" << kRandomPoses;
  }
}

TEST_F(IkTest, SeedAtTheSolutionReturnsTheSeedInOneAttempt) {
  const Eigen::VectorXd q = table1();
  const IkResult r = solveArm(model(), kLeftHandLink, pose(q, kLeftHandLink), q);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(r.q.isApprox(q));
}

TEST_F(IkTest, BothArmsReachTable1HandPosesFromHome) {
  const Eigen::VectorXd start = table1();
  const Eigen::Isometry3d L = pose(start, kLeftHandLink), R = pose(start, kRightHandLink);
  const IkOptions options;
  const IkResult r = solveBothArms(model(), L, R, home(), options);
  ASSERT_TRUE(r.ok()) << r.reason;
  expectWithinLimits(r.q);
  for (const auto& [link, target] : {std::pair{kLeftHandLink, L}, std::pair{kRightHandLink, R}}) {
    const auto [ep, er] = fkError(r.q, link, target);
    EXPECT_LE(ep, options.position_tolerance + kFkCheckSlack) << link;
    EXPECT_LE(er, options.rotation_tolerance + kFkCheckSlack) << link;
  }
}

TEST_F(IkTest, RelativeSolveKeepsTheHandsRelativePose) {
  // The table1 hands lifted 0.30 m keeping their relative pose (the DESIGN.md goal), from table1.
  const Eigen::VectorXd start = table1();
  const Eigen::Isometry3d L = pose(start, kLeftHandLink), R = pose(start, kRightHandLink);
  const Eigen::Isometry3d T_left_right = L.inverse() * R;
  const IkOptions options;
  for (const LeftHandGoal goal : {LeftHandGoal::kFullPose, LeftHandGoal::kPositionOnly}) {
    Eigen::Isometry3d L_goal = L;
    L_goal.translation().z() += 0.30;
    const IkResult r = solveBothArmsRelative(model(), L_goal, T_left_right, start, options, goal);
    ASSERT_TRUE(r.ok()) << r.reason;
    expectWithinLimits(r.q);
    const Eigen::Isometry3d L_now = pose(r.q, kLeftHandLink), R_now = pose(r.q, kRightHandLink);
    const Eigen::Isometry3d rel = L_now.inverse() * R_now;
    EXPECT_LE((rel.translation() - T_left_right.translation()).norm(), options.position_tolerance + kFkCheckSlack);
    EXPECT_LE(geometry::rotationDistance(rel.linear(), T_left_right.linear()),
              options.rotation_tolerance + kFkCheckSlack);
    EXPECT_LE((L_now.translation() - L_goal.translation()).norm(), options.position_tolerance + kFkCheckSlack);
    if (goal == LeftHandGoal::kFullPose) {
      EXPECT_LE(geometry::rotationDistance(L_now.linear(), L_goal.linear()),
                options.rotation_tolerance + kFkCheckSlack);
    }
  }
}

TEST_F(IkTest, RelativeSolveOverManyRandomClosuresHasHighSuccessRate) {
  // Random reachable two-hand configurations: their hand poses define the goals.
  constexpr int kClosures = 50;
  constexpr double kMinClosureRate = 0.9;
  std::mt19937 rng(kSeed + 1);
  int solved = 0;
  for (int i = 0; i < kClosures; ++i) {
    const Eigen::VectorXd goal = randomArms(rng);
    const Eigen::Isometry3d L = pose(goal, kLeftHandLink), R = pose(goal, kRightHandLink);
    const IkResult r = solveBothArmsRelative(model(), L, L.inverse() * R, randomArms(rng));
    ASSERT_NE(r.status, IkStatus::kInvalidInput) << r.reason;
    if (!r.ok()) continue;
    ++solved;
    const auto [ep, er] = fkError(r.q, kRightHandLink, R);  // full left pose + relative => right pose
    // Left error plus relative error plus the left rotation error carried over the hands' distance.
    constexpr double kMaxHandDistance = 2.0;  // [m]
    const IkOptions o;
    EXPECT_LE(ep, 2 * o.position_tolerance + kMaxHandDistance * o.rotation_tolerance + kFkCheckSlack);
    EXPECT_LE(er, 2 * o.rotation_tolerance + kFkCheckSlack);
  }
  EXPECT_GE(static_cast<double>(solved) / kClosures, kMinClosureRate) << solved << "/" << kClosures;
}

TEST_F(IkTest, PostureWeightKeepsTheSolutionNearerTheSeed) {
  // The arm is redundant (7 joints, 6 constraints): with a null-space pull the solution from a
  // perturbed seed stays closer to that seed than without, over many seeds.
  constexpr int kTrials = 30;
  constexpr double kPerturbation = 0.3;  // [rad] per joint
  std::mt19937 rng(kSeed + 2);
  int closer = 0, compared = 0;
  for (int i = 0; i < kTrials; ++i) {
    const Eigen::VectorXd goal = randomArms(rng);
    Eigen::VectorXd seed = goal;
    for (const auto& n : kLeftJoints)
      seed[model().joints()[model().jointIndex(n)].q_index] +=
          std::uniform_real_distribution<double>(-kPerturbation, kPerturbation)(rng);
    IkOptions plain, pulled;
    pulled.posture_weight = 0.5;
    const auto target = pose(goal, kLeftHandLink);
    const IkResult a = solveArm(model(), kLeftHandLink, target, seed, plain);
    const IkResult b = solveArm(model(), kLeftHandLink, target, seed, pulled);
    if (!a.ok() || !b.ok() || a.attempts > 1 || b.attempts > 1) continue;
    ++compared;
    if ((b.q - seed).norm() <= (a.q - seed).norm() + 1e-9) ++closer;
  }
  ASSERT_GE(compared, kTrials / 2);
  EXPECT_GE(closer, compared * 2 / 3) << closer << "/" << compared;
}

TEST_F(IkTest, UnreachableTargetIsNoSolutionWithAReason) {
  Eigen::Isometry3d far = pose(home(), kLeftHandLink);
  far.translation() += Eigen::Vector3d(kUnreachableDistance, 0, 0);
  IkOptions options;
  options.restarts = 3;
  const IkResult r = solveArm(model(), kLeftHandLink, far, home(), options);
  EXPECT_EQ(r.status, IkStatus::kNoSolution);
  EXPECT_NE(r.reason.find("no configuration"), std::string::npos) << r.reason;
  EXPECT_EQ(r.attempts, options.restarts + 1);
  EXPECT_GT(r.position_error, 1.0);
  ASSERT_EQ(r.q.size(), model().dof());
  expectWithinLimits(r.q);
}

TEST_F(IkTest, BadInputIsInvalidInputNamingIt) {
  const Eigen::Isometry3d T = pose(home(), kLeftHandLink);
  {
    const IkResult r = solveArm(model(), kLeftHandLink, T, Eigen::VectorXd::Zero(3));
    EXPECT_EQ(r.status, IkStatus::kInvalidInput);
    EXPECT_NE(r.reason.find("q_seed"), std::string::npos) << r.reason;
    EXPECT_EQ(r.q.size(), 0);
  }
  {
    const IkResult r = solveArm(model(), "no_such_link", T, home());
    EXPECT_EQ(r.status, IkStatus::kInvalidInput);
    EXPECT_NE(r.reason.find("no_such_link"), std::string::npos) << r.reason;
  }
  {
    Eigen::Isometry3d bad = T;
    bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
    const IkResult r = solveArm(model(), kLeftHandLink, bad, home());
    EXPECT_EQ(r.status, IkStatus::kInvalidInput);
    EXPECT_NE(r.reason.find("T_root_target"), std::string::npos) << r.reason;
    const IkResult b = solveBothArms(model(), T, bad, home());
    EXPECT_EQ(b.status, IkStatus::kInvalidInput);
    EXPECT_NE(b.reason.find("T_root_right"), std::string::npos) << b.reason;
  }
  {
    Eigen::VectorXd seed = home();
    seed[0] = std::numeric_limits<double>::infinity();
    const IkResult r = solveArm(model(), kLeftHandLink, T, seed);
    EXPECT_EQ(r.status, IkStatus::kInvalidInput);
    EXPECT_NE(r.reason.find("q_seed[0]"), std::string::npos) << r.reason;
  }
  {
    const IkResult r = solveArm(model(), kLeftHandLink, {"j_arm2_1"}, T, home());
    EXPECT_EQ(r.status, IkStatus::kInvalidInput);
    EXPECT_NE(r.reason.find("j_arm2_1"), std::string::npos) << r.reason;
    const IkResult u = solveArm(model(), kLeftHandLink, {"j_nope"}, T, home());
    EXPECT_NE(u.reason.find("j_nope"), std::string::npos) << u.reason;
  }
  {
    IkOptions o;
    o.max_iterations = 0;
    const IkResult r = solveArm(model(), kLeftHandLink, T, home(), o);
    EXPECT_EQ(r.status, IkStatus::kInvalidInput);
    EXPECT_NE(r.reason.find("max_iterations"), std::string::npos) << r.reason;
    IkOptions m;
    m.limit_margin = 10.0;
    const IkResult s = solveArm(model(), kLeftHandLink, T, home(), m);
    EXPECT_EQ(s.status, IkStatus::kInvalidInput);
    EXPECT_NE(s.reason.find("limit_margin"), std::string::npos) << s.reason;
  }
}

TEST_F(IkTest, LimitMarginKeepsSolutionsInside) {
  constexpr double kMargin = 0.05;
  IkOptions o;
  o.limit_margin = kMargin;
  std::mt19937 rng(kSeed + 3);
  int solved = 0;
  for (int i = 0; i < 20; ++i) {
    const IkResult r = solveArm(model(), kRightHandLink, pose(randomArms(rng), kRightHandLink), randomArms(rng), o);
    if (!r.ok()) continue;
    ++solved;
    for (const auto& n : kRightJoints) {
      const Joint& j = model().joints()[model().jointIndex(n)];
      EXPECT_GE(r.q[j.q_index], j.lower + kMargin - kLimitSlack) << n;
      EXPECT_LE(r.q[j.q_index], j.upper - kMargin + kLimitSlack) << n;
    }
  }
  EXPECT_GT(solved, 0);
}

TEST_F(IkTest, SameSeedGivesTheSameResult) {
  std::mt19937 rng(kSeed + 4);
  const Eigen::Isometry3d T = pose(randomArms(rng), kLeftHandLink);
  const Eigen::VectorXd seed = randomArms(rng);
  const IkResult a = solveArm(model(), kLeftHandLink, T, seed), b = solveArm(model(), kLeftHandLink, T, seed);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace dualpick::kinematics
