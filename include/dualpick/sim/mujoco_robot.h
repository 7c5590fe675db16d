// MujocoRobot: the RobotInterface of Centauro's upper body simulated in MuJoCo, with its
// Kinect v2 rendered off-screen. Owns its model and data; not thread-safe (one caller).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick/robot/robot_interface.h"
#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/robot_layout.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::sim {

class SimKinect;
struct ViewCamera;

// A world compiled once (its MJCF written and parsed, its meshes' hulls built), for any number
// of robots: each copies the model (MujocoRobot sets force limits in its copy), which costs a
// small fraction of writing and compiling the world for every trial. Immutable; share freely.
struct CompiledWorld {
  SimOptions options;
  kinematics::RobotModel robot;
  RobotLayout layout;
  std::string mjcf;
  ModelPtr model;
  // The world of options.urdf (relative to the models directory) plus `extra_worldbody` MJCF
  // (objects) and `extra_assets`. Throws std::runtime_error naming the bad file or option.
  static std::shared_ptr<const CompiledWorld> compile(const SimOptions& options, const std::string& extra_worldbody = "",
                                                      const std::string& extra_assets = "");
};

class MujocoRobot final : public robot::RobotInterface {
 public:
  // Builds the world from options.urdf (relative to the models directory) plus
  // `extra_worldbody` MJCF (objects). Throws std::runtime_error naming the bad file or option.
  explicit MujocoRobot(const SimOptions& options, const std::string& extra_worldbody = "",
                       const std::string& extra_assets = "");
  // A robot in a copy of `world`, its Kinect's noise (seed included) set to `kinect_noise`.
  MujocoRobot(std::shared_ptr<const CompiledWorld> world, const KinectNoiseOptions& kinect_noise);
  ~MujocoRobot() override;
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  // RobotInterface
  robot::JointState jointState() const override;
  robot::ExecutionResult execute(const robot::JointTrajectory& trajectory) override;
  std::vector<std::string> handPostures(robot::Arm arm) const override;
  robot::HandResult openHand(robot::Arm arm) override;
  robot::HandResult closeHand(robot::Arm arm, const std::string& posture, double force_limit) override;
  robot::HandState handState(robot::Arm arm) const override;
  using robot::RobotInterface::captureRgbd;
  robot::FrameResult captureRgbd(const robot::CaptureRequest& request) override;
  double now() const override;

  // An RGB image of the scene from a named or free camera (videos); throws on GL failure.
  std::vector<std::uint8_t> renderView(int width, int height, const ViewCamera& view);

  // Simulation access.
  void reset();  // home configuration, hands open, time 0; clears a fault
  // Advances `steps` physics steps holding the current targets. Throws MujocoError on a MuJoCo
  // error (the robot is faulted: its commands fail until reset()).
  void step(int steps = 1);
  // Why the simulation stopped (a MuJoCo error during a command or step); empty when sound.
  const std::string& fault() const { return fault_; }
  // Called after every physics step whose time crosses a multiple of `period` (video frames).
  void setObserver(double period, std::function<void(const mjModel*, const mjData*)> observer);
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  mjData* mutableData() { return data_.get(); }
  const kinematics::RobotModel& robotModel() const { return robot_; }
  const RobotLayout& layout() const { return layout_; }
  const SimOptions& options() const { return options_; }
  const std::string& mjcf() const { return world_->mjcf; }
  // Puts the body of a free joint at T_world_body, at rest (a world compiled once, its objects
  // placed per trial); throws std::invalid_argument naming a body that has no free joint.
  void placeFreeBody(const std::string& body, const Eigen::Isometry3d& T_world_body);
  // Base (pelvis) frame in the world: the frame of every pose the interface reports.
  Eigen::Isometry3d T_world_base() const;
  // All robot coordinates (RobotModel order, mimic joints included): input to core kinematics.
  Eigen::VectorXd robotPositions() const;
  // Active contacts of the whole world in the current state (tests and benchmarks).
  int contactCount() const;
  // Streams servo targets (any actuated joint, hands included) without stepping; throws
  // std::invalid_argument naming a joint that has no servo.
  void setTargets(const std::vector<std::string>& joints, const Eigen::VectorXd& q);
  // Sets the joint targets and positions of named joints at once (no dynamics): test set-up.
  void teleport(const std::vector<std::string>& joints, const Eigen::VectorXd& q);

 private:
  struct Servo {
    int joint = -1;         // index into robot_.joints()
    int actuator = -1;
    int qpos = -1, dof = -1;
    double kp = 0, kv = 0;  // kv: the joint's damping
    double target = 0, target_velocity = 0, target_acceleration = 0;
    bool feedforward = false;
  };
  std::vector<int> handServos(robot::Arm arm) const;
  std::string robotContacts() const;  // e.g. "contacts: arm1_7-drill"; "no robot contact"

  robot::ExecutionResult track(const robot::JointTrajectory& trajectory);  // execute() unguarded
  void applyControls();
  void stepOnce();
  SimKinect& kinect();
  robot::HandResult moveHand(robot::Arm arm, const std::map<std::string, double>& fractions, double force_limit);

  std::shared_ptr<const CompiledWorld> world_;
  SimOptions options_;
  kinematics::RobotModel robot_;
  RobotLayout layout_;
  ModelPtr model_;
  DataPtr data_;
  std::vector<Servo> servos_;
  std::vector<int> coord_qpos_, coord_dof_;  // per RobotModel coordinate
  std::vector<bool> body_is_robot_;
  std::vector<mjtNum> qacc_ref_, qfrc_inertia_;  // scratch for the inertial feed-forward
  std::vector<int> body_hand_;  // per body: -1, or the robot::Arm of the hand it belongs to
  std::unique_ptr<SimKinect> kinect_;
  int base_body_ = -1;
  double observer_period_ = 0.0, next_observation_ = 0.0;
  std::function<void(const mjModel*, const mjData*)> observer_;
  std::string fault_;
};

}  // namespace dualpick::sim
