// The simulated robot against its URDF: model, kinematics, dynamics, tracking, couplings, hands.
#include "dualpick/sim/mujoco_robot.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <random>

#include "dualpick/core/geometry/transforms.h"
#include "dualpick/core/kinematics/dynamics.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/sim/mujoco_errors.h"
#include "core/kinematics/test_robots.h"
#include "dualpick_test_paths.h"

namespace dualpick::sim {
namespace {

constexpr double kPositionTol = 1e-9;     // m: core FK vs MuJoCo xpos
constexpr double kRotationTol = 1e-9;     // rad: core FK vs MuJoCo xquat
constexpr double kGravityTol = 1e-7;      // N m: RNEA vs MuJoCo qfrc_bias at rest
constexpr double kTrackingTol = 0.01;     // rad: max |q_des - q| on a 14-DOF motion
constexpr double kFinalTol = 0.005;       // rad: at the goal after settling
constexpr double kMimicTol = 0.01;        // rad: coupled joint vs multiplier * master
constexpr int kRandomConfigurations = 1000;

class MujocoRobotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP() << "no robot URDF at " << test::kRobotUrdf;
    robot_ = new MujocoRobot(SimOptions{});
  }
  static void TearDownTestSuite() {
    delete robot_;
    robot_ = nullptr;
  }
  void SetUp() override {
    if (!robot_) GTEST_SKIP();
    robot_->reset();
  }
  static MujocoRobot* robot_;
};
MujocoRobot* MujocoRobotTest::robot_ = nullptr;

std::vector<double> qposOf(const MujocoRobot& robot, const Eigen::VectorXd& q) {
  std::vector<double> qpos(robot.model()->nq, 0.0);
  const auto& model = robot.robotModel();
  for (int k = 0; k < model.dof(); ++k) {
    const int jid = mj_name2id(robot.model(), mjOBJ_JOINT, model.joints()[model.movableJoints()[k]].name.c_str());
    qpos[robot.model()->jnt_qposadr[jid]] = q[k];
  }
  return qpos;
}

TEST_F(MujocoRobotTest, JointsAndLimitsEqualTheUrdf) {
  const auto& model = robot_->robotModel();
  const mjModel* m = robot_->model();
  EXPECT_EQ(m->njnt, model.dof());
  for (const int j : model.movableJoints()) {
    const auto& joint = model.joints()[j];
    const int jid = mj_name2id(m, mjOBJ_JOINT, joint.name.c_str());
    ASSERT_GE(jid, 0) << joint.name;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * jid], joint.lower) << joint.name;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * jid + 1], joint.upper) << joint.name;
  }
  const auto state = robot_->jointState();
  ASSERT_EQ(state.names.size(), 15u);
  EXPECT_EQ(state.names.front(), "torso_yaw");
  EXPECT_EQ(state.names[1], "j_arm1_1");
  EXPECT_EQ(state.names[14], "j_arm2_7");
  EXPECT_EQ(robot_->layout().right_hand.size(), 9u);  // SCHUNK SVH actuated joints
  EXPECT_EQ(robot_->layout().left_hand.size(), 4u);   // HERI motors
}

TEST_F(MujocoRobotTest, CoreForwardKinematicsEqualsMujocoOnRandomConfigurations) {
  const auto& model = robot_->robotModel();
  const mjModel* m = robot_->model();
  DataPtr d = makeData(m);
  std::mt19937 rng(7);
  double worst_p = 0, worst_r = 0;
  for (int trial = 0; trial < kRandomConfigurations; ++trial) {
    const Eigen::VectorXd q = kinematics::randomConfiguration(model, rng);
    const auto qpos = qposOf(*robot_, q);
    std::copy(qpos.begin(), qpos.end(), d->qpos);
    mj_kinematics(m, d.get());
    const auto poses = kinematics::linkPoses(model, q);
    for (size_t l = 1; l < model.links().size(); ++l) {
      const int b = mj_name2id(m, mjOBJ_BODY, model.links()[l].name.c_str());
      ASSERT_GE(b, 0) << model.links()[l].name;
      const Eigen::Vector3d p(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
      const Eigen::Quaterniond r(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2], d->xquat[4 * b + 3]);
      worst_p = std::max(worst_p, (poses[l].translation() - p).norm());
      worst_r = std::max(worst_r, geometry::rotationDistance(poses[l].linear(), r.toRotationMatrix()));
    }
  }
  EXPECT_LT(worst_p, kPositionTol);
  EXPECT_LT(worst_r, kRotationTol);
}

TEST_F(MujocoRobotTest, CoreGravityTorquesEqualMujocoBiasAtRest) {
  const auto& model = robot_->robotModel();
  const mjModel* m = robot_->model();
  DataPtr d = makeData(m);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = kinematics::randomConfiguration(model, rng);
    const auto qpos = qposOf(*robot_, q);
    std::copy(qpos.begin(), qpos.end(), d->qpos);
    mj_forward(m, d.get());
    const Eigen::VectorXd tau = kinematics::gravityTorques(model, q);
    for (int k = 0; k < model.dof(); ++k) {
      const int jid = mj_name2id(m, mjOBJ_JOINT, model.joints()[model.movableJoints()[k]].name.c_str());
      EXPECT_NEAR(tau[k], d->qfrc_bias[m->jnt_dofadr[jid]], kGravityTol) << model.joints()[model.movableJoints()[k]].name;
    }
  }
}

TEST_F(MujocoRobotTest, DualArmTrajectoryTracks) {
  // DESIGN.md's table1 problem: both hands in front of the chest lifted 0.30 m, and back.
  const auto state = robot_->jointState();
  const std::vector<std::string> arms(state.names.begin() + 1, state.names.end());
  Eigen::VectorXd start(14), goal(14);
  start << -0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485, 0.0841, 0.6598, 0.0445, 1.7198, -0.5771,
      -0.6331, 1.1797;
  goal << -0.9931, -1.3829, 0.5018, -1.9095, -0.3108, 1.2286, -1.0901, -0.7034, 1.9506, 0.8905, 1.8602, 0.3885,
      -0.9870, 1.5166;
  robot_->teleport(arms, start);
  for (const double speed : {0.3, 0.6}) {
    const auto trajectory =
        robot::JointTrajectory::timeParametrised(arms, {start, goal, start}, state.velocity_limit.tail(14), speed);
    const auto result = robot_->execute(trajectory);
    ASSERT_TRUE(result.ok()) << result.reason;
    EXPECT_LT(result.max_tracking_error, kTrackingTol) << "speed " << speed;
    EXPECT_LT(result.final_error, kFinalTol) << "speed " << speed;
    EXPECT_NEAR(result.duration, trajectory.duration() + SimOptions{}.execution.settle_time, 0.01);
  }
}

TEST_F(MujocoRobotTest, RejectsBadTrajectories) {
  const auto state = robot_->jointState();
  robot::JointTrajectory tr;
  tr.joint_names = {"no_such_joint"};
  tr.times = {0.0, 1.0};
  tr.positions = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)};
  auto result = robot_->execute(tr);
  EXPECT_EQ(result.status, robot::ExecutionStatus::kRejected);
  EXPECT_NE(result.reason.find("no_such_joint"), std::string::npos);

  tr.joint_names = {"j_arm1_1"};
  tr.positions = {Eigen::VectorXd::Constant(1, state.position[1] + 0.5), Eigen::VectorXd::Constant(1, 0.0)};
  result = robot_->execute(tr);
  EXPECT_EQ(result.status, robot::ExecutionStatus::kRejected);  // starts far from the current state

  tr.positions = {Eigen::VectorXd::Constant(1, state.position[1]), Eigen::VectorXd::Constant(1, state.position[1] + 1.0)};
  tr.times = {0.0, 0.05};
  result = robot_->execute(tr);
  EXPECT_EQ(result.status, robot::ExecutionStatus::kRejected);  // too fast
  EXPECT_NE(result.reason.find("velocity"), std::string::npos);
}

// A MuJoCo error in a step fails that command and every later one with its message, until reset.
TEST(MujocoRobotFault, AMujocoErrorFailsTheCommandNotTheProcess) {
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP() << "no robot URDF at " << test::kRobotUrdf;
  MujocoRobot robot(SimOptions{});
  const auto state = robot.jointState();
  const std::vector<std::string> arm = {state.names[1]};
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(1, state.position[1]);
  const Eigen::VectorXd q1 = q0.array() + (state.upper[1] - q0[0] > 0.2 ? 0.1 : -0.1);
  const auto move = robot::JointTrajectory::timeParametrised(arm, {q0, q1}, state.velocity_limit.segment(1, 1), 0.3);
  robot.setObserver(0.05, [](const mjModel*, const mjData*) { mju_error("provoked in a step"); });
  const auto first = robot.execute(move);
  EXPECT_EQ(first.status, robot::ExecutionStatus::kAborted);
  EXPECT_NE(first.reason.find("provoked in a step"), std::string::npos) << first.reason;
  EXPECT_NE(robot.fault().find("provoked in a step"), std::string::npos);
  robot.setObserver(0.0, nullptr);
  const auto hand = robot.closeHand(robot::Arm::kLeft, "power", 0.5);
  EXPECT_EQ(hand.status, robot::HandStatus::kRejected);
  EXPECT_NE(hand.reason.find("faulted earlier"), std::string::npos) << hand.reason;
  EXPECT_FALSE(robot.captureRgbd().ok);
  EXPECT_THROW(robot.step(), MujocoError);
  robot.reset();
  EXPECT_TRUE(robot.fault().empty());
  const auto again = robot.execute(move);
  EXPECT_TRUE(again.ok()) << again.reason;
}

TEST_F(MujocoRobotTest, SvhMimicJointsFollowTheirCouplings) {
  const auto close = robot_->closeHand(robot::Arm::kRight, "power", 1.0);
  ASSERT_TRUE(close.ok()) << close.reason;
  const auto& model = robot_->robotModel();
  const mjModel* m = robot_->model();
  const mjData* d = robot_->data();
  int checked = 0;
  for (const auto& joint : model.joints()) {
    if (!joint.mimic || joint.name.rfind("right_hand_", 0) != 0) continue;
    const auto& master = model.joints()[joint.mimic->master_joint];
    const double qm = d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, master.name.c_str())]];
    const double qj = d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, joint.name.c_str())]];
    EXPECT_NEAR(qj, joint.mimic->multiplier * qm + joint.mimic->offset, kMimicTol) << joint.name;
    ++checked;
  }
  EXPECT_EQ(checked, 11);
  const auto state = robot_->handState(robot::Arm::kRight);
  EXPECT_GT(state.position.maxCoeff(), 0.5);  // the fingers really closed
}

TEST_F(MujocoRobotTest, HandsRejectUnknownPostureAndForce) {
  EXPECT_EQ(robot_->closeHand(robot::Arm::kLeft, "no_such_posture", 0.5).status, robot::HandStatus::kRejected);
  EXPECT_EQ(robot_->closeHand(robot::Arm::kLeft, "power", 0.0).status, robot::HandStatus::kRejected);
  EXPECT_TRUE(robot_->openHand(robot::Arm::kLeft).ok());
}

TEST_F(MujocoRobotTest, HomePoseHasHandsBelowTheTableAndNoContacts) {
  const auto& model = robot_->robotModel();
  const auto poses = kinematics::linkPoses(model, robot_->robotPositions());
  const double table_top = SimOptions{}.table.height;
  for (const char* hand : {"left_hand_palm", "right_hand_palm"})
    EXPECT_LT(poses[model.linkIndex(hand)].translation().z(), table_top) << hand;
  EXPECT_EQ(robot_->contactCount(), 0);
}

// A depth-only capture skips colour, shadows and the skybox; its depth (the same noise seed) is
// the colour capture's, bit for bit.
TEST_F(MujocoRobotTest, ADepthOnlyCaptureHasTheColourCapturesDepth) {
  MujocoRobot with_colour(SimOptions{}), depth_only(SimOptions{});
  robot::CaptureRequest request;
  request.colour = false;
  const auto a = with_colour.captureRgbd();
  const auto b = depth_only.captureRgbd(request);
  ASSERT_TRUE(a.ok && b.ok) << a.reason << " / " << b.reason;
  EXPECT_EQ(a.frame.rgb.size(), 3 * a.frame.depth.size());
  EXPECT_TRUE(b.frame.rgb.empty());
  EXPECT_GT(std::count_if(b.frame.depth.begin(), b.frame.depth.end(), [](float z) { return z > 0.0f; }), 1000);
  EXPECT_EQ(a.frame.depth, b.frame.depth);
  // A depth-only frame leaves the next colour frame as it was (its shadows back on).
  depth_only.captureRgbd(request);
  EXPECT_EQ(depth_only.captureRgbd().frame.rgb, with_colour.captureRgbd().frame.rgb);
}

TEST_F(MujocoRobotTest, KinectFrameIsPosedByTheUrdfAndSeesTheTable) {
  constexpr double kPoseTol = 1e-6;     // m, rad: interface pose vs core FK (float rendering aside)
  constexpr double kTableTol = 0.01;    // m: noisy depth back-projected onto the table plane
  const auto result = robot_->captureRgbd();
  ASSERT_TRUE(result.ok) << result.reason;
  const auto& f = result.frame;
  const auto& model = robot_->robotModel();
  const auto poses = kinematics::linkPoses(model, robot_->robotPositions());
  const Eigen::Isometry3d T_base_camera =
      poses[model.linkIndex("pelvis")].inverse() * poses[model.linkIndex(SimOptions{}.kinect_frame)];
  EXPECT_LT((f.T_base_camera.translation() - T_base_camera.translation()).norm(), kPoseTol);
  EXPECT_LT(geometry::rotationDistance(f.T_base_camera.linear(), T_base_camera.linear()), kPoseTol);
  ASSERT_EQ(f.depth.size(), static_cast<size_t>(f.intrinsics.width * f.intrinsics.height));
  EXPECT_EQ(f.rgb.size(), 3 * f.depth.size());

  // The image centre looks at the table top: its points lie on the table plane in the base frame.
  const double table_z_base = SimOptions{}.table.height - poses[model.linkIndex("pelvis")].translation().z();
  int on_table = 0, valid = 0;
  for (int v = f.intrinsics.height / 2 - 20; v < f.intrinsics.height / 2 + 20; ++v)
    for (int u = f.intrinsics.width / 2 - 20; u < f.intrinsics.width / 2 + 20; ++u) {
      const float z = f.depthAt(u, v);
      if (z <= 0) continue;
      ++valid;
      const Eigen::Vector3d p = f.T_base_camera * f.intrinsics.backProject(u, v, z);
      if (std::abs(p.z() - table_z_base) < kTableTol) ++on_table;
    }
  EXPECT_GT(valid, 1500);
  EXPECT_GT(on_table, 0.95 * valid);
}

// A hand turned palm-up holds a 0.3 kg object laid on it, closes, and keeps it while the wrist
// turns the palm sideways: the contact parameters (friction, condim, solref) hold a grasp.
struct HeldObject {
  robot::Arm arm;
  const char* palm;
  std::vector<std::string> joints;
  std::vector<double> palm_up;  // arm configuration with the palm normal up, found by search
  const char* geom;             // MJCF geom attributes of the object
  Eigen::Vector3d p_palm;       // where it is laid, in the palm frame
  double wrist_turn;            // rad on the arm's last joint
};

void PrintTo(const HeldObject& o, std::ostream* os) { *os << o.palm << " holding " << o.geom; }

class HandGraspTest : public ::testing::TestWithParam<HeldObject> {};

TEST_P(HandGraspTest, HoldsAnObjectWhileTheWristTurns) {
  constexpr double kHeldShiftTol = 0.06;  // m: the object may settle in the fingers, not leave them
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP();
  const HeldObject& c = GetParam();
  MujocoRobot robot(SimOptions{}, std::string("<body name=\"object\" pos=\"0 0 3\"><freejoint name=\"object_free\"/>") +
                                      "<geom name=\"object\" " + c.geom + " mass=\"0.3\" contype=\"1\" conaffinity=\"15\"/></body>");
  const Eigen::VectorXd up = Eigen::Map<const Eigen::VectorXd>(c.palm_up.data(), 7);
  robot.teleport(c.joints, up);
  const auto& model = robot.robotModel();
  auto palm = [&] { return kinematics::linkPoses(model, robot.robotPositions())[model.linkIndex(c.palm)]; };
  const Eigen::Isometry3d T_world_palm = palm();
  // Object axis (its z) along the palm's y, across the fingers.
  Eigen::Matrix3d R;
  R << T_world_palm.linear().col(0), T_world_palm.linear().col(1).cross(T_world_palm.linear().col(0)),
      T_world_palm.linear().col(1);
  const Eigen::Quaterniond q(R);
  const Eigen::Vector3d p = T_world_palm * c.p_palm;
  mjData* d = robot.mutableData();
  const int adr = robot.model()->jnt_qposadr[requireId(robot.model(), mjOBJ_JOINT, "object_free")];
  const double pose[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
  std::copy(pose, pose + 7, d->qpos + adr);
  mj_forward(robot.model(), d);
  ASSERT_EQ(robot.contactCount(), 0);
  robot.step(150);  // lay it down

  const auto closed = robot.closeHand(c.arm, "power", 1.0);
  ASSERT_EQ(closed.status, robot::HandStatus::kBlocked) << "the fingers should stop on the object: " << closed.reason;
  auto in_palm = [&] { return Eigen::Vector3d(palm().inverse() * Eigen::Vector3d(d->qpos[adr], d->qpos[adr + 1], d->qpos[adr + 2])); };
  const Eigen::Vector3d held = in_palm();

  Eigen::VectorXd turned = up;
  turned[6] += c.wrist_turn;
  const auto moved = robot.execute(robot::JointTrajectory::timeParametrised(c.joints, {up, turned},
                                                                           Eigen::VectorXd::Constant(7, 2.0), 0.5));
  ASSERT_TRUE(moved.ok()) << moved.reason;
  robot.step(500);  // and hold it for a second
  EXPECT_TRUE(robot.handState(c.arm).in_contact);
  EXPECT_LT((in_palm() - held).norm(), kHeldShiftTol);
}

INSTANTIATE_TEST_SUITE_P(
    BothHands, HandGraspTest,
    ::testing::Values(
        HeldObject{robot::Arm::kRight, "right_hand_palm",
                   {"j_arm2_1", "j_arm2_2", "j_arm2_3", "j_arm2_4", "j_arm2_5", "j_arm2_6", "j_arm2_7"},
                   {2.49226, 3.1288, -1.97349, 1.73418, 2.2464, -1.1726, 0.201875},
                   "type=\"cylinder\" size=\"0.025 0.05\"", Eigen::Vector3d(0.05, 0.0, 0.10), -1.5},
        HeldObject{robot::Arm::kLeft, "left_hand_palm",
                   {"j_arm1_1", "j_arm1_2", "j_arm1_3", "j_arm1_4", "j_arm1_5", "j_arm1_6", "j_arm1_7"},
                   {1.278, -0.356, -0.682378, -2.1636, -0.198894, -0.479708, -2.2376},
                   "type=\"box\" size=\"0.02 0.02 0.04\"", Eigen::Vector3d(-0.005, 0.0, 0.035), 1.5}),
    [](const ::testing::TestParamInfo<HeldObject>& p) { return std::string(p.param.arm == robot::Arm::kLeft ? "HeriLeft" : "SvhRight"); });

// A world compiled once serves many robots: each has its own model (hand force limits are set
// in it) and places its free object where its trial wants it.
TEST(CompiledWorldTest, RobotsOfOneWorldAreIndependentAndPlaceTheirObjects) {
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP();
  const std::string box = "<body name=\"box\" pos=\"0.9 0 1.0\"><freejoint/><geom type=\"box\" size=\"0.03 0.03 0.03\" mass=\"0.2\"/></body>";
  const auto world = CompiledWorld::compile(SimOptions{}, box);
  KinectNoiseOptions noise;
  MujocoRobot a(world, noise), b(world, noise);
  EXPECT_NE(a.model(), b.model());
  EXPECT_NE(a.model(), world->model.get());
  EXPECT_EQ(a.model()->nq, world->model->nq);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.95, -0.1, 1.1);
  a.placeFreeBody("box", T);
  const int id = mj_name2id(a.model(), mjOBJ_BODY, "box");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.data()->xpos[3 * id + k], T.translation()[k], kPositionTol);
  EXPECT_NEAR(b.data()->xpos[3 * id], 0.9, kPositionTol);  // the other robot's box did not move
  ASSERT_NE(a.closeHand(robot::Arm::kLeft, "power", 0.5).status, robot::HandStatus::kRejected);
  int changed_in_a = 0, changed_in_b = 0;
  for (int k = 0; k < 2 * world->model->nu; ++k) {
    changed_in_a += a.model()->actuator_forcerange[k] != world->model->actuator_forcerange[k] ? 1 : 0;
    changed_in_b += b.model()->actuator_forcerange[k] != world->model->actuator_forcerange[k] ? 1 : 0;
  }
  EXPECT_GT(changed_in_a, 0);  // a's finger limits were set...
  EXPECT_EQ(changed_in_b, 0);  // ...in a's model only
  EXPECT_THROW(a.placeFreeBody("pelvis", T), std::invalid_argument);
  EXPECT_THROW(a.placeFreeBody("no_such_body", T), std::invalid_argument);
}

TEST(MujocoRobotBadInput, MissingUrdfNamesTheFile) {
  SimOptions o;
  o.urdf = "/nonexistent/robot.urdf";
  try {
    MujocoRobot robot(o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
  }
}

TEST(MujocoRobotBadInput, MalformedExtraMjcfIsReported) {
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP();
  EXPECT_THROW(MujocoRobot(SimOptions{}, "<body name=\"x\"><geom type=\"nonsense\"/></body>"), std::runtime_error);
}

}  // namespace
}  // namespace dualpick::sim
