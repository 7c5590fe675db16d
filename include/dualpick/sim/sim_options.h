// Options of the MuJoCo world: physics, actuators, contacts, table, camera. Plain structs with
// in-class defaults; loadSimOptions fills them from YAML. Values; copy freely.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "dualpick/core/model_paths.h"
#include "dualpick/robot/rgbd_frame.h"
#include "dualpick/sim/kinect_noise.h"

namespace dualpick::sim {

struct PhysicsOptions {
  double timestep = 0.002;         // s
  // Semi-implicit Euler: more than twice the steps/s of "implicit" here (which factors a dense
  // nv x nv matrix each step); the servo gains below are inside its stability limit at 2 ms.
  std::string integrator = "euler";  // "euler" | "implicit" | "rk4"
  double gravity_z = -9.81;
  double impratio = 5.0;           // > 1 makes frictional contacts stiffer (helps grasps)
  std::string cone = "elliptic";
  // The constraint solver (MuJoCo's defaults): "newton" | "cg" | "pgs", at most `iterations`
  // per step, stopping when the cost improves by less than `tolerance` (relative).
  std::string solver = "newton";
  int iterations = 100;
  double tolerance = 1e-8;
};

// Impedance servo of one group of joints: force = kp (q_ref - q) + kv (qd_ref - qd) + feed-forward,
// clamped to the joint's URDF effort limit times effort_scale. The damping is the actuator's,
// so it counts against the motor's limit as on the real robot. Gains and armatures keep
// dt * kv / I < 2 and dt * sqrt(kp / I) < 1 on the lightest joints (explicit in Euler).
struct ServoOptions {
  double kp = 1000.0;        // N m / rad
  double kv = 60.0;          // N m s / rad
  double armature = 0.05;    // kg m^2, reflected rotor inertia
  double damping = 0.5;      // N m s / rad, passive joint friction
  double frictionloss = 0.0;
  double effort_scale = 1.0;
};

struct ActuatorOptions {
  // Stiffness scaled by each joint's effort limit: kp_joint = kp * effort / 147 (147 N m = the
  // shoulder motors), so the wrist servos are as stiff relative to their motors as the shoulder.
  ServoOptions torso{3000.0, 300.0, 0.2, 1.0, 0.0, 1.0};
  ServoOptions arm{2000.0, 80.0, 0.08, 0.5, 0.0, 1.0};
  ServoOptions hand{20.0, 0.3, 0.0005, 0.002, 0.0, 1.0};
  double hand_effort = 4.0;           // N m, finger motor limit when the URDF gives none usable
  bool gravity_feedforward = true;    // add MuJoCo's bias force (gravity, Coriolis) to arm/torso commands
  double mimic_solref_timeconst = 0.004;  // s, stiffness of the finger coupling constraints
};

struct ContactOptions {
  double friction = 1.0;            // sliding
  double torsional_friction = 0.02;
  double rolling_friction = 0.0001;
  int finger_condim = 4;            // torsional friction at the fingertips holds objects
  int condim = 3;
  double solref_timeconst = 0.004;  // s
  double solref_dampratio = 1.0;
  double margin = 0.0;
};

struct TableOptions {
  bool enabled = true;
  double height = 0.80;     // m, top surface above the floor
  double front_x = 0.55;    // m, near edge in front of the pelvis (world x)
  double depth = 0.80;      // m, along x
  double width = 1.40;      // m, along y
  double thickness = 0.04;
};

// Hand postures: posture name -> (actuated joint -> fraction of its range, 0 = lower, 1 = upper).
// Joints a posture does not name go to 0. "open" must exist.
using HandPostures = std::map<std::string, std::map<std::string, double>>;

struct HandOptions {
  HandPostures left = {
      {"open", {}},
      {"power", {{"left_hand_motor_finger1", 0.9}, {"left_hand_motor_finger2", 0.9},
                 {"left_hand_motor_finger3", 0.9}, {"left_hand_motor_thumb", 0.9}}},
      {"pinch", {{"left_hand_motor_finger1", 0.7}, {"left_hand_motor_thumb", 0.7}}}};
  HandPostures right = {
      {"open", {}},
      {"power", {{"right_hand_Thumb_Flexion", 0.85}, {"right_hand_Thumb_Opposition", 0.9},
                 {"right_hand_Index_Finger_Proximal", 0.9}, {"right_hand_Index_Finger_Distal", 0.9},
                 {"right_hand_Middle_Finger_Proximal", 0.9}, {"right_hand_Middle_Finger_Distal", 0.9},
                 {"right_hand_Ring_Finger", 0.9}, {"right_hand_Pinky", 0.9}, {"right_hand_Finger_Spread", 0.4}}},
      {"pistol", {{"right_hand_Thumb_Flexion", 0.85}, {"right_hand_Thumb_Opposition", 0.9},
                  {"right_hand_Index_Finger_Proximal", 0.45}, {"right_hand_Index_Finger_Distal", 0.3},
                  {"right_hand_Middle_Finger_Proximal", 0.9}, {"right_hand_Middle_Finger_Distal", 0.9},
                  {"right_hand_Ring_Finger", 0.9}, {"right_hand_Pinky", 0.9}, {"right_hand_Finger_Spread", 0.4}}},
      {"pinch", {{"right_hand_Thumb_Flexion", 0.6}, {"right_hand_Thumb_Opposition", 1.0},
                 {"right_hand_Index_Finger_Proximal", 0.6}, {"right_hand_Index_Finger_Distal", 0.5}}}};
  double close_time = 0.8;    // s to ramp from the current to the target posture
  double settle_time = 0.4;   // s after the ramp
  double blocked_error = 0.05;  // rad: a finger this far from its target stopped on contact
};

// Execution of trajectories by the simulated robot.
struct ExecutionOptions {
  double start_tolerance = 0.05;   // rad: the trajectory's start must match the current state
  double abort_error = 0.25;       // rad: tracking worse than this aborts (a collision)
  double settle_time = 0.25;       // s held at the goal before the result is measured
  double velocity_margin = 1.05;   // accepted fraction of the URDF velocity limits
};

struct SimOptions {
  std::string urdf = "centauro/centauro_upper_body.urdf";  // relative to the models directory
  PhysicsOptions physics;
  ActuatorOptions actuators;
  ContactOptions contacts;
  TableOptions table;
  HandOptions hands;
  ExecutionOptions execution;
  robot::CameraIntrinsics kinect;
  KinectNoiseOptions kinect_noise;
  std::string kinect_frame = "kinect2_depth_optical_frame";
  // Link whose subtree is the left / right arm (collision groups, actuator groups).
  std::string left_arm_root = "arm1_1";
  std::string right_arm_root = "arm2_1";
  // Link whose subtree is the hand (its joints are hand joints, not arm joints).
  std::string left_hand_root = "arm1_8";
  std::string right_hand_root = "right_hand_camera_link";
  std::string torso_joint = "torso_yaw";
  // Start configuration (joint name -> rad); arms below the table top, hands open.
  // Found by a search over mirrored arm poses: palms 0.19 m under the table top and 0.11 m
  // before its edge, fingers forward, elbows at the sides, every joint 0.4 rad inside its limits.
  std::map<std::string, double> home = {
      {"j_arm1_1", 0.35}, {"j_arm1_2", -0.43}, {"j_arm1_3", 1.29},  {"j_arm1_4", -0.77},
      {"j_arm1_5", -1.68}, {"j_arm1_6", -1.13}, {"j_arm1_7", -0.04}, {"j_arm2_1", -0.35},
      {"j_arm2_2", 0.43},  {"j_arm2_3", -1.29}, {"j_arm2_4", 0.77},  {"j_arm2_5", 1.68},
      {"j_arm2_6", 1.13},  {"j_arm2_7", 0.04}};
};

// Reads YAML; fields not given keep their defaults. Throws std::runtime_error naming the file
// and the offending key (unknown keys are errors, so typos never pass silently).
SimOptions loadSimOptions(const std::string& path);
using dualpick::modelsDirectory;  // dualpick/core/model_paths.h
using dualpick::resolveModelPath;

}  // namespace dualpick::sim
