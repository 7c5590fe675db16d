// RosRobot against the fake robot node (tests/hardware/fake_robot.cc) on a private loopback ROS
// master (run through with_rosmaster.sh): motions, hands and frames, then the faults — a killed
// robot, stale or lost states, unsafe trajectories, malformed messages.
#include "dualpick/hardware/ros_robot.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "dualpick/sim/mujoco_robot.h"
#include "dualpick_test_paths.h"

extern char** environ;

namespace dualpick::hardware {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kStopWithin = 0.5;      // s: a killed robot is reported this soon after it dies
constexpr double kFinalTol = 0.01;       // rad: fake robot at the goal after the settle time
constexpr double kHandTol = 0.01;        // rad: fingers at their posture
constexpr double kCameraPoseTol = 1e-4;  // m, rad: T_base_camera over TF vs the simulation's
constexpr double kHeldShortOfGoal = 0.1;  // rad: a motion stopped early ends at least this far away
constexpr double kStampSanity = 30.0;    // s: a stamp in robot (ROS wall) time, not zero or sim time
constexpr double kStartupTimeout = 20.0;  // s: the fake builds a MuJoCo world before it publishes

// The fake robot as a child process; killed (TERM, then KILL) when it goes out of scope.
class FakeRobot {
 public:
  explicit FakeRobot(std::vector<std::string> args) {
    args.insert(args.begin(), FAKE_ROBOT_PATH);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, FAKE_ROBOT_PATH, nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~FakeRobot() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {  // at most 2 s
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  FakeRobot(const FakeRobot&) = delete;
  FakeRobot& operator=(const FakeRobot&) = delete;
  bool running() const { return pid_ > 0; }
  void kill() {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

class RosRobotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::getenv("ROS_MASTER_URI")) GTEST_SKIP() << "needs a ROS master: run through tests/hardware/with_rosmaster.sh";
    if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP() << "no robot URDF at " << test::kRobotUrdf;
  }
  static RosRobotOptions options() {
    RosRobotOptions o;
    o.safety.startup_timeout = kStartupTimeout;
    return o;
  }
  static std::unique_ptr<RosRobot> connect(const RosRobotOptions& o = options()) {
    return std::make_unique<RosRobot>(o, kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf));
  }
  // Both elbows bent by `delta` from the current state, rest to rest at `speed` of the limits.
  static robot::JointTrajectory elbows(const RosRobot& robot, double delta, double speed = 0.25) {
    const auto s = robot.jointState();
    const std::vector<std::string> joints = {"j_arm1_4", "j_arm2_4"};
    Eigen::VectorXd from(2), vmax(2);
    for (size_t i = 0; i < joints.size(); ++i) {
      const auto k = std::find(s.names.begin(), s.names.end(), joints[i]) - s.names.begin();
      from[static_cast<Eigen::Index>(i)] = s.position[k];
      vmax[static_cast<Eigen::Index>(i)] = s.velocity_limit[k];
    }
    const Eigen::VectorXd to = from + Eigen::Vector2d(-delta, delta);
    return robot::JointTrajectory::timeParametrised(joints, {from, to}, vmax, speed, 0.1, 20.0);
  }
  static std::string errorOfConnect() {
    try {
      connect();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(RosRobotTest, ReportsTheSimulatedRobotsJointsAndExecutesADualArmMotion) {
  FakeRobot fake({"--no-camera"});
  ASSERT_TRUE(fake.running());
  auto robot = connect();
  sim::MujocoRobot sim(sim::SimOptions{});
  const auto state = robot->jointState();
  EXPECT_EQ(state.names, sim.jointState().names);
  EXPECT_TRUE(state.position.isApprox(sim.jointState().position, 1e-9));
  EXPECT_TRUE(state.upper.isApprox(sim.jointState().upper));
  EXPECT_NEAR(state.stamp, robot->now(), kStampSanity);

  const auto tr = elbows(*robot, 0.4);
  const auto r = robot->execute(tr);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(r.final_error, kFinalTol);
  EXPECT_GT(r.duration, tr.duration());
  const auto after = robot->jointState();
  const auto k = std::find(after.names.begin(), after.names.end(), "j_arm2_4") - after.names.begin();
  EXPECT_NEAR(after.position[k], tr.positions.back()[1], kFinalTol);
}

TEST_F(RosRobotTest, ClosesAndOpensBothHandsToTheirPostures) {
  FakeRobot fake({"--no-camera"});
  auto robot = connect();
  EXPECT_EQ(robot->handPostures(robot::Arm::kRight), (std::vector<std::string>{"open", "pinch", "pistol", "power"}));
  const auto closed = robot->closeHand(robot::Arm::kLeft, "power", 0.5);
  ASSERT_EQ(closed.status, robot::HandStatus::kSucceeded) << closed.reason;
  const auto hand = robot->handState(robot::Arm::kLeft);
  ASSERT_EQ(hand.names.front(), "left_hand_motor_finger1");
  EXPECT_NEAR(hand.position[0], 0.9 * 2.5, kHandTol);  // 0.9 of [0, 2.5]
  EXPECT_FALSE(hand.in_contact);
  EXPECT_EQ(robot->openHand(robot::Arm::kLeft).status, robot::HandStatus::kSucceeded);
  EXPECT_NEAR(robot->handState(robot::Arm::kLeft).position[0], 0.0, kHandTol);
  const auto unknown = robot->closeHand(robot::Arm::kRight, "fist", 1.0);
  EXPECT_EQ(unknown.status, robot::HandStatus::kRejected);
  EXPECT_NE(unknown.reason.find("'fist'"), std::string::npos);
  EXPECT_EQ(robot->closeHand(robot::Arm::kRight, "power", 1.5).status, robot::HandStatus::kRejected);
}

TEST_F(RosRobotTest, CapturesARenderedFrameWithTheCameraPoseFromTf) {
  FakeRobot fake({});
  auto robot = connect();
  const auto result = robot->captureRgbd();
  ASSERT_TRUE(result.ok) << result.reason;
  const auto& f = result.frame;
  EXPECT_NEAR(f.stamp, robot->now(), kStampSanity);
  EXPECT_EQ(f.intrinsics.width, 512);
  EXPECT_EQ(f.intrinsics.height, 424);
  EXPECT_NEAR(f.intrinsics.fx, robot::CameraIntrinsics{}.fx, 1e-9);
  ASSERT_EQ(f.rgb.size(), 3u * 512 * 424);
  ASSERT_EQ(f.depth.size(), 512u * 424);
  size_t valid = 0;
  for (const float z : f.depth) valid += z > 0 ? 1 : 0;
  EXPECT_GT(valid, f.depth.size() / 4);  // the table fills the lower view
  sim::MujocoRobot sim(sim::SimOptions{});
  const auto expected = sim.captureRgbd();
  ASSERT_TRUE(expected.ok);
  EXPECT_LT((f.T_base_camera.translation() - expected.frame.T_base_camera.translation()).norm(), kCameraPoseTol);
  EXPECT_LT(Eigen::AngleAxisd(f.T_base_camera.linear().transpose() * expected.frame.T_base_camera.linear()).angle(),
            kCameraPoseTol);
}

TEST_F(RosRobotTest, AMismatchedFrameIsAClearError) {
  FakeRobot fake({"--fault", "frame_size", "--fault-after", "-1"});
  auto robot = connect();
  const auto result = robot->captureRgbd();
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.reason.find("/kinect2/sd/image_depth_rect' is 511x424"), std::string::npos) << result.reason;
  EXPECT_NE(result.reason.find("says 512x424"), std::string::npos) << result.reason;
}

TEST_F(RosRobotTest, RefusesOutOfLimitDiscontinuousAndMisplacedTrajectoriesNamingTheJoint) {
  FakeRobot fake({"--no-camera"});
  auto robot = connect();
  const auto state = robot->jointState();
  const auto before = state.position;
  auto k = [&](const std::string& name) { return std::find(state.names.begin(), state.names.end(), name) - state.names.begin(); };

  // Beyond j_arm1_2's upper limit (-0.056 rad).
  robot::JointTrajectory beyond;
  beyond.joint_names = {"j_arm1_2"};
  beyond.times = {0.0, 3.0};
  beyond.positions = {Eigen::VectorXd::Constant(1, state.position[k("j_arm1_2")]), Eigen::VectorXd::Constant(1, 0.2)};
  auto r = robot->execute(beyond);
  EXPECT_EQ(r.status, robot::ExecutionStatus::kRejected);
  EXPECT_NE(r.reason.find("joint 'j_arm1_2'"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("upper limit"), std::string::npos) << r.reason;

  // A jump of 0.5 rad in 20 ms.
  robot::JointTrajectory jump;
  jump.joint_names = {"j_arm2_5", "j_arm2_6"};
  const Eigen::Vector2d q0(state.position[k("j_arm2_5")], state.position[k("j_arm2_6")]);
  jump.times = {0.0, 1.0, 1.02, 2.0};
  jump.positions = {q0, q0, q0 + Eigen::Vector2d(0.0, 0.5), q0 + Eigen::Vector2d(0.0, 0.5)};
  r = robot->execute(jump);
  EXPECT_EQ(r.status, robot::ExecutionStatus::kRejected);
  EXPECT_NE(r.reason.find("joint 'j_arm2_6'"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("exceeds its limit"), std::string::npos) << r.reason;  // acceleration, then velocity

  // Starting 0.3 rad away from the measured state.
  auto away = elbows(*robot, 0.2);
  for (auto& p : away.positions) p[0] += 0.3;
  r = robot->execute(away);
  EXPECT_EQ(r.status, robot::ExecutionStatus::kRejected);
  EXPECT_NE(r.reason.find("joint 'j_arm1_4'"), std::string::npos) << r.reason;

  // A hand joint is not for execute().
  robot::JointTrajectory finger = beyond;
  finger.joint_names = {"left_hand_motor_thumb"};
  EXPECT_EQ(robot->execute(finger).status, robot::ExecutionStatus::kRejected);
  // Nothing moved.
  EXPECT_TRUE(robot->jointState().position.isApprox(before, 1e-9));
}

TEST_F(RosRobotTest, RefusesToMoveOnStaleJointStates) {
  FakeRobot fake({"--no-camera", "--fault", "stale", "--fault-after", "-1"});
  auto robot = connect();
  const auto r = robot->execute(elbows(*robot, 0.2));
  EXPECT_EQ(r.status, robot::ExecutionStatus::kRejected);
  EXPECT_NE(r.reason.find("stale joint states"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("s old"), std::string::npos) << r.reason;
  EXPECT_EQ(robot->closeHand(robot::Arm::kLeft, "power", 1.0).status, robot::HandStatus::kRejected);
}

TEST_F(RosRobotTest, StopsAndReportsWhenTheRobotIsKilledMidTrajectory) {
  auto fake = std::make_unique<FakeRobot>(std::vector<std::string>{"--no-camera"});
  auto robot = connect();
  const auto tr = elbows(*robot, 0.8, 0.1);
  ASSERT_GT(tr.duration(), 1.0);
  Clock::time_point killed;
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    killed = Clock::now();
    fake->kill();
  });
  const auto r = robot->execute(tr);
  const auto returned = Clock::now();
  killer.join();
  EXPECT_EQ(r.status, robot::ExecutionStatus::kAborted);
  EXPECT_NE(r.reason.find("connection lost"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("holding position"), std::string::npos) << r.reason;
  const double latency = std::chrono::duration<double>(returned - killed).count();
  RecordProperty("stop_latency_s", std::to_string(latency));
  std::cout << "killed -> reported in " << latency << " s: " << r.reason << "\n";
  EXPECT_LT(latency, kStopWithin);
  EXPECT_LT(r.duration, tr.duration());
}

TEST_F(RosRobotTest, StopsWhenJointStatesStopOrGoStaleWhileMoving) {
  for (const std::string fault : {"silent", "stale"}) {
    FakeRobot fake({"--no-camera", "--fault", fault, "--fault-after", "0.3"});
    auto robot = connect();
    const auto tr = elbows(*robot, 0.8, 0.1);
    const auto r = robot->execute(tr);
    EXPECT_EQ(r.status, robot::ExecutionStatus::kAborted) << fault;
    EXPECT_NE(r.reason.find(fault == "silent" ? "no joint state" : "stale"), std::string::npos) << r.reason;
    EXPECT_LT(r.duration, 0.3 + kStopWithin) << fault;
    if (fault == "stale") {  // the states still flow: the arm must have stopped, not run on to the goal
      std::this_thread::sleep_for(std::chrono::duration<double>(tr.duration()));
      const auto s = robot->jointState();
      const auto k = std::find(s.names.begin(), s.names.end(), "j_arm1_4") - s.names.begin();
      EXPECT_GT(std::abs(s.position[k] - tr.positions.back()[0]), kHeldShortOfGoal) << "no hold after the stop";
    }
  }
}

TEST_F(RosRobotTest, StopsOnATrackingErrorNamingTheJoint) {
  FakeRobot fake({"--no-camera", "--lag", "0.5"});  // a robot that lags its command by 0.5 s
  auto robot = connect();
  const auto r = robot->execute(elbows(*robot, 1.0, 0.5));
  EXPECT_EQ(r.status, robot::ExecutionStatus::kTrackingError) << r.reason;
  EXPECT_NE(r.reason.find("tracking error of joint 'j_arm"), std::string::npos) << r.reason;
  EXPECT_GT(r.max_tracking_error, RosSafetyOptions{}.tracking_tolerance);
}

TEST_F(RosRobotTest, MalformedJointStatesAreClearErrors) {
  {
    FakeRobot fake({"--no-camera", "--fault", "wrong_count", "--fault-after", "-1"});
    const std::string e = errorOfConnect();
    EXPECT_NE(e.find("/joint_states"), std::string::npos) << e;
    EXPECT_NE(e.find("names but"), std::string::npos) << e;
  }
  {
    FakeRobot fake({"--no-camera", "--fault", "nan", "--fault-after", "-1"});
    const std::string e = errorOfConnect();
    EXPECT_NE(e.find("'j_arm1_2' is nan"), std::string::npos) << e;  // the fake spoils the third joint
  }
  {  // during a motion: stop at once, naming the problem
    FakeRobot fake({"--no-camera", "--fault", "nan", "--fault-after", "0.3"});
    auto robot = connect();
    const auto r = robot->execute(elbows(*robot, 0.8, 0.1));
    EXPECT_EQ(r.status, robot::ExecutionStatus::kAborted);
    EXPECT_NE(r.reason.find("is nan"), std::string::npos) << r.reason;
    EXPECT_NE(robot->lastMessageError().find("j_arm1_2"), std::string::npos);
  }
}

TEST_F(RosRobotTest, NoRobotIsAClearErrorAfterTheStartupTimeout) {
  RosRobotOptions o = options();
  o.safety.startup_timeout = 0.3;
  o.joint_states_topic = "/nobody/joint_states";
  try {
    connect(o);
    FAIL() << "connected to nothing";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nobody/joint_states"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::hardware
