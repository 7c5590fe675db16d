#include "dualpick/core/kinematics/reach.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/kinematics/inverse_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::kinematics {
namespace {

constexpr double kBoundTol = 1e-9;  // m: the bound must hold to rounding

class ReachTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new RobotModel(RobotModel::fromUrdfFile(test::kRobotUrdf)); }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  static RobotModel* model_;
};
RobotModel* ReachTest::model_ = nullptr;

TEST_F(ReachTest, NoConfigurationPutsAHandBeyondItsBound) {
  const auto arms = reachBounds(*model_, {kLeftHandLink, kRightHandLink});
  ASSERT_EQ(arms.size(), 2u);
  std::mt19937 rng(7);
  const Eigen::VectorXd lo = model_->lowerLimits(), hi = model_->upperLimits();
  double closest = 1e9;  // how near the bound the samples come
  for (int n = 0; n < 2000; ++n) {
    Eigen::VectorXd q(model_->dof());
    for (int k = 0; k < q.size(); ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    model_->applyMimic(q);
    for (const auto& arm : arms) {
      const Eigen::Vector3d tip = linkPose(*model_, q, model_->linkIndex(arm.tip_link)).translation();
      const double shortfall = reachShortfall(arm, tip);
      EXPECT_LE(shortfall, kBoundTol) << arm.tip_link << " sample " << n;
      closest = std::min(closest, -shortfall);
    }
  }
  // Not a vacuous bound: some configurations come within 15 cm of it.
  EXPECT_LT(closest, 0.15);
}

TEST_F(ReachTest, ShouldersTurnWithTheTorsoAndFarPointsFallShort) {
  const auto arms = reachBounds(*model_, {kLeftHandLink});
  ASSERT_EQ(arms[0].shoulders.size(), 181u);
  EXPECT_GT((arms[0].shoulders.front() - arms[0].shoulders.back()).norm(), 0.05);
  EXPECT_LT(reachShortfall(arms[0], arms[0].shoulders[90] + Eigen::Vector3d(0.2, 0, 0)), 0.0);
  EXPECT_NEAR(reachShortfall(arms[0], arms[0].shoulders[90] + Eigen::Vector3d(0, 0, 5.0)), 5.0 - arms[0].length, 1e-6);
  ReachBoundOptions fixed;
  fixed.torso_joint = "no_torso";  // the torso joint then counts as the arm's first
  const auto without = reachBounds(*model_, {kLeftHandLink}, fixed);
  EXPECT_EQ(without[0].shoulders.size(), 1u);
  EXPECT_GE(without[0].length, arms[0].length);
}

TEST_F(ReachTest, AnUnknownLinkIsNamed) {
  try {
    reachBounds(*model_, {"no_such_palm"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_palm"), std::string::npos);
  }
}

}  // namespace
}  // namespace dualpick::kinematics
