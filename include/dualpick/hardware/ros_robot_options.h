// Options of the ROS 1 backend (hardware::RosRobot): topics, frames, joint groups and their
// controllers, hand postures, safety limits. Plain structs with in-class defaults for Centauro
// (XBotCore/ros_control conventions, iai_kinect2 topics); loadRosRobotOptions fills them from
// YAML. Values; copy freely. No ROS here: the options load and test without it.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace dualpick::hardware {

// One ros_control JointTrajectoryController: trajectory_msgs/JointTrajectory on `topic`
// commands exactly `joints` (the backend fills joints a trajectory leaves out with their
// measured positions, as the controller expects all of its joints).
struct ControllerGroup {
  std::string name;
  std::string topic;
  std::vector<std::string> joints;
};

// Posture name -> (actuated hand joint -> fraction of its range, 0 = lower, 1 = upper); joints a
// posture does not name go to 0; "open" must exist. Same meaning as sim::HandOptions.
using RosHandPostures = std::map<std::string, std::map<std::string, double>>;

struct RosHandOptions {
  ControllerGroup controller;
  RosHandPostures postures;
  double close_time = 0.8;      // s to the posture (the time_from_start of the command)
  double settle_time = 0.4;     // s waited after it before the result is measured
  double blocked_error = 0.05;  // rad: a finger this far from its target stopped on contact
  double max_effort = 4.0;      // N m sent as the effort of each finger at force_limit 1
};

struct RosCameraOptions {
  // iai_kinect2's "sd" stream: 512x424, colour registered to depth, rectified.
  std::string color_topic = "/kinect2/sd/image_color_rect";
  std::string depth_topic = "/kinect2/sd/image_depth_rect";
  std::string info_topic = "/kinect2/sd/camera_info";
  std::string base_frame = "pelvis";  // T_base_camera is looked up from TF in this frame
  std::string camera_frame;           // empty: the frame_id of the depth image's header
  double sync_tolerance = 0.02;       // s: colour, depth and info stamps must agree this well
  double timeout = 3.0;               // s to wait for a synchronised frame newer than the call
  double tf_timeout = 0.5;            // s to wait for the camera pose at the frame's stamp
  double min_depth = 0.5;             // m; closer returns are invalid (0)
  double max_depth = 4.5;             // m; farther returns are invalid (0)
};

struct RosSafetyOptions {
  double max_state_age = 0.1;        // s: an older joint state refuses any command
  double start_tolerance = 0.05;     // rad: a trajectory must start this close to the measured state
  double tracking_tolerance = 0.25;  // rad: tracking worse than this stops the motion (hold)
  double connection_timeout = 0.2;   // s without a joint state while moving: stop and report
  double sample_dt = 0.002;          // s between the dense samples of the limit check
  double velocity_margin = 1.0;      // accepted fraction of the URDF velocity limits
  // rad/s^2 for every arm and torso joint (the URDF has none); the demo motion peaks at 37.
  double acceleration_limit = 50.0;
  std::map<std::string, double> acceleration_limits;  // per-joint overrides
  double settle_time = 0.25;         // s watched at the goal after the trajectory's end
  double command_lead = 0.05;        // s between sending a trajectory and its start stamp
  double subscriber_timeout = 2.0;   // s to wait for a controller to subscribe before refusing
  double startup_timeout = 5.0;      // s to wait for the first valid joint state
  double monitor_period = 0.002;     // s between checks while a motion runs
};

struct RosRobotOptions {
  std::string urdf = "centauro/centauro_upper_body.urdf";  // limits and joint order; models dir
  std::string node_name = "dualpick";
  std::string joint_states_topic = "/joint_states";
  // Torso and arms, in the robot's joint order (RobotInterface::jointState()).
  std::vector<ControllerGroup> groups = {
      {"torso", "/torso_controller/command", {"torso_yaw"}},
      {"left_arm", "/left_arm_controller/command",
       {"j_arm1_1", "j_arm1_2", "j_arm1_3", "j_arm1_4", "j_arm1_5", "j_arm1_6", "j_arm1_7"}},
      {"right_arm", "/right_arm_controller/command",
       {"j_arm2_1", "j_arm2_2", "j_arm2_3", "j_arm2_4", "j_arm2_5", "j_arm2_6", "j_arm2_7"}}};
  RosHandOptions left_hand{
      {"left_hand", "/left_hand_controller/command",
       {"left_hand_motor_finger1", "left_hand_motor_finger2", "left_hand_motor_finger3", "left_hand_motor_thumb"}},
      {{"open", {}},
       {"power", {{"left_hand_motor_finger1", 0.9}, {"left_hand_motor_finger2", 0.9},
                  {"left_hand_motor_finger3", 0.9}, {"left_hand_motor_thumb", 0.9}}},
       {"pinch", {{"left_hand_motor_finger1", 0.7}, {"left_hand_motor_thumb", 0.7}}}}};
  RosHandOptions right_hand{
      {"right_hand", "/right_hand_controller/command",
       {"right_hand_Thumb_Opposition", "right_hand_Thumb_Flexion", "right_hand_Index_Finger_Proximal",
        "right_hand_Index_Finger_Distal", "right_hand_Middle_Finger_Proximal", "right_hand_Middle_Finger_Distal",
        "right_hand_Finger_Spread", "right_hand_Pinky", "right_hand_Ring_Finger"}},
      {{"open", {}},
       {"power", {{"right_hand_Thumb_Flexion", 0.85}, {"right_hand_Thumb_Opposition", 0.9},
                  {"right_hand_Index_Finger_Proximal", 0.9}, {"right_hand_Index_Finger_Distal", 0.9},
                  {"right_hand_Middle_Finger_Proximal", 0.9}, {"right_hand_Middle_Finger_Distal", 0.9},
                  {"right_hand_Ring_Finger", 0.9}, {"right_hand_Pinky", 0.9}, {"right_hand_Finger_Spread", 0.4}}},
       {"pistol", {{"right_hand_Thumb_Flexion", 0.85}, {"right_hand_Thumb_Opposition", 0.9},
                   {"right_hand_Index_Finger_Proximal", 0.45}, {"right_hand_Index_Finger_Distal", 0.3},
                   {"right_hand_Middle_Finger_Proximal", 0.9}, {"right_hand_Middle_Finger_Distal", 0.9},
                   {"right_hand_Ring_Finger", 0.9}, {"right_hand_Pinky", 0.9}, {"right_hand_Finger_Spread", 0.4}}},
       {"pinch", {{"right_hand_Thumb_Flexion", 0.6}, {"right_hand_Thumb_Opposition", 1.0},
                  {"right_hand_Index_Finger_Proximal", 0.6}, {"right_hand_Index_Finger_Distal", 0.5}}}}};
  RosCameraOptions camera;
  RosSafetyOptions safety;

  // Every joint of the groups, in order (torso, left arm, right arm for Centauro).
  std::vector<std::string> bodyJoints() const;
  // Throws std::invalid_argument naming the field: empty names or topics, a joint in two
  // groups, a hand without "open", a posture naming a joint outside its hand or a fraction
  // outside [0, 1], non-positive times or tolerances.
  void validate() const;
};

// Reads YAML; fields not given keep their defaults (a group list, posture map or joint list
// given replaces the default one whole). Throws std::runtime_error naming the file and the
// offending key (unknown keys are errors, so typos never pass silently) or the invalid value.
RosRobotOptions loadRosRobotOptions(const std::string& path);

}  // namespace dualpick::hardware
