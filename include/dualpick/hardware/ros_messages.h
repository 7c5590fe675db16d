// What RosRobot makes of the messages it receives, apart from the node: the joint state and the
// synchronised Kinect frame decoded and checked as pure functions, so that tests and the fuzz
// targets (tests/fuzz) exercise them without a ROS master.
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "dualpick/hardware/ros_robot_options.h"
#include "dualpick/hardware/trajectory_safety.h"
#include "dualpick/robot/robot_interface.h"

namespace dualpick::hardware {

// The measured state per joint of `names` (index_of maps each name to its row).
struct MeasuredJoints {
  Eigen::VectorXd q, qd, effort;
};

// Checks `msg` (checkStateMessage against `names`) and, when it is valid, writes its values
// into `joints` (sized to `names` when empty); joints the interface does not expose are
// skipped. The state is left untouched when the message is rejected.
SafetyResult applyJointState(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                             const std::map<std::string, size_t>& index_of, MeasuredJoints& joints);

// The frame of a colour image (rgb8 or bgr8), a depth image (little-endian 16UC1 in mm or 32FC1
// in m) and their camera info, everything but T_base_camera: ok = false with the reason, naming
// the topic, when sizes, encodings or buffers disagree. Depths outside [min, max] become 0.
robot::FrameResult decodeRgbd(const sensor_msgs::Image& color, const sensor_msgs::Image& depth,
                              const sensor_msgs::CameraInfo& info, const RosCameraOptions& camera);

}  // namespace dualpick::hardware
