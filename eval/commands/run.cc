// dualpick run SCENARIO: the pick trials of a scenario in the simulation (or on the real robot
// with --backend ros: then nobody knows the object's pose, and success is the robot's own
// account, runRobotTrial).
// Each trial builds the world with the object at its pose, lets it settle, runs the pick loop
// (core/pipeline) and judges the result (sim/pick_check.h); one JSON line per trial is appended
// to DIR/trials.jsonl as it finishes.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "commands/commands.h"
#include "commands/bar_lift.h"
#include "commands/common.h"
#include "commands/robot_backends.h"
#include "commands/scenario.h"
#include "commands/trajopt_protocols.h"
#include "commands/trial_world.h"
#include "run/batch.h"
#include "run/shard.h"
#include "run/trial_record.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/planning/planners.h"
#include "dualpick/core/shape/shape_space.h"
#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/offscreen_context.h"
#include "dualpick/sim/pick_check.h"
#include "dualpick/sim/sim_kinect.h"

namespace dualpick::eval {
namespace {

// What a trial works on: an instance at one of the scenario's yaws (task pick), or one problem
// of the plan protocol (task plan; instance null, orientation -1).
struct Cell {
  const objects::ObjectInstance* instance;
  int orientation;  // index into Scenario::yaws
  int problem = -1;  // index into ProtocolSetup::problems
};

// The seed of trial k: a fixed mix of the scenario seed and k (same scenario and seed -> same trials).
unsigned trialSeed(unsigned seed, int trial) {
  std::seed_seq seq{seed, static_cast<unsigned>(trial), 0x5eedu};
  unsigned out = 0;
  seq.generate(&out, &out + 1);
  return out;
}

// m:ss
std::string clock(double seconds) {
  const auto s = static_cast<long long>(std::lround(std::max(0.0, seconds)));
  return std::to_string(s / 60) + ":" + (s % 60 < 10 ? "0" : "") + std::to_string(s % 60);
}

struct TrialOutput {
  nlohmann::json record;
  bool success = false;
};

// What identifies a trial: the first fields of its record.
nlohmann::json trialHeader(const Scenario& s, const Cell& cell, int trial, int attempt, unsigned seed,
                           const std::string& problem_name = "") {
  const bool pick = cell.instance != nullptr;
  nlohmann::json header = {{"trial", trial},
                           {"seed", seed},
                           {"scenario", s.name},
                           {"instance", pick ? cell.instance->name : problem_name},
                           {"category", pick ? s.category : "plan:" + s.plan.protocol},
                           {"yaw", pick ? s.yaws[static_cast<std::size_t>(cell.orientation)] : 0.0},
                           {"orientation", cell.orientation},
                           {"attempt", attempt}};
  if (pick) {
    const Placement p = placementOf(s, cell.orientation, seed);
    if (s.placement) header["yaw"] = p.yaw;
    header["placement"] = {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
  }
  return header;
}

nlohmann::json stagesJson(const pipeline::PickResult& r) {
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& st : r.stages)
    stages[pipeline::toString(st.stage)] = {{"ok", st.ok}, {"time_s", st.time_s}, {"reason", st.reason}};
  return stages;
}

// A trial on a robot that knows nothing of the object (--backend ros): an operator (or the fake
// robot of the tests) has put the cell's instance at its pose; registration starts from the
// detector's pose. Success is the robot's own account, the loop completed (both hands stopped on
// the object when closing and stayed closed through the lift and the hold); no lift height or
// functional contact is measured.
TrialOutput runRobotTrial(const Scenario& s, robot::RobotInterface& robot, const sim::SimOptions& world,
                          const Eigen::Isometry3d& T_world_base, const kinematics::RobotModel& model,
                          const shape::ShapeSpaceModel& space, const Cell& cell, int trial, int attempt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double start = robot.now();
  const unsigned seed = trialSeed(s.seed, trial);
  const objects::ObjectInstance& o = *cell.instance;
  const Placement place = placementOf(s, cell.orientation, seed);
  spdlog::info("trial {}: {} at ({:.2f}, {:.2f}) yaw {:+.4f} rad on the table", trial, o.name, place.x, place.y, place.yaw);
  pipeline::PickRequest request;
  request.category = s.category;
  pipeline::PickModels models;
  models.robot = &model;
  models.shape_spaces[s.category] = &space;
  const pipeline::PickResult r = pipeline::runPick(robot, models, request, pickOptionsFor(s, world, T_world_base, seed));
  TrialOutput out;
  out.success = r.completed;
  out.record = trialHeader(s, cell, trial, attempt, seed);
  out.record.update(nlohmann::json{
                {"success", out.success},
                {"functional_success", false},
                {"failed_stage", r.failed_stage ? pipeline::toString(*r.failed_stage) : ""},
                {"reason", r.reason},
                {"stages", stagesJson(r)},
                {"times_s", r.times_s},
                {"lift_height_m", 0.0},
                {"judged_by", "robot"},
                {"sim_time_s", robot.now() - start},
                {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()}});
  return out;
}

// A trial of task plan: the cell's problem solved once by the scenario's planner, seeded by the
// trial. Success: a valid trajectory within the time limit (the seed's Table I). The planner's
// iteration cap stays as configured, so the outcome does not depend on the machine's speed
// unless a run reaches the time limit.
// Each trial sets its protocol up anew: a problem's obstacle distance is a collision checker,
// which is not thread-safe, and trials run on --jobs threads (a shared one gave wrong distances).
TrialOutput runPlanTrial(const Scenario& s, const sim::SimOptions& sim_options, const kinematics::RobotModel& model,
                         const Cell& cell, int trial, int attempt, const std::string& video_path) {
  const auto wall_start = std::chrono::steady_clock::now();
  const unsigned seed = trialSeed(s.seed, trial);
  const ProtocolSetup setup = trajoptProtocol(s.plan.protocol).setup(model);
  const NamedProblem& np = setup.problems[static_cast<std::size_t>(cell.problem)];
  planning::PlanningOptions common;
  common.seed = seed;
  planning::Termination termination;
  termination.time_limit_s = s.plan.time_limit_s;
  const planning::PlanResult r =
      planning::planner(s.plan.planner).solve(np.problem, common, planning::PlannerConfig{}, termination);
  TrialOutput out;
  out.success = r.valid();
  std::string failed = out.success ? "" : "trajectory";
  std::string reason = out.success ? "" : "trajectory: " + std::string(planning::toString(r.status)) + ": " + r.reason;
  nlohmann::json stages = {{"trajectory", {{"ok", out.success}, {"time_s", r.planning_time_s}, {"reason", reason}}}};
  BarLiftResult bar;
  if (s.plan.execute && r.valid()) {
    bar = executeBarLift(sim_options, np.problem, r.trajectory, video_path);
    out.success = bar.success;
    failed = bar.failed_stage;
    reason = bar.reason;
    const bool rested = bar.failed_stage != "approach";
    stages["approach"] = {{"ok", rested}, {"time_s", 0.0}, {"reason", rested ? "" : bar.reason}};
    if (rested) {
      const bool lifted = bar.failed_stage != "lift";
      stages["lift"] = {{"ok", lifted}, {"time_s", 0.0}, {"reason", lifted ? "" : bar.reason}};
      if (lifted) stages["hold"] = {{"ok", bar.success}, {"time_s", 0.0}, {"reason", bar.reason}};
    }
  }
  out.record = trialHeader(s, cell, trial, attempt, seed, np.name);
  out.record.update(nlohmann::json{
      {"success", out.success},
      {"functional_success", out.success},
      {"failed_stage", failed},
      {"reason", reason},
      {"stages", stages},
      {"times_s", {{"trajectory", r.planning_time_s}, {"pipeline", r.planning_time_s}}},
      {"planner", s.plan.planner},
      {"iterations", r.iterations},
      {"max_closure_translation_m", r.max_closure_translation},
      {"max_closure_rotation_rad", r.max_closure_rotation},
      {"trajectory_duration_s", r.trajectory.duration()},
      {"lift_height_m", bar.bar_lift_m},
      {"bar_tilt_rad", bar.tilt_rad},
      {"sim_time_s", bar.sim_time_s},
      {"judged_by", s.plan.execute ? "simulation" : "planner"},
      {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()}});
  return out;
}

// Per functional region, how far the nearest hand contact lies from its core (m; null: no
// hand touches the object).
nlohmann::json nearestContacts(const objects::ObjectInstance& o, const sim::PickCheck& check) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t r = 0; r < o.functional.size() && r < check.nearest_hand_contact.size(); ++r)
    out[o.functional[r].name] = std::isfinite(check.nearest_hand_contact[r]) ? nlohmann::json(check.nearest_hand_contact[r])
                                                                              : nlohmann::json(nullptr);
  return out;
}

// What the bar refinement did per hand (left, right): its status, the shift it applied across and
// along the bar, and why not where it did not.
nlohmann::json barRefinementJson(const shape::RegistrationResult& reg) {
  nlohmann::json hands = nlohmann::json::array();
  for (const shape::BarRefinement* b : {&reg.left_bar, &reg.right_bar})
    hands.push_back({{"status", shape::toString(b->status)},
                     {"reason", b->reason},
                     {"extent", shape::toString(b->extent)},
                     {"shift_m", b->shift.norm()},
                     {"radius_m", b->radius},
                     {"inliers", b->inliers},
                     {"along_shift_m", b->along_shift},
                     {"tilt_rad", b->tilt}});
  return hands;
}

TrialOutput runTrial(WorldCache& worlds, const kinematics::RobotModel& model,
                     const shape::ShapeSpaceModel& space, const Cell& cell, int trial, int attempt,
                     const std::string& video_path, const std::string& close_up = "",
                     double close_up_azimuth = std::nan("")) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Scenario& s = worlds.scenario();
  const unsigned seed = trialSeed(s.seed, trial);
  std::mt19937 rng(seed);
  const objects::ObjectInstance& o = *cell.instance;
  const Placement place = placementOf(s, cell.orientation, seed);
  TrialWorld world = makeTrialWorld(worlds, o, place, seed);
  sim::MujocoRobot& robot = *world.robot;
  const sim::SimOptions& so = robot.options();
  const Eigen::Isometry3d& T_base_object = world.T_base_object;
  const double rest_z = world.rest_z;
  const pipeline::PickOptions& pick = world.pick;
  pipeline::PickRequest request;
  request.category = s.category;
  if (s.yaw_noise >= 0.0) {
    std::uniform_real_distribution<double> noise(-s.yaw_noise, s.yaw_noise);
    Eigen::Isometry3d prior = T_base_object;
    prior.linear() = Eigen::AngleAxisd(noise(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() * prior.linear();
    request.T_base_object_prior = prior;
  }
  if (s.oracle_grasps)
    request.oracle_grasps = trueGraspTargets(o, T_base_object, pick.nominal_bar_radius);
  pipeline::PickModels models;
  models.robot = &model;
  models.shape_spaces[s.category] = &space;
  std::unique_ptr<TrialVideo> video;
  if (!video_path.empty()) {
    if (close_up.empty()) {
      video = std::make_unique<TrialVideo>(robot, video_path, Eigen::Vector3d(place.x, place.y, so.table.height + 0.15));
    } else {  // 0.45 m from that hand's true grasp, from its own side
      const bool right = close_up == "right";
      const shape::ControlPoses truth = trueControlPoses(o, T_base_object);
      const Eigen::Isometry3d& g = right ? truth.right_grasp : truth.left_grasp;
      video = std::make_unique<TrialVideo>(robot, video_path, robot.T_world_base() * g.translation(), 0.45,
                                           std::isnan(close_up_azimuth) ? (right ? 90.0 : -90.0) : close_up_azimuth);
    }
    request.on_stage = [&video](pipeline::Stage stage) { video->setLabel(pipeline::toString(stage)); };
  }
  const pipeline::PickResult r = pipeline::runPick(robot, models, request, pick);
  if (r.registration.ok()) {
    const auto& g = r.registration.grasp_base;
    const Eigen::Vector3d o_base = r.registration.T_base_object.translation();
    spdlog::debug("trial {}: object at ({:.3f}, {:.3f}, {:.3f}); left pre-grasp ({:.3f}, {:.3f}, {:.3f}) grasp ({:.3f}, {:.3f}, {:.3f}); right pre-grasp ({:.3f}, {:.3f}, {:.3f}) grasp ({:.3f}, {:.3f}, {:.3f}) (base frame)",
                  trial, o_base.x(), o_base.y(), o_base.z(), g.left_pregrasp.translation().x(), g.left_pregrasp.translation().y(),
                  g.left_pregrasp.translation().z(), g.left_grasp.translation().x(), g.left_grasp.translation().y(),
                  g.left_grasp.translation().z(), g.right_pregrasp.translation().x(), g.right_pregrasp.translation().y(),
                  g.right_pregrasp.translation().z(), g.right_grasp.translation().x(), g.right_grasp.translation().y(),
                  g.right_grasp.translation().z());
  }
  if (video) video->finish();
  const sim::PickCheck check = sim::checkPick(robot, kTargetBody, o, rest_z);

  // Diagnostics against the simulation's truth (-1: registration did not run).
  const bool registered = r.registration.ok();
  // How far the transferred grasps lie from the true ones (left, right; -1 when not registered
  // or the object is a real mesh, which has no true grasps).
  // grasp_error_in_hand_m: the same error in the true grasp's palm frame (x palm normal, y along
  // the bar, z along the fingers), which tells a hand off along its bar from one off across it.
  std::array<double, 2> grasp_error_m = {-1.0, -1.0};
  nlohmann::json grasp_error_in_hand_m = nullptr;
  if (registered && s.meshes.empty()) {
    const shape::ControlPoses truth = trueControlPoses(o, T_base_object);
    const auto& g = r.registration.grasp_base;
    auto inHand = [](const Eigen::Isometry3d& planned, const Eigen::Isometry3d& true_grasp) {
      const Eigen::Vector3d e = true_grasp.linear().transpose() * (planned.translation() - true_grasp.translation());
      return std::vector<double>{e.x(), e.y(), e.z()};
    };
    grasp_error_m = {(g.left_grasp.translation() - truth.left_grasp.translation()).norm(),
                     (g.right_grasp.translation() - truth.right_grasp.translation()).norm()};
    grasp_error_in_hand_m = {inHand(g.left_grasp, truth.left_grasp), inHand(g.right_grasp, truth.right_grasp)};
  }
  // The clutter: where each stood and how far the trial moved it (knocked over or pushed).
  nlohmann::json distractors = nlohmann::json::array();
  for (std::size_t k = 0; k < world.distractors.size(); ++k) {
    const Distractor& d = world.distractors[k];
    const Eigen::Vector3d now = sim::bodyPose(robot, kDistractorBody + std::to_string(k)).translation();
    distractors.push_back({{"kind", d.kind},
                           {"instance", d.instance.name},
                           {"x", d.placement.x},
                           {"y", d.placement.y},
                           {"yaw", d.placement.yaw},
                           {"moved_m", (now - world.distractor_rest[k]).norm()}});
  }
  TrialOutput out;
  out.success = r.completed && check.success;
  std::string failed = r.failed_stage ? pipeline::toString(*r.failed_stage) : "";
  std::string reason = r.reason;
  if (r.completed && !check.success) {
    failed = "hold";
    reason = "hold: " + check.reason;
  }
  out.record = trialHeader(s, cell, trial, attempt, seed);
  out.record.update(nlohmann::json{
                {"success", out.success},
                {"functional_success", r.completed && check.functional_success},
                {"failed_stage", failed},
                {"reason", reason},
                {"functional_reason", check.success && !check.functional_success ? check.reason : ""},
                {"functional_nearest_m", nearestContacts(o, check)},
                {"stages", stagesJson(r)},
                {"times_s", r.times_s},
                {"lift_height_m", check.lift_height},
                {"object_pose_error_m", registered ? (r.registration.T_base_object.translation() - T_base_object.translation()).norm() : -1.0},
                {"object_yaw_error_rad", registered ? Eigen::AngleAxisd(r.registration.T_base_object.linear().transpose() * T_base_object.linear()).angle() : -1.0},
                {"regions_touched", check.regions_touched},
                {"grasp_roll_rad", r.grasp_roll},
                {"torso_turn_rad", r.torso_turn},
                {"free_space_violations", r.free_space},
                // Model points the registration's free-space pull held out of seen-through space.
                {"free_space_pulled", registered ? r.registration.seen_through : -1},
                {"unseen_pulled", registered ? r.registration.unseen_pulled : -1},
                {"half_turned", r.half_turned},
                {"turned_for_reach", r.turned_for_reach},
                {"grasp_error_m", grasp_error_m},
                {"grasp_error_in_hand_m", grasp_error_in_hand_m},
                {"bar_refinement", registered ? barRefinementJson(r.registration) : nlohmann::json(nullptr)},
                {"grasp_variant", r.registration.grasp_variant},
                {"obstacle_points", r.detection.obstacle_points_base.rows()},
                {"judged_by", "simulation"},
                {"sim_time_s", robot.now()},
                {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()}});
  if (s.distractors) out.record["distractors"] = distractors;
  return out;
}

// What every trial of a scenario shares: the scenario, its world, the robot and shape-space
// models, the instances and the cells (instance x yaw) in trial order.
struct LoadedScenario {
  Scenario s;
  sim::SimOptions sim_options;
  kinematics::RobotModel model;
  shape::ShapeSpaceModel space;
  std::vector<objects::ObjectInstance> instances;  // task pick
  ProtocolSetup plan;  // task plan: its problems name the cells (each trial sets up its own)
  std::vector<Cell> cells;  // points into instances: the struct is not copied

  LoadedScenario(const std::string& path, long long seed_override)
      : s(loadScenario(path)),
        sim_options(simOptionsFrom(s.sim_options)),
        model(kinematics::RobotModel::fromUrdfFile(sim::resolveModelPath(sim_options.urdf))),
        space(pick() ? shape::loadShapeSpace(shapeSpacePath(s)) : shape::ShapeSpaceModel{}),
        instances(pick() ? scenarioInstances(s, path) : std::vector<objects::ObjectInstance>{}) {
    if (seed_override >= 0) s.seed = static_cast<unsigned>(seed_override);
    if (pick()) {
      checkPlacements(s, sim_options, path);
      checkReach(s, sim_options, model, instances, path);
      checkGraspReach(s, sim_options, model, instances, path);
    }
    for (const auto& o : instances)
      for (int k = 0; k < static_cast<int>(s.yaws.size()); ++k) cells.push_back({&o, k});
    if (!pick()) {
      plan = trajoptProtocol(s.plan.protocol).setup(model);
      for (std::size_t k = 0; k < plan.problems.size(); ++k) {
        if (!planning::planner(s.plan.planner).handles(plan.problems[k].problem))
          throw std::runtime_error("scenario '" + path + "': plan.planner '" + s.plan.planner + "' does not handle " +
                                   s.plan.protocol + "'s problem '" + plan.problems[k].name + "'");
        cells.push_back({nullptr, -1, static_cast<int>(k)});
      }
    }
  }
  bool pick() const { return s.task == "pick"; }
  LoadedScenario(const LoadedScenario&) = delete;
  LoadedScenario& operator=(const LoadedScenario&) = delete;

  // Trial k's cell and attempt (the numbering of dualpick run: under the attempts protocol cell
  // c's attempts are trials c * max_attempts ...).
  std::pair<const Cell*, int> trial(int k, const std::string& path) const {
    const int count = s.protocol == "attempts" ? static_cast<int>(cells.size()) * s.max_attempts : s.trials;
    if (k < 0 || k >= count)
      throw std::runtime_error("--trial " + std::to_string(k) + ": scenario '" + path + "' has trials 0.." +
                               std::to_string(count - 1));
    if (s.protocol == "attempts")
      return {&cells[static_cast<std::size_t>(k / s.max_attempts)], k % s.max_attempts + 1};
    return {&cells[static_cast<std::size_t>(k) % cells.size()], 1};
  }
};

}  // namespace

Runner setupRun(CLI::App& app) {
  struct Args {
    std::string scenario, out, shard = "0/1", backend = "sim", ros_config;
    int trials = 0;
    long long seed = -1;
    bool resume = false, video = false;
    int jobs = 1;
  };
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario, "Scenario YAML (scenarios/)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", a->out, "Output directory (default results/runs/<scenario>)");
  app.add_option("--trials", a->trials, "Run only the first N trials (N cells under the attempts protocol)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", a->seed, "Override the scenario's seed");
  app.add_option("--shard", a->shard, "I/N: run the I-th of N interleaved parts (0-based; merge with dualpick merge)");
  app.add_flag("--resume", a->resume, "Continue DIR/trials.jsonl: skip the trials it holds");
  app.add_flag("--video", a->video, "An mp4 per trial (DIR/videos/trial_K.mp4, scene camera, 30 fps)");
  app.add_option("--jobs", a->jobs, "Trials run at once (threads; the sim backend only)")->check(CLI::PositiveNumber);
  app.add_option("--backend", a->backend, "Robot backend: sim builds each trial's world; ros runs on the robot there")
      ->check(CLI::IsMember(robotBackendNames()));
  app.add_option("--ros-config", a->ros_config, "ROS backend options YAML (hardware/config/centauro_ros.yaml)")
      ->check(CLI::ExistingFile);
  return [a]() {
    const LoadedScenario loaded(a->scenario, a->seed);
    const Scenario& s = loaded.s;
    const bool on_robot = a->backend != "sim";
    if (on_robot) {  // nothing may come from a ground truth the robot does not have
      if (s.yaw_noise >= 0.0)
        throw std::runtime_error("scenario '" + a->scenario + "': 'yaw_noise' perturbs the true pose, which --backend " +
                                 a->backend + " does not know; set yaw_noise: -1 (registration from the detector's pose)");
      if (s.oracle_grasps)
        throw std::runtime_error("scenario '" + a->scenario + "': 'oracle_grasps' needs the true pose; not with --backend " + a->backend);
      if (a->video) throw std::runtime_error("--video: the '" + a->backend + "' backend renders no scene views");
      if (a->jobs > 1) throw std::runtime_error("--jobs " + std::to_string(a->jobs) + ": the '" + a->backend + "' backend is one robot");
    }
    const Shard shard = parseShard(a->shard);
    const std::string out = a->out.empty() ? "results/runs/" + s.name : a->out;
    makeDirectories(out);
    const sim::SimOptions& sim_options = loaded.sim_options;
    const kinematics::RobotModel& model = loaded.model;
    const shape::ShapeSpaceModel& space = loaded.space;
    // --backend ros: one robot for the whole batch; the scenario's sim options describe its world.
    std::unique_ptr<robot::RobotInterface> real;
    Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
    if (on_robot) {
      T_world_base = sim::MujocoRobot(sim_options).T_world_base();
      RobotBackendOptions backend;
      backend.backend = a->backend;
      backend.ros_config = a->ros_config;
      real = makeRobot(backend);
    }
    if (!loaded.pick() && on_robot)
      throw std::runtime_error("scenario '" + a->scenario + "': task plan runs on no robot: not with --backend " + a->backend);
    if (!loaded.pick() && !s.plan.execute && a->video)
      throw std::runtime_error("scenario '" + a->scenario + "': --video: task plan without plan.execute has no scene to film");
    WorldCache worlds(s, sim_options, a->scenario);
    auto trialOf = [&](const Cell& cell, int trial, int attempt, const std::string& video) {
      if (!loaded.pick()) return runPlanTrial(s, sim_options, model, cell, trial, attempt, video);
      return real ? runRobotTrial(s, *real, sim_options, T_world_base, model, space, cell, trial, attempt)
                  : runTrial(worlds, model, space, cell, trial, attempt, video);
    };
    const std::vector<Cell>& cells = loaded.cells;

    if (a->video) makeDirectories(out + "/videos");
    auto videoOf = [&](int trial) { return a->video ? out + "/videos/trial_" + std::to_string(trial) + ".mp4" : std::string(); };
    TrialLog log;
    log.open(out + "/trials.jsonl", a->resume);
    const std::set<int> done = log.done();
    int ran = 0, successes = 0;
    std::mutex emit_mutex;  // the log and the counters, from the --jobs workers
    auto emit = [&](const TrialOutput& t) {
      const std::lock_guard<std::mutex> lock(emit_mutex);
      log.append(trialFromJson(t.record, "trial " + std::to_string(t.record["trial"].get<int>())));
      ++ran;
      successes += t.success ? 1 : 0;
      spdlog::info("trial {} {} yaw {:+.2f} attempt {}: {}{}", t.record["trial"].get<int>(),
                   t.record["instance"].get<std::string>(), t.record["yaw"].get<double>(),
                   t.record["attempt"].get<int>(), t.success ? "success" : "failed at ",
                   t.success ? "" : t.record["reason"].get<std::string>());
    };
    // The work items: cells under the attempts protocol (a cell's attempts depend on each other,
    // so they stay in one item and one shard), trials under the trials protocol.
    std::vector<int> items;
    std::function<void(int)> runItem;
    if (s.protocol == "attempts") {
      const std::size_t n = a->trials > 0 ? std::min<std::size_t>(static_cast<std::size_t>(a->trials), cells.size()) : cells.size();
      for (std::size_t c = 0; c < n; ++c)
        if (inShard(static_cast<int>(c), shard)) items.push_back(static_cast<int>(c));
      runItem = [&](int c) {
        bool succeeded = false;
        for (int attempt = 1; attempt <= s.max_attempts && !succeeded; ++attempt) {
          const int trial = c * s.max_attempts + attempt - 1;
          if (done.count(trial)) {
            for (const auto& r : log.existing())
              if (r.trial == trial) succeeded = r.success;
            continue;
          }
          const TrialOutput t = trialOf(cells[static_cast<std::size_t>(c)], trial, attempt, videoOf(trial));
          emit(t);
          succeeded = t.success;
        }
      };
    } else {
      const int n = a->trials > 0 ? std::min(a->trials, s.trials) : s.trials;
      for (int trial = 0; trial < n; ++trial)
        if (inShard(trial, shard) && !done.count(trial)) items.push_back(trial);
      runItem = [&](int trial) { emit(trialOf(cells[static_cast<std::size_t>(trial) % cells.size()], trial, 1, videoOf(trial))); };
    }
    // Each trial builds its own world (its own mjData and GL context) and takes its seeds from
    // the trial index, so the workers' order changes nothing but the lines' order in the log.
    // Progress after each item: a bar, the items done, the elapsed time and the ETA from the mean
    // time per item so far.
    const auto batch_start = std::chrono::steady_clock::now();
    std::size_t items_done = 0;
    const char* unit = s.protocol == "attempts" ? "cells" : "trials";
    auto runAndReport = [&](int item) {
      runItem(item);
      const std::lock_guard<std::mutex> lock(emit_mutex);
      ++items_done;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count();
      const double eta = elapsed / static_cast<double>(items_done) * static_cast<double>(items.size() - items_done);
      constexpr int kWidth = 20;
      const auto filled = static_cast<int>(kWidth * items_done / items.size());
      const sim::GlCounts gl = sim::glCounts();
      spdlog::info("[{}{}] {}/{} {}, {} elapsed, ETA {}; GL contexts {} live ({} made), render contexts {} live ({} made)",
                   std::string(static_cast<std::size_t>(filled), '#'),
                   std::string(static_cast<std::size_t>(kWidth - filled), '.'), items_done, items.size(), unit,
                   clock(elapsed), clock(eta), gl.contexts_live, gl.contexts_made, gl.render_live, gl.render_made);
    };
    runParallel(items, a->jobs, runAndReport);
    log.close();
    writeBatchResults(out, readBatch(out), false);
    spdlog::info("{}: {} trials run, {} succeeded; wrote {}/trials.jsonl, summary.json, report.md", s.name, ran,
                 successes, out);
    return 0;
  };
}

}  // namespace dualpick::eval

namespace dualpick::eval {

Runner setupVideo(CLI::App& app) {
  struct Args {
    std::string scenario, out;
    int trial = 0;
    long long seed = -1;
    std::string close_up;
    double azimuth = std::nan("");
  };
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario, "Scenario YAML (scenarios/)")->required()->check(CLI::ExistingFile);
  app.add_option("--trial", a->trial, "The trial to film, numbered as in dualpick run's trials.jsonl")->required();
  app.add_option("-o,--out", a->out, "mp4 to write")->required();
  app.add_option("--seed", a->seed, "Override the scenario's seed (as dualpick run --seed)");
  app.add_option("--close-up", a->close_up, "left | right: look at that hand's true grasp from 0.45 m (generated objects)")
      ->check(CLI::IsMember({"left", "right"}));
  app.add_option("--azimuth", a->azimuth, "deg: the close-up's camera azimuth (MuJoCo's; default 90 right, -90 left)");
  return [a]() {
    const LoadedScenario loaded(a->scenario, a->seed);
    if (!loaded.pick() && !loaded.s.plan.execute)
      throw std::runtime_error("scenario '" + a->scenario + "': task plan without plan.execute has no scene to film");
    if (!std::isnan(a->azimuth) && a->close_up.empty()) throw std::runtime_error("--azimuth: only with --close-up");
    if (!a->close_up.empty() && (!loaded.pick() || !loaded.s.meshes.empty()))
      throw std::runtime_error("scenario '" + a->scenario + "': --close-up needs a pick scenario on generated objects (their true grasps)");
    const auto [cell, attempt] = loaded.trial(a->trial, a->scenario);
    WorldCache worlds(loaded.s, loaded.sim_options, a->scenario);
    const TrialOutput t =
        loaded.pick() ? runTrial(worlds, loaded.model, loaded.space, *cell, a->trial, attempt, a->out,
                                 a->close_up, a->azimuth)
                      : runPlanTrial(loaded.s, loaded.sim_options, loaded.model, *cell, a->trial, attempt, a->out);
    // The line dualpick run writes to trials.jsonl for this trial.
    std::printf("%s\n", toJson(trialFromJson(t.record, "trial " + std::to_string(a->trial))).dump().c_str());
    spdlog::info("trial {} {}: {}; wrote {}", a->trial, cell->instance->name,
                 t.success ? "success" : "failed at " + t.record["reason"].get<std::string>(), a->out);
    return 0;
  };
}

}  // namespace dualpick::eval
