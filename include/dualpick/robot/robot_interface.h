// RobotInterface: what the pipeline needs from a robot, simulated (sim::MujocoRobot) or real
// (hardware::RosRobot). Implementations are not thread-safe: one caller at a time.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualpick/robot/joint_trajectory.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::robot {

enum class Arm { kLeft, kRight };  // arm1 = left (HERI hand), arm2 = right (SCHUNK SVH)

struct JointState {
  double stamp = 0.0;
  std::vector<std::string> names;  // torso and both arms, in the robot's order
  Eigen::VectorXd position, velocity, effort;
  Eigen::VectorXd lower, upper, velocity_limit;
};

enum class ExecutionStatus { kSucceeded, kRejected, kTrackingError, kAborted };
struct ExecutionResult {
  ExecutionStatus status = ExecutionStatus::kAborted;
  std::string reason;
  double duration = 0.0;            // s executed
  double max_tracking_error = 0.0;  // rad, largest |q_desired - q| over joints and time
  double rms_tracking_error = 0.0;  // rad
  double final_error = 0.0;         // rad, largest |q_goal - q| when the motion ended
  bool ok() const { return status == ExecutionStatus::kSucceeded; }
};

enum class HandStatus { kSucceeded, kRejected, kBlocked };  // kBlocked: stopped by contact/force limit
struct HandResult {
  HandStatus status = HandStatus::kRejected;
  std::string reason;
  bool ok() const { return status != HandStatus::kRejected; }
};

struct HandState {
  std::vector<std::string> names;  // actuated joints of the hand
  Eigen::VectorXd position;        // rad
  Eigen::VectorXd effort;          // N m (actuator forces)
  bool in_contact = false;         // any finger touches something that is not the robot
};

struct FrameResult {
  bool ok = false;
  std::string reason;
  RgbdFrame frame;
};

// What a capture must deliver. colour = false: the caller reads the depth only, and a backend may
// leave RgbdFrame::rgb empty (the simulation then draws no colour or shadows; the depth is the
// same).
struct CaptureRequest {
  bool colour = true;
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;

  virtual JointState jointState() const = 0;
  // Blocks until the trajectory has run (or failed); its joints are a subset of jointState().names.
  virtual ExecutionResult execute(const JointTrajectory& trajectory) = 0;

  // Named postures of the hand ("open", "power", "pinch", ...); see handPostures().
  virtual std::vector<std::string> handPostures(Arm arm) const = 0;
  virtual HandResult openHand(Arm arm) = 0;
  // Closes towards `posture`, stopping each finger where its actuator force reaches
  // force_limit (fraction 0..1 of the actuator's maximum).
  virtual HandResult closeHand(Arm arm, const std::string& posture, double force_limit) = 0;
  virtual HandState handState(Arm arm) const = 0;

  virtual FrameResult captureRgbd(const CaptureRequest& request) = 0;
  FrameResult captureRgbd() { return captureRgbd(CaptureRequest{}); }
  virtual double now() const = 0;
};

}  // namespace dualpick::robot
