// The simulated world of one pick trial: the robot, the object on the table at the scenario's
// pose, settled; the truth the checks compare with; and the pick options fitted to this world
// (the table in the base frame, seeds). Shared by `dualpick run` and the grasp-execution bench.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "commands/distractors.h"
#include "commands/scenario.h"
#include "dualpick/core/objects/object_instance.h"
#include "dualpick/core/pipeline/pick_pipeline.h"
#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/sim_kinect.h"
#include "dualpick/sim/video_recorder.h"

namespace dualpick::eval {

inline constexpr const char* kTargetBody = "target";
inline constexpr const char* kDistractorBody = "distractor_";  // + its index

struct TrialWorld {
  std::unique_ptr<sim::MujocoRobot> robot;
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();  // truth after settling
  double rest_z = 0.0;         // m, the object's origin height in the world after settling
  pipeline::PickOptions pick;  // the scenario's, with this world's table and `seed`
  std::vector<Distractor> distractors;  // bodies kDistractorBody<k>, settled as the object
  std::vector<Eigen::Vector3d> distractor_rest;  // their origins in the world after settling
};

// The scenario's shape-space model file (default models/shape_spaces/<category>.json).
std::string shapeSpacePath(const Scenario& scenario);
// The instances of the scenario's split it names (all when it names none); throws naming
// `scenario_path` when none is left.
std::vector<objects::ObjectInstance> scenarioInstances(const Scenario& scenario, const std::string& scenario_path);

// Throws std::runtime_error naming `scenario_path` and the key when a placement of the
// scenario (its fixed (x, y), or its region's corners) is off the table top of `sim_options`
// (or the world has no table).
void checkPlacements(const Scenario& scenario, const sim::SimOptions& sim_options, const std::string& scenario_path);

// Throws std::runtime_error naming `scenario_path` and the key when a placement (the fixed
// (x, y), or points over the region) is beyond what either hand of `model` could reach at any
// torso angle (kinematics/reach.h), allowing for the largest of `instances` and a hand's
// standoff from the surface it grasps.
void checkReach(const Scenario& scenario, const sim::SimOptions& sim_options, const kinematics::RobotModel& model,
                const std::vector<objects::ObjectInstance>& instances, const std::string& scenario_path);

// The tighter check, with the loop's own IK (pipeline::solveGraspIk: pre-grasps, grasps and lift,
// collision-free, with the scenario's torso turns and turns about the bars) on the true grasps of
// the scenario's generated instances at the placement. Throws std::runtime_error naming
// `scenario_path` and the key when a fixed cell (one of `yaws`) is reached for none of the first
// kReachCheckInstances instances, or a region at none of its centre and corners (its middle yaw)
// for none of the first two. Real meshes have no true grasps: nothing is checked for them.
inline constexpr int kReachCheckInstances = 3;
void checkGraspReach(const Scenario& scenario, const sim::SimOptions& sim_options, const kinematics::RobotModel& model,
                     const std::vector<objects::ObjectInstance>& instances, const std::string& scenario_path);

// The scenario's pick options for a robot whose base stands at T_world_base in the world the
// sim options describe: the table in the base frame, the planner's and IK's seeds, the
// network's weights file. The same for the simulation and for the real robot (whose world the
// scenario's sim options must then describe).
pipeline::PickOptions pickOptionsFor(const Scenario& scenario, const sim::SimOptions& sim_options,
                                     const Eigen::Isometry3d& T_world_base, unsigned seed);

// A batch's worlds, one per instance, compiled on first use with the object at the scenario's
// first placement, and placed per trial: every trial of an instance is the same whichever
// trial (or thread) compiled its world. For one scenario and sim options. Thread-safe.
class WorldCache {
 public:
  // `scenario_path` names the scenario in errors.
  WorldCache(const Scenario& scenario, const sim::SimOptions& sim_options, std::string scenario_path = "")
      : scenario_(scenario), sim_options_(sim_options), path_(std::move(scenario_path)) {}
  std::shared_ptr<const sim::CompiledWorld> world(const objects::ObjectInstance& instance);
  // A world of its own for a trial with clutter: the object at `placement` and the distractors
  // at theirs (not cached: every trial's clutter differs).
  std::shared_ptr<const sim::CompiledWorld> world(const objects::ObjectInstance& instance, const Placement& placement,
                                                  const std::vector<Distractor>& distractors) const;
  const Scenario& scenario() const { return scenario_; }
  const sim::SimOptions& simOptions() const { return sim_options_; }
  const std::string& scenarioPath() const { return path_; }

 private:
  const Scenario& scenario_;
  const sim::SimOptions& sim_options_;
  std::string path_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const sim::CompiledWorld>> worlds_;  // by instance name
};

// The world of `instance` at `placement` on the table, with the scenario's distractors of this
// trial round it, after settle_time.
TrialWorld makeTrialWorld(WorldCache& worlds, const objects::ObjectInstance& instance, const Placement& placement,
                          unsigned seed);

// An mp4 of a trial from a scene camera beside the table, 30 fps of simulated time, each frame
// labelled (the running stage). Detaches from the robot when destroyed; finish() writes it.
// The camera looks at lookat_world from `distance` (m) at `azimuth` (deg, MuJoCo's free camera).
class TrialVideo {
 public:
  TrialVideo(sim::MujocoRobot& robot, const std::string& path, const Eigen::Vector3d& lookat_world,
             double distance = 1.6, double azimuth = 150.0);
  ~TrialVideo();
  TrialVideo(const TrialVideo&) = delete;
  TrialVideo& operator=(const TrialVideo&) = delete;
  void setLabel(const std::string& label) { view_.label = label; }
  void finish();

 private:
  sim::MujocoRobot& robot_;
  std::unique_ptr<sim::VideoRecorder> recorder_;
  sim::ViewCamera view_;
};

// The instance's ground-truth control poses in the base frame.
shape::ControlPoses trueControlPoses(const objects::ObjectInstance& instance, const Eigen::Isometry3d& T_base_object);
// The true control poses as IK targets; the bars' axes behind the palm contacts by
// nominal_bar_radius, as for a registration that did not fit the bars.
pipeline::GraspTargets trueGraspTargets(const objects::ObjectInstance& instance, const Eigen::Isometry3d& T_base_object,
                                        double nominal_bar_radius);
// The loop's IK stage on the instance's true grasps in the trial's world (pressed as the pick
// presses them), from the robot's current configuration.
pipeline::GraspConfigurations trueGraspIk(const kinematics::RobotModel& model, const TrialWorld& world,
                                          const objects::ObjectInstance& instance);

}  // namespace dualpick::eval
