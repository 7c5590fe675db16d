// FloatingHand: one robot hand alone, as in RA-L 2018's grasp learning (arm-agnostic): the
// hand's subtree of the robot URDF with the robot's finger joints, couplings, actuators and
// contact parameters, on a free body welded to a mocap target, and one object under gravity on
// a table. It executes a grasping motion (pre-grasp -> grasp -> close -> lift -> hold) and
// checks the grasp physically: held (lifted with the hand, no slip) and functional (a trigger
// depressed by the index finger closing further; a handle closed round from both sides).
// FloatingHandWorld is compiled once per object and hand and shared read-only; a FloatingHand
// owns its copy of the model and its mjData: one per thread.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick/core/objects/object_instance.h"
#include "dualpick/robot/robot_interface.h"
#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/robot_layout.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::sim {

class SimKinect;

// A grasping motion of one hand: its palm frame (x palm normal, z fingers) in the object frame.
struct GraspMotion {
  Eigen::Isometry3d T_object_pregrasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_object_grasp = Eigen::Isometry3d::Identity();
  std::string posture = "power";  // a posture of the hand (SimOptions::hands)
  // The hand's shape on the approach (a posture, e.g. the thumb already opposed so that it passes
  // under a drill's body); it is checked for collision as the open hand is.
  std::string preshape = "open";
  // The function the grasp serves: pulling the object's trigger with the index finger, or else
  // closing round the functional region (objects::FunctionalRegion::name) named here; neither:
  // the grasp is never functional.
  bool trigger = false;
  std::string region;
};

struct FloatingHandOptions {
  robot::Arm hand = robot::Arm::kRight;
  double weld_timeconst = 0.01;  // s, the weld of the hand to its mocap target
  double settle_time = 0.1;      // s the object rests before the motion starts
  double approach_time = 0.5;    // s from pre-grasp to grasp
  double lift = 0.10;            // m
  double lift_time = 0.5;        // s
  double hold_time = 2.0;        // s
  // Held: at the end of the hold the object is up by at least this share of the lift, a hand link
  // touches it, and over the hold its origin moved in the hand by less than max_slip (sliding
  // out). How much it turned in the hand is no criterion (a bottle held by its neck swings):
  // that and the slip rank the held grasps (score()).
  double min_lift_fraction = 0.8;
  double max_slip = 0.05;        // m
  // Collision before the motion: the open hand at the pre-grasp, or on the way to the grasp,
  // deeper than this into the object or the table (checked without dynamics).
  double max_penetration = 0.004;  // m
  int approach_checks = 5;         // poses checked between pre-grasp and grasp
  // The trigger test: with the object held, these joints (fraction of their range; the others
  // keep the posture) close over trigger_time; functional when a trigger moved by at least
  // min_trigger_travel of its travel and the object is still held.
  std::map<std::string, double> trigger_posture = {{"right_hand_Index_Finger_Proximal", 1.0},
                                                   {"right_hand_Index_Finger_Distal", 1.0}};
  double trigger_time = 0.5;       // s
  double trigger_settle = 0.3;     // s
  double min_trigger_travel = 0.5;
  // A handle (objects without triggers): the grasp's functional region touched by the hand
  // within region_margin, with contact normals at least handle_min_angle apart (both sides).
  double region_margin = 0.015;    // m
  double handle_min_angle = 2.0;   // rad
};

// How one execution ended; kHeld and kFunctional are successes. kFaulted: MuJoCo raised a fatal
// error (sim/mujoco_errors.h) during it; the reason holds its message and the next execution
// starts afresh.
enum class GraspOutcome { kCollided, kNotLifted, kSlipped, kHeld, kFunctional, kFaulted };
constexpr int kGraspOutcomeCount = 6;  // GraspOutcome's values (counters indexed by them)
const char* toString(GraspOutcome outcome);

struct FloatingHandResult {
  GraspOutcome outcome = GraspOutcome::kCollided;
  std::string reason;               // why not functional, when not
  bool held = false, functional = false;
  double penetration = 0.0;         // m, deepest open-hand contact before the motion
  double lift = 0.0;                // m the object rose
  double slip = 0.0;                // m, the object's motion in the hand over the hold
  double slip_angle = 0.0;          // rad
  double trigger_travel = -1.0;     // share of the travel the trigger moved; -1: no trigger
  double min_trigger_travel = 0.5;  // the run's FloatingHandOptions::min_trigger_travel
  double sim_time = 0.0;            // s simulated
  // A score for ranking functional grasps (higher is better): 1 minus the slip relative to
  // kSlipScale and the turn relative to kTurnScale, plus the trigger travel beyond the minimum.
  static constexpr double kSlipScale = 0.02, kTurnScale = 0.2;  // m, rad
  double score() const;
};

struct FloatingHandWorld {
  SimOptions sim;
  FloatingHandOptions options;
  objects::ObjectInstance instance;
  kinematics::RobotModel robot;
  RobotLayout layout;
  std::string mjcf;
  ModelPtr model;
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();  // the object at rest on the table
  Eigen::Isometry3d T_palm_mount = Eigen::Isometry3d::Identity();    // the welded body in the palm frame
  // The hand of `options.hand` and `instance` on a table (top at z = 0, the object at the origin)
  // and a Kinect-like camera "kinect2" 1 m from it. Throws std::runtime_error naming the
  // instance or the option that does not compile.
  static std::shared_ptr<const FloatingHandWorld> compile(const objects::ObjectInstance& instance,
                                                          const SimOptions& sim = {},
                                                          const FloatingHandOptions& options = {});
};

class FloatingHand {
 public:
  explicit FloatingHand(std::shared_ptr<const FloatingHandWorld> world);
  ~FloatingHand();
  FloatingHand(const FloatingHand&) = delete;
  FloatingHand& operator=(const FloatingHand&) = delete;

  // Runs `motion` from a fresh state (object at rest, hand open at the pre-grasp). Throws
  // std::invalid_argument naming an unknown posture.
  FloatingHandResult execute(const GraspMotion& motion);
  // The deepest contact of the hand in posture `shape` (default open) at palm pose T_object_palm
  // with the object or table (m, >= 0; 0: none), from a fresh state, without dynamics. Throws
  // std::invalid_argument naming an unknown posture.
  double penetration(const Eigen::Isometry3d& T_object_palm, const std::string& shape = "open");
  // An RGB picture of the current state (row 0 at the top), looking at the object from
  // `azimuth` degrees (MuJoCo's free camera). Throws std::runtime_error when GL fails.
  std::vector<std::uint8_t> render(int width, int height, double azimuth = 225.0);

  // Called at the end of each stage of execute() ("grasp", "closed", "lifted", "held",
  // "trigger"), e.g. to render it; empty: nothing is called.
  void setObserver(std::function<void(const char* stage)> observer) { observer_ = std::move(observer); }

  const mjData* data() const { return data_.get(); }
  const FloatingHandWorld& world() const { return *world_; }

 private:
  // A fresh state: the object at rest, the hand at T_object_palm in `shape` (fractions of the
  // actuated joints' ranges, the coupled joints following), without dynamics.
  void reset(const Eigen::Isometry3d& T_object_palm, const std::map<std::string, double>& shape = {});
  const std::map<std::string, double>& posture(const std::string& name) const;
  void placeHand(const Eigen::Isometry3d& T_object_palm, bool teleport);
  void setPosture(const std::map<std::string, double>& fractions, double blend);
  void step(int steps);
  // m, the deepest contact of the hand with the object or the table (0: none).
  double deepestHandContact() const;
  // Contacts of the hand with the object: (point, normal from the hand into the object), object frame.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> handObjectContacts() const;
  Eigen::Isometry3d bodyPose(int body) const;

  std::shared_ptr<const FloatingHandWorld> world_;
  ModelPtr model_;
  DataPtr data_;
  int object_body_ = -1, mount_body_ = -1, mount_qpos_ = -1, object_qpos_ = -1, mocap_ = -1;
  std::vector<bool> is_hand_;                          // per body: part of the hand (mount included)
  std::vector<int> actuators_;                         // the hand's, in layout order
  std::vector<double> lower_, upper_, start_, goal_;   // per actuator
  std::vector<std::string> joint_names_;               // per actuator
  std::vector<int> joint_qpos_;                        // per actuator
  FloatingHandResult run(const GraspMotion& motion);  // execute without the fault guard
  struct Coupled { int qpos, master; double offset, multiplier; };  // master: an actuator index
  std::vector<Coupled> coupled_;
  std::vector<int> trigger_qpos_;                      // per instance trigger
  std::unique_ptr<SimKinect> camera_;
  std::function<void(const char* stage)> observer_;
};

}  // namespace dualpick::sim
