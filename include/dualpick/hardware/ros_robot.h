// RosRobot: the RobotInterface of the real Centauro over ROS 1 (joint states in, ros_control
// trajectory commands out, iai_kinect2 frames and TF). Refuses unsafe commands instead of
// clipping them (see trajectory_safety.h) and stops on a lost connection. Owns its ROS
// subscriptions and spinner thread; the RobotInterface calls are for one caller at a time.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick/hardware/ros_robot_options.h"
#include "dualpick/robot/robot_interface.h"

namespace dualpick::hardware {

class RosRobot final : public robot::RobotInterface {
 public:
  // Joins the ROS master of the environment (ROS_MASTER_URI; ros::init once per process),
  // subscribes and advertises the options' topics and waits for the first valid joint state.
  // `model` gives the limits of every joint the options name. Throws std::runtime_error naming
  // the master, topic, joint or option at fault.
  RosRobot(const RosRobotOptions& options, kinematics::RobotModel model);
  ~RosRobot() override;
  RosRobot(const RosRobot&) = delete;
  RosRobot& operator=(const RosRobot&) = delete;

  // RobotInterface. execute() refuses (kRejected, naming joint, sample time and limit) a
  // trajectory outside the limits, one not starting at the measured state, and any command
  // while the joint states are stale or malformed; while moving, a lost or stale state stream
  // or a malformed message holds position and returns kAborted, a tracking error beyond the
  // tolerance holds and returns kTrackingError.
  robot::JointState jointState() const override;
  robot::ExecutionResult execute(const robot::JointTrajectory& trajectory) override;
  std::vector<std::string> handPostures(robot::Arm arm) const override;
  robot::HandResult openHand(robot::Arm arm) override;
  robot::HandResult closeHand(robot::Arm arm, const std::string& posture, double force_limit) override;
  robot::HandState handState(robot::Arm arm) const override;
  using robot::RobotInterface::captureRgbd;
  // The camera's colour and depth come together: the request's colour = false changes nothing.
  robot::FrameResult captureRgbd(const robot::CaptureRequest& request) override;
  double now() const override;

  // Why the last incoming message was rejected (malformed joint state), empty when none was.
  std::string lastMessageError() const;
  const RosRobotOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dualpick::hardware
