// The IK stage of the pick loop (pick_pipeline.h): grasp targets, the turn about a bar and the
// collision-free configurations it finds for a two-handed drill at the edge of the reach.
#include "dualpick/core/pipeline/pick_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/sim/sim_options.h"
#include "dualpick_test_paths.h"

namespace dualpick::pipeline {
namespace {

constexpr double kPoseTolerance = 1e-9;      // m / rad, exact geometry
constexpr double kReachedPosition = 1.5e-3;  // m: the IK's 1 mm with rounding
constexpr double kReachedRotation = 6e-3;    // rad: the IK's 5 mrad
constexpr int kSeeds = 6;
constexpr double kApproachOffLine = 0.02;    // m: the palm's distance from the approach's line
constexpr std::array<double, 2> kTransferError = {0.04, 0.3};  // m, rad: largest per component
constexpr int kPerturbations = 3;
constexpr double kSteepestLiftTurn = 0.35;  // rad: the largest turn among the lift's ways up
constexpr double kHandSpan = 0.4;           // m: at most between the palms; a turn's error moves the other palm by this lever
// m: the palms' relative position after the lift, each palm reached to the IK's tolerances.
constexpr double kClosureKept = 2 * kReachedPosition + kHandSpan * kReachedRotation;
constexpr unsigned kPerturbationSeed = 11;

Eigen::Isometry3d somePose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -0.5, 1.0).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.8, -0.1, -0.05);
  return T;
}

TEST(TurnedAboutBar, KeepsTheBarAxisAndTurnsAboutIt) {
  const Eigen::Isometry3d grasp = somePose();
  Eigen::Isometry3d pregrasp = grasp;
  pregrasp.translation() -= 0.1 * grasp.linear().col(0);
  const Eigen::Vector3d axis_point(0.03, 0.0, 0.09);
  const double angle = 0.3;
  const Eigen::Isometry3d g = turnedAboutBar(grasp, grasp, axis_point, angle);
  const Eigen::Isometry3d p = turnedAboutBar(pregrasp, grasp, axis_point, angle);
  // The bar's axis stays where it was, in the world and in the hand.
  EXPECT_LT((g * axis_point - grasp * axis_point).norm(), kPoseTolerance);
  EXPECT_LT((g.linear().col(1) - grasp.linear().col(1)).norm(), kPoseTolerance);
  // The hand turned by the angle about it, and the pre-grasp with it (same offset in the hand).
  EXPECT_NEAR(Eigen::AngleAxisd(grasp.linear().transpose() * g.linear()).angle(), angle, kPoseTolerance);
  EXPECT_LT(((g.inverse() * p).matrix() - (grasp.inverse() * pregrasp).matrix()).norm(), kPoseTolerance);
  // No turn, no change.
  EXPECT_LT((turnedAboutBar(pregrasp, grasp, axis_point, 0.0).matrix() - pregrasp.matrix()).norm(), kPoseTolerance);
}

TEST(ForCategory, TakesEachHandsBarRefinementFromTheCategory) {
  for (const objects::Category& c : objects::categories()) {
    const shape::RegistrationOptions o = forCategory({}, c.name);
    EXPECT_EQ(o.wide_bar_search, c.bar_wide_search) << c.name;
    EXPECT_EQ(o.bar_radius, c.bar_radius) << c.name;
    EXPECT_EQ(o.bar_end_anchor, c.bar_end_anchor) << c.name;
  }
  EXPECT_THROW(forCategory({}, "teapot"), std::invalid_argument);
}

TEST(GraspTargets, PressedMovesEachGraspAlongItsApproachAndKeepsTheBarAxis) {
  GraspTargets t;
  const Eigen::Isometry3d grasp = somePose();
  t.poses = {grasp, grasp, grasp, grasp};
  t.bar_axis_point = {Eigen::Vector3d(-0.005, 0.0, 0.035), Eigen::Vector3d(0.03, 0.0, 0.125)};
  const std::array<double, 2> press = {0.004, 0.01};
  const GraspTargets p = pressed(t, press);
  // The HERI (left) on along its fingers (z), the SVH (right) along its palm normal (x).
  EXPECT_LT((p.poses.left_grasp.translation() - grasp.translation() - press[0] * grasp.linear().col(2)).norm(), kPoseTolerance);
  EXPECT_LT((p.poses.right_grasp.translation() - grasp.translation() - press[1] * grasp.linear().col(0)).norm(), kPoseTolerance);
  EXPECT_LT((p.poses.left_grasp.linear() - grasp.linear()).norm(), kPoseTolerance);
  // The pre-grasps stay; the bars' axes stay where they were in the world.
  EXPECT_LT((p.poses.left_pregrasp.matrix() - grasp.matrix()).norm(), kPoseTolerance);
  EXPECT_LT((p.poses.right_pregrasp.matrix() - grasp.matrix()).norm(), kPoseTolerance);
  EXPECT_LT((p.poses.left_grasp * p.bar_axis_point[0] - grasp * t.bar_axis_point[0]).norm(), kPoseTolerance);
  EXPECT_LT((p.poses.right_grasp * p.bar_axis_point[1] - grasp * t.bar_axis_point[1]).norm(), kPoseTolerance);
}

TEST(GraspTargets, BarAxesLieBehindThePalmContactsByTheFittedOrNominalRadius) {
  shape::RegistrationResult reg;
  reg.status = shape::RegistrationStatus::kConverged;
  reg.grasp_base.left_grasp = somePose();
  reg.palm_contact = {Eigen::Vector3d(-0.02, 0, 0.035), Eigen::Vector3d(0.017, 0, 0.095)};
  reg.right_bar.status = shape::BarRefinementStatus::kRefined;
  reg.right_bar.radius = 0.012;
  const GraspTargets t = graspTargets(reg, 0.015);
  EXPECT_LT((t.bar_axis_point[0] - Eigen::Vector3d(-0.005, 0, 0.035)).norm(), kPoseTolerance);  // nominal
  EXPECT_LT((t.bar_axis_point[1] - Eigen::Vector3d(0.029, 0, 0.095)).norm(), kPoseTolerance);   // fitted
  EXPECT_LT((t.poses.left_grasp.matrix() - reg.grasp_base.left_grasp.matrix()).norm(), kPoseTolerance);
}

// A two-handed drill (test split) at yaw +0.25 rad, 0.9 m in front of the pelvis on the desk
// table: held as transferred, the left elbow meets the pelvis on every arm branch (drill_sim).
class DrillReachTest : public ::testing::Test {
 protected:
  void SetUp() override { placeAt("drill_test_01", 0.25); }

  void placeAt(const std::string& instance, double yaw) {
    const objects::Category& drill = objects::category("drill");
    const std::vector<objects::ObjectInstance> split = objects::generateSplit(drill, {}, objects::Split::kTest);
    const objects::ObjectInstance* o = nullptr;
    for (const auto& i : split)
      if (i.name == instance) o = &i;
    ASSERT_NE(o, nullptr) << instance;
    const sim::SimOptions so;
    q_now_ = model_.zeroConfiguration();
    for (const auto& [name, value] : so.home) q_now_[model_.joints()[static_cast<std::size_t>(model_.jointIndex(name))].q_index] = value;
    const Eigen::Isometry3d T_world_base =
        kinematics::linkPoses(model_, q_now_)[static_cast<std::size_t>(model_.linkIndex(options_.base_link))];
    const Eigen::Vector3d b = T_world_base.translation();
    constexpr double kDeskHeight = 0.72;  // scenarios/worlds/desk_table.yaml
    Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
    T_base_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_base_object.translation() = Eigen::Vector3d(0.90, 0.0, kDeskHeight) - b;
    auto& table = options_.detection.table;
    table.top_z = kDeskHeight - b.z();
    table.min_x = so.table.front_x - b.x();
    table.max_x = so.table.front_x + so.table.depth - b.x();
    table.min_y = -0.5 * so.table.width - b.y();
    table.max_y = 0.5 * so.table.width - b.y();
    targets_.poses = {T_base_object * o->left.T_object_pregrasp, T_base_object * o->left.T_object_grasp,
                      T_base_object * o->right.T_object_pregrasp, T_base_object * o->right.T_object_grasp};
    targets_.bar_axis_point = {o->left.palm_contact + options_.nominal_bar_radius * Eigen::Vector3d::UnitX(),
                               o->right.palm_contact + options_.nominal_bar_radius * Eigen::Vector3d::UnitX()};
  }

  // How many of kSeeds IK seeds find configurations with these options; checks what they reach.
  int solvedOver(const PickOptions& o) {
    int solved = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      PickOptions s = o;
      s.ik.seed = static_cast<unsigned>(seed);
      const GraspConfigurations c = solveGraspIk(model_, targets_, q_now_, s);
      if (!c.failure.empty()) continue;
      ++solved;
      EXPECT_TRUE(std::abs(c.roll[0]) <= 0.4 + kPoseTolerance && std::abs(c.roll[1]) <= 0.4 + kPoseTolerance);
      // The reached poses are the targets turned by the reported roll.
      const auto& a = targets_.bar_axis_point;
      const Eigen::Isometry3d left = turnedAboutBar(targets_.poses.left_grasp, targets_.poses.left_grasp, a[0], c.roll[0]);
      EXPECT_LT((c.poses.left_grasp.matrix() - left.matrix()).norm(), kPoseTolerance);
      // The grasp configuration puts the left palm there.
      Eigen::VectorXd q = q_now_;
      const auto& joints = plannedJoints();
      for (std::size_t i = 0; i < joints.size(); ++i)
        q[model_.joints()[static_cast<std::size_t>(model_.jointIndex(joints[i]))].q_index] = c.q_grasp[static_cast<Eigen::Index>(i)];
      const auto poses = kinematics::linkPoses(model_, q);
      const Eigen::Isometry3d T_world_base = poses[static_cast<std::size_t>(model_.linkIndex(o.base_link))];
      const Eigen::Isometry3d palm = T_world_base.inverse() * poses[static_cast<std::size_t>(model_.linkIndex(kinematics::kLeftHandLink))];
      EXPECT_LT((palm.translation() - c.poses.left_grasp.translation()).norm(), kReachedPosition);
      EXPECT_LT(Eigen::AngleAxisd(palm.linear().transpose() * c.poses.left_grasp.linear()).angle(), kReachedRotation);
    }
    return solved;
  }

  // The palm poses (base frame) of both hands at arm configuration `arms` (plannedJoints order).
  std::array<Eigen::Isometry3d, 2> palms(const Eigen::VectorXd& arms) const {
    Eigen::VectorXd q = q_now_;
    const auto& joints = plannedJoints();
    for (std::size_t i = 0; i < joints.size(); ++i)
      q[model_.joints()[static_cast<std::size_t>(model_.jointIndex(joints[i]))].q_index] = arms[static_cast<Eigen::Index>(i)];
    const auto poses = kinematics::linkPoses(model_, q);
    const Eigen::Isometry3d base_inv = poses[static_cast<std::size_t>(model_.linkIndex(options_.base_link))].inverse();
    return {base_inv * poses[static_cast<std::size_t>(model_.linkIndex(kinematics::kLeftHandLink))],
            base_inv * poses[static_cast<std::size_t>(model_.linkIndex(kinematics::kRightHandLink))]};
  }

  const kinematics::RobotModel model_ = kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf);
  PickOptions options_;
  Eigen::VectorXd q_now_;
  GraspTargets targets_;
};

TEST_F(DrillReachTest, TurningAboutTheBarsFindsConfigurationsTheGivenPosesLack) {
  PickOptions fixed = options_;
  fixed.bar_rolls = {0.0};
  EXPECT_EQ(solvedOver(fixed), 0);
  EXPECT_GE(solvedOver(options_), kSeeds - 1);
}

// The approach is executed as a straight line in joint space from the pre-grasp to the grasp
// configuration: both must lie on one branch of each arm, so that the palm moves along the
// line between the two poses. A grasp solved apart from its pre-grasp may lie on another branch,
// several radians away on one joint, and the hand then swings into the table on the way.
// The lift above the grasp keeps the closure: both palms translated alike.
TEST_F(DrillReachTest, TheApproachKeepsThePalmNearItsLineAndTheLiftTheClosure) {
  int solved = 0, cases = 0, turned = 0;
  std::mt19937 rng(kPerturbationSeed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto perturbed = [&](const Eigen::Isometry3d& T, const Eigen::Vector3d& dp, const Eigen::Vector3d& dr) {
    Eigen::Isometry3d P = T;
    P.translation() += dp;
    P.linear() = Eigen::AngleAxisd(dr.norm(), dr.normalized()).toRotationMatrix() * T.linear();
    return P;
  };
  for (const char* instance : {"drill_test_00", "drill_test_01", "drill_test_03"})
    for (const double yaw : {0.25, 0.0, -0.25})
      for (int k = 0; k < kPerturbations; ++k) {
      placeAt(instance, yaw);
      // As transferred: each hand's pre-grasp and grasp moved together by up to 2 cm / 0.1 rad.
      auto& g = targets_.poses;
      for (auto [pre, grasp] : {std::make_pair(&g.left_pregrasp, &g.left_grasp), std::make_pair(&g.right_pregrasp, &g.right_grasp)}) {
        const Eigen::Vector3d dp = kTransferError[0] * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        const Eigen::Vector3d dr = kTransferError[1] * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        *pre = perturbed(*pre, dp, dr);
        *grasp = perturbed(*grasp, dp, dr);
      }
      ++cases;
      const GraspConfigurations c = solveGraspIk(model_, targets_, q_now_, options_);
      if (!c.failure.empty()) continue;
      ++solved;
      const auto start = palms(c.q_pregrasp), end = palms(c.q_grasp), lifted = palms(c.q_lift);
      // The lift: both palms carried by one rigid motion (the closure: their relative pose is
      // kept), at least 85 % of lift_height up, turned by at most the steepest way up.
      const Eigen::Isometry3d before = end[0].inverse() * end[1], after = lifted[0].inverse() * lifted[1];
      EXPECT_LT((after.translation() - before.translation()).norm(), kClosureKept) << instance << " yaw " << yaw;
      EXPECT_LT(Eigen::AngleAxisd(after.linear().transpose() * before.linear()).angle(), 2 * kReachedRotation)
          << instance << " yaw " << yaw;
      const Eigen::Vector3d middle_up = 0.5 * (lifted[0].translation() + lifted[1].translation() - end[0].translation() -
                                               end[1].translation());
      EXPECT_GE(middle_up.z(), 0.85 * options_.lift_height - 2 * kReachedPosition) << instance << " yaw " << yaw;
      const double turn = Eigen::AngleAxisd(lifted[0].linear() * end[0].linear().transpose()).angle();
      EXPECT_LT(turn, kSteepestLiftTurn + 2 * kReachedRotation) << instance << " yaw " << yaw;
      if (turn > 10 * kReachedRotation) ++turned;
      for (const double s : {0.25, 0.5, 0.75}) {
        const auto mid = palms((1.0 - s) * c.q_pregrasp + s * c.q_grasp);
        for (std::size_t hand = 0; hand < 2; ++hand) {
          const Eigen::Vector3d a = start[hand].translation(), b = end[hand].translation();
          const Eigen::Vector3d p = mid[hand].translation();
          const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
          EXPECT_LT((p - (a + t * (b - a))).norm(), kApproachOffLine)
              << instance << " yaw " << yaw << " hand " << hand << " at " << s;
        }
      }
    }
  EXPECT_GE(solved, cases * 2 / 3);  // up to 4 cm / 0.3 rad off, some cells have no configuration
  // The turned ways up are among those checked (a few of the lifts here need them).
  EXPECT_GE(turned, 1);
}

}  // namespace
}  // namespace dualpick::pipeline
