// FloatingHand: one robot hand alone executes grasping motions on generated objects; a drill's
// trigger is a spring-loaded slide joint; the sampling of grasp learning (grasp_learning.h).
#include "dualpick/sim/floating_hand.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>

#include "dualpick/core/objects/categories.h"
#include "dualpick/sim/grasp_learning.h"

namespace dualpick::sim {
namespace {

constexpr double kSpringReturn = 0.1;      // share of the travel left 0.3 s after a full pull
constexpr double kPoseTolerance = 1e-12;   // m, rad: copies of a pose
constexpr int kSampledInstances = 4;
constexpr int kSamples = 20;

class FloatingHandTest : public ::testing::Test {
 protected:
  static objects::ObjectInstance drill(int i) { return objects::category("drill").generate({}, objects::Split::kTrain, i); }
  static objects::ObjectInstance can(int i) {
    return objects::category("watering_can").generate({}, objects::Split::kTrain, i);
  }
  static FloatingHandOptions leftHand() {
    FloatingHandOptions o;
    o.hand = robot::Arm::kLeft;
    return o;
  }
  // An upright post of radius r and height h on the table (origin at its foot).
  static objects::ObjectInstance post(double r, double h) {
    objects::ObjectInstance o;
    o.name = "post";
    o.category = "test";
    objects::ConvexPart part;
    part.name = "post";
    for (int k = 0; k < 24; ++k)
      for (const double z : {0.0, h}) part.points.emplace_back(r * std::cos(k * M_PI / 12), r * std::sin(k * M_PI / 12), z);
    o.collision.push_back(part);
    o.surface.vertices = part.points;
    o.mass = 0.5;
    o.com = Eigen::Vector3d(0, 0, h / 2);
    const double ixx = o.mass * (3 * r * r + h * h) / 12;
    o.inertia = Eigen::Vector3d(ixx, ixx, o.mass * r * r / 2).asDiagonal();
    o.density = o.mass / (M_PI * r * r * h);
    return o;
  }
  // The grasp 0.5 m above where it belongs: the hand closes on nothing.
  static GraspMotion closingInTheAir(const objects::HandGrasp& g) {
    GraspMotion m = motionOf(g);
    m.T_object_pregrasp.translation().z() += 0.5;
    m.T_object_grasp.translation().z() += 0.5;
    return m;
  }
  static GraspMotion motionOf(const objects::HandGrasp& g) {
    GraspMotion m;
    m.T_object_pregrasp = g.T_object_pregrasp;
    m.T_object_grasp = g.T_object_grasp;
    m.posture = g.posture;
    m.region = g.region;
    return m;
  }
};

TEST_F(FloatingHandTest, TriggerIsASpringLoadedSlideJoint) {
  const objects::ObjectInstance o = drill(0);
  ASSERT_EQ(o.triggers.size(), 1u);
  const auto world = FloatingHandWorld::compile(o);
  const mjModel* m = world->model.get();
  const int joint = requireId(m, mjOBJ_JOINT, "object_trigger0");
  EXPECT_EQ(m->jnt_type[joint], mjJNT_SLIDE);
  EXPECT_DOUBLE_EQ(m->jnt_range[2 * joint + 1], o.triggers[0].travel);
  ModelPtr model(mj_copyModel(nullptr, m));
  DataPtr d = makeData(model.get());
  d->mocap_pos[2] = d->qpos[2] = 1.0;  // the hand out of the way, above the object
  const int q = m->jnt_qposadr[joint];
  d->qpos[q] = o.triggers[0].travel;
  for (int k = 0; k < 150; ++k) mj_step(model.get(), d.get());
  EXPECT_LT(d->qpos[q], kSpringReturn * o.triggers[0].travel);
}

TEST_F(FloatingHandTest, HandInsideTheObjectCollides) {
  const objects::ObjectInstance o = drill(0);
  GraspMotion m = motionOf(o.right);
  m.T_object_grasp.translation() = o.functional[1].centre;  // the palm's origin on the grip's axis
  FloatingHand hand(FloatingHandWorld::compile(o));
  const FloatingHandResult r = hand.execute(m);
  EXPECT_EQ(r.outcome, GraspOutcome::kCollided) << r.reason;
  EXPECT_GT(r.penetration, FloatingHandOptions{}.max_penetration);
}

TEST_F(FloatingHandTest, ThePreshapeIsTheHandOnTheApproach) {
  // The SVH's open thumb reaches out beside the index finger (its tip at about (0.016, 0.089,
  // 0.023) in the palm frame); the thumb curled into the palm clears that place.
  SimOptions sim;
  sim.hands.right["tucked"] = {{"right_hand_Thumb_Opposition", 1.0}, {"right_hand_Thumb_Flexion", 1.0}};
  const auto world = FloatingHandWorld::compile(post(0.01, 0.2), sim);
  GraspMotion m;
  m.T_object_grasp.translation() = Eigen::Vector3d(0.0, 0.0, 0.15) - Eigen::Vector3d(0.016, 0.089, 0.023);
  m.T_object_pregrasp = m.T_object_grasp;
  m.T_object_pregrasp.translation().x() -= 0.05;
  FloatingHand hand(world);
  EXPECT_GT(hand.penetration(m.T_object_grasp), FloatingHandOptions{}.max_penetration);
  EXPECT_EQ(hand.penetration(m.T_object_grasp, "tucked"), 0.0);
  EXPECT_EQ(hand.execute(m).outcome, GraspOutcome::kCollided);
  m.preshape = "tucked";
  const FloatingHandResult r = hand.execute(m);
  EXPECT_NE(r.outcome, GraspOutcome::kCollided) << r.reason;
  m.preshape = "fist";
  EXPECT_THROW(hand.execute(m), std::invalid_argument);
}

TEST_F(FloatingHandTest, ClosingOnNothingLiftsNothing) {
  const objects::ObjectInstance o = can(0);
  const GraspMotion m = closingInTheAir(o.right);
  FloatingHand hand(FloatingHandWorld::compile(o));
  const FloatingHandResult r = hand.execute(m);
  EXPECT_EQ(r.outcome, GraspOutcome::kNotLifted) << r.reason;
  EXPECT_FALSE(r.held);
  EXPECT_NEAR(r.lift, 0.0, 0.005);
}

// mjcb_control runs inside every mj_step: a fatal error raised there stands for any MuJoCo fault.
void faultingControl(const mjModel*, mjData*) { mju_error("provoked in a floating-hand step"); }

TEST_F(FloatingHandTest, AMujocoFaultEndsTheMotionNotTheProcess) {
  const objects::ObjectInstance o = can(0);
  const GraspMotion m = closingInTheAir(o.right);
  FloatingHand hand(FloatingHandWorld::compile(o));
  mjcb_control = faultingControl;
  const FloatingHandResult faulted = hand.execute(m);
  mjcb_control = nullptr;
  EXPECT_EQ(faulted.outcome, GraspOutcome::kFaulted);
  EXPECT_NE(faulted.reason.find("provoked in a floating-hand step"), std::string::npos) << faulted.reason;
  EXPECT_FALSE(faulted.held);
  // The next motion starts afresh.
  EXPECT_EQ(hand.execute(m).outcome, GraspOutcome::kNotLifted);
}

TEST_F(FloatingHandTest, UnknownPostureIsAnError) {
  const objects::ObjectInstance o = can(0);
  GraspMotion m = motionOf(o.right);
  m.posture = "fist";
  FloatingHand hand(FloatingHandWorld::compile(o));
  EXPECT_THROW(hand.execute(m), std::invalid_argument);
}

// The HERI on a can's top handle: among motions sampled around the family's grasp, most
// instances have one that closes round the handle and holds the can through lift and hold.
TEST_F(FloatingHandTest, HeriHoldsWateringCansByTheTopHandle) {
  int functional_instances = 0;
  for (int i = 0; i < kSampledInstances; ++i) {
    const objects::ObjectInstance o = can(i);
    GraspSamplingOptions so;
    so.samples = kSamples;
    const auto motions = sampleMotions(motionOf(o.left), objects::graspAnchor(o.left), so, 2018 + i);
    const auto results = executeMotions(FloatingHandWorld::compile(o, {}, leftHand()), motions, 2);
    const int best = bestFunctional(results);
    if (best < 0) continue;
    ++functional_instances;
    EXPECT_TRUE(results[static_cast<size_t>(best)].held);
    EXPECT_GE(results[static_cast<size_t>(best)].lift, 0.8 * FloatingHandOptions{}.lift);
  }
  EXPECT_GE(functional_instances, 3);
}

TEST_F(FloatingHandTest, TriggerOnAnObjectWithoutOneIsNotFunctional) {
  const objects::ObjectInstance o = can(0);
  GraspMotion m = motionOf(o.left);
  m.trigger = true;
  FloatingHand hand(FloatingHandWorld::compile(o, {}, leftHand()));
  const FloatingHandResult r = hand.execute(m);
  ASSERT_TRUE(r.held) << r.reason;  // the family's top-handle grasp of this can holds it
  EXPECT_FALSE(r.functional);
  EXPECT_NE(r.reason.find("has none"), std::string::npos) << r.reason;
}

TEST(GraspSamplingTest, SamplesStayWithinRaLsBounds) {
  GraspMotion around;
  around.T_object_grasp.translation() = Eigen::Vector3d(0.1, -0.05, 0.2);
  around.T_object_grasp.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  around.T_object_pregrasp = around.T_object_grasp * Eigen::Translation3d(-0.1, 0, 0);
  const Eigen::Vector3d pivot(0.12, -0.04, 0.25);
  GraspSamplingOptions o;
  o.samples = 200;
  const auto motions = sampleMotions(around, pivot, o, 7);
  ASSERT_EQ(motions.size(), 200u);
  EXPECT_TRUE(motions[0].T_object_grasp.isApprox(around.T_object_grasp, kPoseTolerance));
  double widest = 0.0;
  for (const auto& m : motions) {
    const Eigen::Isometry3d delta = m.T_object_grasp * around.T_object_grasp.inverse();
    const Eigen::Vector3d shift = delta * pivot - pivot;
    EXPECT_LE(shift.cwiseAbs().maxCoeff(), o.max_translation + 1e-12);
    const double angle = Eigen::AngleAxisd(delta.linear()).angle();
    EXPECT_LE(angle, o.max_rotation + 1e-12);
    widest = std::max(widest, angle);
    // The pre-grasp moves with the grasp.
    EXPECT_TRUE((m.T_object_grasp.inverse() * m.T_object_pregrasp).isApprox(around.T_object_grasp.inverse() * around.T_object_pregrasp, 1e-9));
  }
  EXPECT_GT(widest, 0.5 * o.max_rotation);
  const auto again = sampleMotions(around, pivot, o, 7), other = sampleMotions(around, pivot, o, 8);
  EXPECT_TRUE(again[50].T_object_grasp.isApprox(motions[50].T_object_grasp, kPoseTolerance));
  EXPECT_FALSE(other[50].T_object_grasp.isApprox(motions[50].T_object_grasp, 1e-6));
  o.samples = 0;
  EXPECT_THROW(sampleMotions(around, pivot, o, 7), std::invalid_argument);
}

TEST(GraspSamplingTest, NearestAndBestFunctional) {
  GraspMotion around;
  std::vector<GraspMotion> motions(4, around);
  motions[1].T_object_grasp.translation() = Eigen::Vector3d(0.03, 0, 0);
  motions[2].T_object_grasp.translation() = Eigen::Vector3d(0.01, 0, 0);
  motions[3].T_object_grasp.linear() = Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<FloatingHandResult> results(4);
  EXPECT_EQ(nearestFunctional(results, motions, around, Eigen::Vector3d::Zero()), -1);
  EXPECT_EQ(bestFunctional(results), -1);
  for (const int k : {1, 2, 3}) results[static_cast<size_t>(k)].functional = results[static_cast<size_t>(k)].held = true;
  results[1].slip = 0.0;
  results[2].slip = results[3].slip = 0.01;
  // 0.01 m against 0.15 rad x 0.1 m/rad: the shifted one is nearer; the one that slipped least scores best.
  EXPECT_EQ(nearestFunctional(results, motions, around, Eigen::Vector3d::Zero()), 2);
  EXPECT_EQ(bestFunctional(results), 1);
  EXPECT_THROW(nearestFunctional(results, {around}, around, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(GraspSamplingTest, ExecutionIsTheSameOnOneAndTwoThreads) {
  const objects::ObjectInstance o = objects::category("watering_can").generate({}, objects::Split::kTrain, 1);
  GraspMotion around;
  around.T_object_pregrasp = o.right.T_object_pregrasp;
  around.T_object_grasp = o.right.T_object_grasp;
  around.region = o.right.region;
  GraspSamplingOptions so;
  so.samples = 8;
  const auto motions = sampleMotions(around, objects::graspAnchor(o.right), so, 3);
  const auto world = FloatingHandWorld::compile(o);
  const auto one = executeMotions(world, motions, 1), two = executeMotions(world, motions, 2);
  ASSERT_EQ(one.size(), two.size());
  for (size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].outcome, two[k].outcome) << k;
    EXPECT_EQ(one[k].slip, two[k].slip) << k;
    EXPECT_EQ(one[k].lift, two[k].lift) << k;
  }
}

}  // namespace
}  // namespace dualpick::sim
