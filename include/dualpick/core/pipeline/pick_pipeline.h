// The pick loop (DESIGN.md): frame -> detection (segmentation, cloud, pose) -> shape
// registration -> per-arm pre-grasp and grasp poses -> IK -> STOMP-New to both pre-grasps ->
// approach -> close both hands -> lift with the closure constraint -> hold. Runs on any
// robot::RobotInterface; each stage is timed and reported, the first failing stage ends the
// trial with its reason. Whether the object was lifted is the caller's to judge (the
// simulation knows the object's pose, sim/pick_check.h; on the real robot an operator or a
// sensor). Not thread-safe: one pipeline per robot.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/inverse_kinematics.h"
#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick/core/perception/template_yaw.h"
#include "dualpick/core/perception/free_space.h"
#include "dualpick/core/pipeline/object_detector.h"
#include "dualpick/core/planning/planners.h"
#include "dualpick/core/shape/registration.h"
#include "dualpick/core/shape/shape_space.h"
#include "dualpick/robot/robot_interface.h"

namespace dualpick::pipeline {

// The stages in loop order; names come from toString.
enum class Stage { kCapture, kSegmentation, kCloud, kPose, kGrasp, kIk, kTrajectory, kApproach, kGrasping, kLift, kHold };
const char* toString(Stage stage);
inline constexpr Stage kAllStages[] = {Stage::kCapture,    Stage::kSegmentation, Stage::kCloud,    Stage::kPose,
                                       Stage::kGrasp,      Stage::kIk,           Stage::kTrajectory, Stage::kApproach,
                                       Stage::kGrasping,   Stage::kLift,         Stage::kHold};

struct StageReport {
  Stage stage = Stage::kCapture;
  bool ok = false;
  double time_s = 0.0;  // wall clock of the stage (execution stages: including the motion)
  std::string reason;   // empty when ok
};

struct PickOptions {
  // The link whose frame is the robot interface's base frame (frames, grasps, the table are in
  // it); the model's root (IK, planning) may sit elsewhere (the URDF's "world").
  std::string base_link = "pelvis";
  std::string detector = "tabletop";   // registry name (object_detector.h)
  DetectorOptions detection;
  // The detector's yaw is chosen again on the shape space's canonical cloud (perception/template_yaw.h)
  // unless the request gives the pose.
  perception::TemplateYawOptions template_yaw;
  shape::RegistrationOptions registration;
  // When registration starts from the detector's pose (no prior in the request), it is also run
  // from that pose turned half round, and the turned one is kept when the share of its
  // reconstruction the camera saw through (perception/free_space.h) is below half_turn_ratio
  // times the first one's. Why: the template fit of a partial view can take a can's front for
  // its back (training cans on the table: 5 of 72 trials).
  bool half_turn_check = true;
  double half_turn_ratio = 0.7;
  // When the kept pose's grasps have no configuration, the other one's are tried if the camera
  // saw through its reconstruction at most this many times as much (<= 0: never): a front the
  // view does not tell from the back is picked as the arms can reach it.
  double half_turn_fallback_ratio = 1.5;
  perception::FreeSpaceOptions free_space;
  // With registration.free_space_weight > 0, registration pulls the model points the camera saw
  // through towards space it did not show empty (shape/registration.h, perception::freeSpacePull).
  // Why: the Kinect returns nothing nearer than 0.5 m, so over most of the table region a can's
  // top handle is out of the depth image, and the field alone places it 2-7 cm off.
  perception::FreeSpacePullOptions free_space_pull_options;
  // With registration.unseen_weight > 0, registration pulls the model onto the sight lines of the
  // object's pixels without depth (perception::unseenRays): the same top handle, where the
  // colour image shows it.
  perception::UnseenRayOptions unseen_rays;
  // Grasp poses to 1 mm / 5 mrad, not the solver's default 0.1 mm / 1 mrad: the transferred
  // poses are good to a few mm and the guarded approach stops on contact anyway, while the tight
  // default refuses reachable cans that it gets within only a few tenths of a millimetre.
  kinematics::IkOptions ik{1e-3, 5e-3};
  int ik_collision_retries = 20;       // IK solves from random configurations when one collides
  // m, rad: the largest step of a hand along a straight motion (pre-grasp to grasp, the lift)
  // whose IK follows the line from the configuration before.
  std::array<double, 2> follow_step = {0.02, 0.1};
  // A hand holding a bar holds it as well turned about the bar's axis. When the transferred
  // poses have no collision-free configuration, the IK turns the hands (pre-grasp and grasp
  // together) by these angles about their bars, the pairs in order of the total turn; the
  // first angle should be 0 (the poses as given). Why: a drill's grip or a can's handle held
  // from the side at yaw +-0.25 rad put the elbow into the pelvis on every arm branch, while
  // 0.2-0.4 rad about the bar frees it.
  std::vector<double> bar_rolls = {0.0, 0.2, -0.2, 0.4, -0.4};  // rad
  // When the IK finds no configuration with the torso where it is, it tries the torso turned to
  // each of these positions (rad of torso_joint, nearest first; empty: the torso stays), the arms
  // where they are; the turn is executed before the reach, after a collision check along it.
  // Why: to one side of the table one arm's pre-grasp is out of its reach while the other has
  // room to spare (bench reach).
  std::vector<double> torso_yaws;
  std::string torso_joint = "torso_yaw";
  int torso_checks = 10;  // configurations checked for collision along the torso's turn
  // m: the radius assumed for a bar the registration did not fit (its axis lies this far behind
  // the palm contact along the palm normal; the categories' bars are 1-2 cm).
  double nominal_bar_radius = 0.015;
  // m per hand (left, right): the approach goes on this far past the transferred grasp along the
  // hand's approach (the HERI's fingers, the SVH's palm normal; the bar's axis point moves back
  // with it). Why: an SVH grasp whose bar is not refined stops 9-14 mm short of a can's rear
  // handle along the palm normal in the views where it closes on nothing; pushing on a bar held
  // right moves the object along the other hand's bar.
  std::array<double, 2> press = {0.0, 0.01};
  std::string planner = "stomp_new";   // registry name (planners.h)
  planning::PlanningOptions planning;
  planning::PlannerConfig planner_config;
  double planning_time_limit_s = 5.0;
  double approach_speed = 0.2;         // fraction of the velocity limits for approach and lift
  std::string posture = "power";       // hand posture of both hands
  double force_limit = 0.6;            // fraction of the finger actuators' maximum
  double lift_height = 0.15;           // m, both hands straight up, closure kept
  double hold_time = 2.0;              // s held at the top
  // Obstacles of the reach: the table as a box (its top at detection.table.top_z), and the
  // reconstructed object as spheres of this radius on a subset of its points.
  double table_thickness = 0.04;
  double object_sphere_radius = 0.01;
  int object_spheres = 80;
};

// Where the hands go: the control poses and, per hand, its bar's axis (a point of it in the
// grasp frame; the axis runs along the frame's y), about which the IK may turn the hand
// (PickOptions::bar_rolls).
struct GraspTargets {
  shape::ControlPoses poses;  // base frame
  std::array<Eigen::Vector3d, 2> bar_axis_point = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // left, right
};
// The targets of a registration: its control poses; the bar axes behind its palm contacts by the
// fitted radius where the bar was refined, else by nominal_bar_radius.
GraspTargets graspTargets(const shape::RegistrationResult& registration, double nominal_bar_radius);
// The grasps moved on by press[hand] (left, right) along each hand's approach (the HERI's
// fingers, the SVH's palm normal: objects::barGrasp), their bar axis points back by as much
// (PickOptions::press).
GraspTargets pressed(GraspTargets targets, const std::array<double, 2>& press);

// What the loop is told about the trial beyond the frame.
struct PickRequest {
  std::string category;
  // The D6.4 protocol gives registration a pose (the true one with yaw noise): when set, it
  // replaces the detector's pose as registration's start (the detector still finds the points).
  std::optional<Eigen::Isometry3d> T_base_object_prior;
  // Ablation: these control poses (base frame) replace the transferred ones after registration
  // (ground truth in the simulation: separates grasp-transfer error from the rest of the loop).
  std::optional<GraspTargets> oracle_grasps;
  // Called as each stage starts (videos label their frames with it); may be empty.
  std::function<void(Stage)> on_stage;
};

struct PickResult {
  bool completed = false;  // every stage ran and succeeded (lift and hold executed)
  std::optional<Stage> failed_stage;
  std::string reason;
  std::vector<StageReport> stages;
  // Component times (the seed's Table 3): segmentation; pose = cloud + pose; grasp =
  // registration + transfer + IK; trajectory = the planning to the pre-grasps; pipeline =
  // perception to trajectory.
  std::map<std::string, double> times_s;
  Detection detection;
  shape::RegistrationResult registration;
  Eigen::VectorXd q_pregrasp, q_grasp, q_lift;  // over the planned arm joints
  std::array<double, 2> grasp_roll = {0.0, 0.0};  // rad the IK turned each hand about its bar (left, right)
  double torso_turn = 0.0;  // rad the torso turned before the reach (PickOptions::torso_yaws)
  // PickOptions::half_turn_check: the share of each reconstruction's points the camera saw
  // through (as registered, turned half round; -1: not checked), and whether the turned one won.
  std::array<double, 2> free_space = {-1.0, -1.0};
  bool half_turned = false;
  bool turned_for_reach = false;  // the other pose was taken because only its grasps were reachable
};

// Borrowed models; all must outlive the pipeline.
struct PickModels {
  const kinematics::RobotModel* robot = nullptr;
  std::map<std::string, const shape::ShapeSpaceModel*> shape_spaces;  // by category
};

// Runs one pick. Throws std::invalid_argument for options naming an unknown detector or
// planner, or a category without a shape space; failures of the stages come back in the result.
PickResult runPick(robot::RobotInterface& robot, const PickModels& models, const PickRequest& request,
                   const PickOptions& options);

// The IK stage: collision-free configurations (self and table) at both pre-grasps (from q_now,
// all model coordinates), the grasps (from there) and the grasps raised by lift_height, over
// plannedJoints(), for the targets as given or turned about their bars (options.bar_rolls),
// with the torso where it is or else turned (options.torso_yaws); `failure` names the first
// pose without one for the targets as given (empty on success).
struct GraspConfigurations {
  std::string failure;
  Eigen::VectorXd q_pregrasp, q_grasp, q_lift;
  Eigen::VectorXd q_start;  // all model coordinates: q_now, with the torso turned by torso_turn
  double torso_turn = 0.0;  // rad
  std::array<double, 2> roll = {0.0, 0.0};  // rad each hand was turned about its bar (left, right)
  shape::ControlPoses poses;                // the control poses reached (base frame), turned by `roll`
};
// `scene_obstacles`: what else stands on the table (Detection::obstacle_points_base).
GraspConfigurations solveGraspIk(const kinematics::RobotModel& model, const GraspTargets& targets,
                                 const Eigen::VectorXd& q_now, const PickOptions& options,
                                 const Eigen::MatrixXd& scene_obstacles = Eigen::MatrixXd(0, 3));
// `pose` turned by `angle` about the bar of a hand at `grasp` (the axis through
// grasp * axis_point along grasp's y).
Eigen::Isometry3d turnedAboutBar(const Eigen::Isometry3d& pose, const Eigen::Isometry3d& grasp,
                                 const Eigen::Vector3d& axis_point, double angle);
// `options` with the category's bar refinement per hand: wider search, radius range, end anchor
// (objects::Category::bar_wide_search, bar_radius, bar_end_anchor); throws
// std::invalid_argument for an unknown category.
shape::RegistrationOptions forCategory(shape::RegistrationOptions options, const std::string& category);
// The joints the loop plans and commands (both arms).
const std::vector<std::string>& plannedJoints();

// The execution half of the loop, from the robot standing at result.q_pregrasp (over the
// planned arm joints, as result.q_grasp): the guarded approach to q_grasp, both hands closed,
// the closure lift and the hold. Appends those stages to `result` (sets completed, or the
// failed stage). runPick ends with it; benchmarks of grasp execution start with it.
void executeGrasp(robot::RobotInterface& robot, const kinematics::RobotModel& model, const PickOptions& options,
                  PickResult& result, const std::function<void(Stage)>& on_stage = {});

}  // namespace dualpick::pipeline
