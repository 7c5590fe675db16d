// dualpick bench grasp-execution SCENARIO: the execution half of the loop alone. Each cell of
// the scenario (instance x yaw) starts with the arms placed at the IK solution of the
// pre-grasps, then runs the guarded approach, the closing, the closure lift and the hold
// (pipeline::executeGrasp) and is judged by sim/pick_check.h. Ground-truth control poses are
// the baseline; transferred ones (registration from the noisy true pose on the Kinect view)
// run in the same process and their success rate is printed as a ratio to the baseline's.
#include <spdlog/fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <random>

#include "dualpick/sim/image_io.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "commands/scenario.h"
#include "commands/trial_world.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/pipeline/object_detector.h"
#include "dualpick/sim/pick_check.h"

namespace dualpick::eval {
namespace {

struct CellOutcome {
  bool success = false;
  std::string stage, reason;
  double lift = 0.0, sim_s = 0.0, wall_s = 0.0;
};

CellOutcome executeCell(WorldCache& worlds, const kinematics::RobotModel& model,
                        const shape::ShapeSpaceModel* space, const objects::ObjectInstance& o, const Placement& place,
                        unsigned seed, const std::string& video_path, bool from_grasp,
                        const std::string& close_up) {
  const auto wall = std::chrono::steady_clock::now();
  const Scenario& s = worlds.scenario();
  TrialWorld w = makeTrialWorld(worlds, o, place, seed);
  sim::MujocoRobot& robot = *w.robot;
  CellOutcome out;
  auto finish = [&](std::string stage, std::string reason) {
    out.stage = std::move(stage);
    out.reason = std::move(reason);
    out.sim_s = robot.now();
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
    return out;
  };
  pipeline::GraspTargets targets = trueGraspTargets(o, w.T_base_object, w.pick.nominal_bar_radius);
  if (space) {
    // Transferred: the tabletop detector's points, registration from the true pose with yaw noise.
    const auto detector = pipeline::detector("tabletop").make(w.pick.detection);
    const robot::FrameResult frame = robot.captureRgbd();
    if (!video_path.empty())  // what the registration saw: colour and depth side by side
      sim::writePngSideBySide(video_path.substr(0, video_path.rfind('.')) + "_kinect.png", frame.frame);
    const pipeline::Detection d = detector->detect(frame.frame, s.category);
    if (!d.ok()) return finish("cloud", d.reason);
    {
      const Eigen::MatrixXd local = ((d.points_base.rowwise() - w.T_base_object.translation().transpose()) * w.T_base_object.linear());
      spdlog::debug("{}: {} detected points, object frame min ({:.3f}, {:.3f}, {:.3f}) max ({:.3f}, {:.3f}, {:.3f})", o.name,
                    local.rows(), local.col(0).minCoeff(), local.col(1).minCoeff(), local.col(2).minCoeff(),
                    local.col(0).maxCoeff(), local.col(1).maxCoeff(), local.col(2).maxCoeff());
    }
    std::mt19937 rng(seed);
    Eigen::Isometry3d prior = w.T_base_object;
    prior.linear() = Eigen::AngleAxisd(std::uniform_real_distribution<double>(-s.yaw_noise, s.yaw_noise)(rng),
                                       Eigen::Vector3d::UnitZ()).toRotationMatrix() * prior.linear();
    const shape::RegistrationResult reg = shape::registerView(*space, d.points_base, prior, pipeline::forCategory(w.pick.registration, s.category));
    if (!reg.ok()) return finish("grasp", reg.reason);
    spdlog::debug("{}: registered as grasp variant '{}', latent [{}]", o.name, reg.grasp_variant,
                  fmt::join(reg.latent.data(), reg.latent.data() + reg.latent.size(), ", "));
    for (const auto& [side, bar] : {std::make_pair("left", &reg.left_bar), std::make_pair("right", &reg.right_bar)})
      spdlog::debug("{}: {} bar {}: shifted {:.1f} mm, radius {:.1f} mm, {} of {} points; {}", o.name, side,
                    shape::toString(bar->status), 1e3 * bar->shift.norm(), 1e3 * bar->radius, bar->inliers, bar->points,
                    bar->reason);
    targets = pipeline::graspTargets(reg, w.pick.nominal_bar_radius);
  }
  const shape::ControlPoses& grasps = targets.poses;
  spdlog::debug("{}: left grasp at ({:.3f}, {:.3f}, {:.3f}) fingers ({:.2f}, {:.2f}, {:.2f}), right grasp at ({:.3f}, {:.3f}, {:.3f}) fingers ({:.2f}, {:.2f}, {:.2f}) (base frame)",
                o.name, grasps.left_grasp.translation().x(), grasps.left_grasp.translation().y(),
                grasps.left_grasp.translation().z(), grasps.left_grasp.linear()(0, 2), grasps.left_grasp.linear()(1, 2),
                grasps.left_grasp.linear()(2, 2), grasps.right_grasp.translation().x(), grasps.right_grasp.translation().y(),
                grasps.right_grasp.translation().z(), grasps.right_grasp.linear()(0, 2), grasps.right_grasp.linear()(1, 2),
                grasps.right_grasp.linear()(2, 2));
  const pipeline::GraspConfigurations ik =
      pipeline::solveGraspIk(model, pipeline::pressed(targets, w.pick.press), robot.robotPositions(), w.pick);
  if (!ik.failure.empty()) return finish("ik", ik.failure);
  // --from-grasp (diagnostics): the hands are placed at the grasps, into whatever is there.
  const Eigen::VectorXd& start = from_grasp ? ik.q_grasp : ik.q_pregrasp;
  robot.teleport(pipeline::plannedJoints(), start);
  robot.step(100);
  pipeline::PickResult r;
  r.q_pregrasp = start;
  r.q_grasp = ik.q_grasp;
  std::unique_ptr<TrialVideo> video;
  std::function<void(pipeline::Stage)> on_stage;
  if (!video_path.empty()) {
    if (close_up.empty()) {
      video = std::make_unique<TrialVideo>(robot, video_path, (robot.T_world_base() * w.T_base_object).translation() +
                                                                  Eigen::Vector3d(0, 0, 0.1));
    } else {  // 0.45 m from that hand's grasp, from its own side
      const bool right = close_up == "right";
      const Eigen::Isometry3d& g = right ? ik.poses.right_grasp : ik.poses.left_grasp;
      video = std::make_unique<TrialVideo>(robot, video_path, robot.T_world_base() * g.translation(), 0.45,
                                           right ? 90.0 : -90.0);
    }
    on_stage = [&video](pipeline::Stage stage) { video->setLabel(pipeline::toString(stage)); };
  }
  pipeline::executeGrasp(robot, model, w.pick, r, on_stage);
  if (video) video->finish();
  const sim::PickCheck check = sim::checkPick(robot, kTargetBody, o, w.rest_z);
  out.lift = check.lift_height;
  out.success = r.completed && check.success;
  if (!r.completed) return finish(pipeline::toString(*r.failed_stage), r.reason);
  return finish(out.success ? "" : "hold", check.reason);
}

}  // namespace

Runner setupBenchGraspExecution(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string grasps = "both";
    int cells = 0;
    std::string videos;
    bool from_grasp = false;
    std::string close_up;
  };
  auto a = std::make_shared<Args>();
  app.add_option("scenario", a->scenario, "Scenario YAML (scenarios/)")->required()->check(CLI::ExistingFile);
  app.add_option("--grasps", a->grasps, "true | transferred | both (true is the baseline)")
      ->check(CLI::IsMember({"true", "transferred", "both"}));
  app.add_option("--cells", a->cells, "Only the first N cells (instance x yaw)")->check(CLI::PositiveNumber);
  app.add_option("--videos", a->videos, "Write DIR/<instance>_<cell>_<grasps>.mp4 per cell (and the Kinect frame of transferred cells as _kinect.png)");
  app.add_flag("--from-grasp", a->from_grasp, "Start with the hands at the grasps (no approach; diagnostics)");
  app.add_option("--close-up", a->close_up, "left | right: the videos look at that hand from 0.45 m")
      ->check(CLI::IsMember({"left", "right"}));
  return [a]() {
    const Scenario s = loadScenario(a->scenario);
    if (!s.meshes.empty() && a->grasps != "transferred")
      throw std::runtime_error("--grasps " + a->grasps + ": scenario '" + a->scenario +
                               "' picks real meshes, which have no true grasps; use --grasps transferred");
    const sim::SimOptions so = simOptionsFrom(s.sim_options);
    checkPlacements(s, so, a->scenario);
    const kinematics::RobotModel model = kinematics::RobotModel::fromUrdfFile(sim::resolveModelPath(so.urdf));
    const shape::ShapeSpaceModel space = shape::loadShapeSpace(shapeSpacePath(s));
    const auto instances = scenarioInstances(s, a->scenario);
    WorldCache worlds(s, so, a->scenario);
    std::map<std::string, int> successes;
    int n = 0;
    for (const auto& o : instances)
      for (int k = 0; k < static_cast<int>(s.yaws.size()); ++k) {
        if (a->cells > 0 && n >= a->cells) break;
        const int cell = n++;
        const unsigned seed = s.seed + static_cast<unsigned>(cell);
        const Placement place = placementOf(s, k, seed);
        for (const char* kind : {"true", "transferred"}) {
          if (a->grasps != "both" && a->grasps != kind) continue;
          std::string video;
          if (!a->videos.empty()) {
            makeDirectories(a->videos);
            video = a->videos + "/" + o.name + "_" + std::to_string(cell) + "_" + kind + ".mp4";
          }
          const CellOutcome c =
              executeCell(worlds, model, std::string(kind) == "true" ? nullptr : &space, o, place, seed, video, a->from_grasp, a->close_up);
          successes[kind] += c.success ? 1 : 0;
          spdlog::info("{} at ({:.2f}, {:.2f}) yaw {:+.2f} {:>11} grasps: {} lift {:.3f} m, {:.1f} s simulated in {:.1f} s{}{}", o.name, place.x, place.y, place.yaw,
                       kind, c.success ? "success" : "failed at " + c.stage, c.lift, c.sim_s, c.wall_s,
                       c.reason.empty() ? "" : ": ", c.reason);
        }
      }
    for (const auto& [kind, k] : successes) spdlog::info("{} grasps: {}/{} succeeded", kind, k, n);
    if (a->grasps == "both" && successes["true"] > 0)
      spdlog::info("transferred / true success ratio: {:.2f}", double(successes["transferred"]) / successes["true"]);
    return 0;
  };
}

}  // namespace dualpick::eval
