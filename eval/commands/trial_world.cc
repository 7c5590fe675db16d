#include "commands/trial_world.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "commands/auto_frame.h"
#include "commands/common.h"
#include "dualpick/core/kinematics/inverse_kinematics.h"
#include "dualpick/core/kinematics/reach.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/pick_check.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {

std::string shapeSpacePath(const Scenario& s) {
  return shapeSpaceFile(s.category, s.shape_space);
}

std::vector<objects::ObjectInstance> scenarioInstances(const Scenario& s, const std::string& path) {
  const auto& category = objects::category(s.category);
  std::vector<objects::ObjectInstance> out;
  std::optional<shape::ShapeSpaceModel> model;  // loaded for the first auto_frame mesh
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const ScenarioMesh& m = s.meshes[i];
    if (!std::filesystem::exists(m.file))
      throw std::runtime_error("scenario '" + path + "': 'meshes[" + std::to_string(i) + "].file': '" + m.file +
                               "' does not exist");
    objects::MeshImportOptions io;
    io.scale = m.scale;
    io.up_axis = m.up;
    io.forward_axis = m.forward;
    try {
      if (m.auto_frame) {
        if (!model) model = shape::loadShapeSpace(shapeSpacePath(s));
        const MeshFrame found =
            findMeshFrame(m.file, *model, m.scale_range[0] > 0.0 ? m.scale_range : std::array<double, 2>{m.scale, m.scale});
        if (!found.search.ok()) throw std::runtime_error("auto_frame: " + found.search.reason);
        spdlog::info("{}: auto_frame: {}", m.name, describe(found.search));
        io = found.import;
      } else if (m.frame_check) {
        if (!model) model = shape::loadShapeSpace(shapeSpacePath(s));
        const shape::FrameSearchResult check = checkGivenFrame(m.file, *model, io);
        spdlog::info("{}: frame check: {} ({})", m.name, check.ok() ? "the given axes are the frame found" : "not sure, the given axes kept",
                     describe(check));
      }
      out.push_back(importedInstance(m.file, m.name, category.name, io, {}, 0.0, m.mass));
    } catch (const std::exception& e) {
      throw std::runtime_error("scenario '" + path + "': 'meshes[" + std::to_string(i) + "]': " + e.what());
    }
  }
  if (!s.meshes.empty()) return out;
  for (auto& o : objects::generateSplit(category, objects::GenerateOptions{}, objects::splitFromString(s.split)))
    if (s.instances.empty() || std::find(s.instances.begin(), s.instances.end(), o.name) != s.instances.end())
      out.push_back(std::move(o));
  if (out.empty()) throw std::runtime_error("scenario '" + path + "': 'instances': none of the split");
  return out;
}

pipeline::PickOptions pickOptionsFor(const Scenario& s, const sim::SimOptions& so, const Eigen::Isometry3d& T_world_base,
                                     unsigned seed) {
  pipeline::PickOptions pick = s.pick;
  if (pick.detector == "network" && pick.detection.weights.empty())
    pick.detection.weights = sim::resolveModelPath("segmentation/refinenet_small.pt");
  pick.planning.seed = seed;
  pick.ik.seed = seed;
  // The table in the base frame (the base is upright in the world).
  const Eigen::Vector3d b = T_world_base.translation();
  auto& table = pick.detection.table;
  table.top_z = so.table.height - b.z();
  table.min_x = so.table.front_x - b.x();
  table.max_x = so.table.front_x + so.table.depth - b.x();
  table.min_y = -0.5 * so.table.width - b.y();
  table.max_y = 0.5 * so.table.width - b.y();
  return pick;
}

namespace {
// The object's pose in the world: on the table at the placement.
Eigen::Isometry3d objectPose(const Placement& p, const sim::SimOptions& so, const objects::ObjectInstance& o) {
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
  T_world_object.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_world_object.translation() = Eigen::Vector3d(p.x, p.y, so.table.height - sim::lowestCollisionPoint(o));
  return T_world_object;
}
}  // namespace

std::shared_ptr<const sim::CompiledWorld> WorldCache::world(const objects::ObjectInstance& o) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = worlds_.find(o.name); it != worlds_.end()) return it->second;
  }
  // Compiled outside the lock; two threads compiling one instance make the same world.
  const sim::ObjectMjcf mjcf = sim::objectMjcf(o, kTargetBody, objectPose(placementOf(scenario_, 0, 0), sim_options_, o));
  auto compiled = sim::CompiledWorld::compile(sim_options_, mjcf.body, mjcf.assets);
  const std::lock_guard<std::mutex> lock(mutex_);
  return worlds_.emplace(o.name, std::move(compiled)).first->second;
}

std::shared_ptr<const sim::CompiledWorld> WorldCache::world(const objects::ObjectInstance& o, const Placement& placement,
                                                             const std::vector<Distractor>& distractors) const {
  const sim::ObjectMjcf target = sim::objectMjcf(o, kTargetBody, objectPose(placement, sim_options_, o));
  std::string bodies = target.body, assets = target.assets;
  // Colours apart from the object's orange (the network saw every colour on its targets).
  static const char* kColours[] = {"0.2 0.45 0.8 1", "0.75 0.2 0.25 1", "0.3 0.65 0.3 1", "0.85 0.8 0.25 1",
                                   "0.55 0.35 0.7 1", "0.6 0.6 0.6 1"};
  for (std::size_t k = 0; k < distractors.size(); ++k) {
    sim::ObjectMjcfOptions mo;
    mo.rgba = kColours[k % (sizeof kColours / sizeof kColours[0])];
    const sim::ObjectMjcf d = sim::objectMjcf(distractors[k].instance, kDistractorBody + std::to_string(k),
                                              objectPose(distractors[k].placement, sim_options_, distractors[k].instance), mo);
    bodies += d.body;
    assets += d.assets;
  }
  return sim::CompiledWorld::compile(sim_options_, bodies, assets);
}

void checkPlacements(const Scenario& s, const sim::SimOptions& so, const std::string& path) {
  const auto fail = [&](const std::string& key, const std::string& what) {
    throw std::runtime_error("scenario '" + path + "': '" + key + "': " + what);
  };
  const sim::TableOptions& t = so.table;
  const auto range = [](double lo, double hi) {
    return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "] m";
  };
  const std::string xs = range(t.front_x, t.front_x + t.depth), ys = range(-0.5 * t.width, 0.5 * t.width);
  const auto check = [&](const std::string& key, double v, bool along_x) {
    const bool on = along_x ? v >= t.front_x && v <= t.front_x + t.depth : std::abs(v) <= 0.5 * t.width;
    if (!t.enabled) fail(key, "the world has no table to put the object on (sim options: table.enabled is false)");
    if (!on) fail(key, std::to_string(v) + " m is off the table top, whose " + (along_x ? "x" : "y") + " spans " + (along_x ? xs : ys));
  };
  if (s.placement) {
    for (const double x : s.placement->x) check("placement.x", x, true);
    for (const double y : s.placement->y) check("placement.y", y, false);
  } else {
    check("x", s.x, true);
    check("y", s.y, false);
  }
}

void checkReach(const Scenario& s, const sim::SimOptions& so, const kinematics::RobotModel& model,
                const std::vector<objects::ObjectInstance>& instances, const std::string& path) {
  // m: a palm frame stays this close to the surface it grasps (the HERI's and the SVH's palms
  // with their fingers' closing range), so the hands need come no nearer the object than that.
  constexpr double kHandStandoff = 0.15;
  double extent = 0.0;  // the object's farthest surface point from its origin
  for (const auto& o : instances)
    for (const auto& v : o.surface.vertices) extent = std::max(extent, v.norm());
  const std::vector<kinematics::ArmReach> arms =
      kinematics::reachBounds(model, {kinematics::kLeftHandLink, kinematics::kRightHandLink});
  std::vector<std::array<double, 2>> points;
  std::string key = "x";
  if (s.placement) {
    key = "placement";
    constexpr int kGrid = 5;  // per side of the region, corners included
    for (int i = 0; i < kGrid; ++i)
      for (int j = 0; j < kGrid; ++j) {
        const double fx = i / (kGrid - 1.0), fy = j / (kGrid - 1.0);
        points.push_back({s.placement->x[0] + fx * (s.placement->x[1] - s.placement->x[0]),
                          s.placement->y[0] + fy * (s.placement->y[1] - s.placement->y[0])});
      }
  } else {
    points.push_back({s.x, s.y});
  }
  for (const auto& p : points) {
    // The robot's root frame is the simulation's world; the object's origin is on the table top.
    const Eigen::Vector3d at(p[0], p[1], so.table.height);
    for (const auto& arm : arms) {
      const double short_by = kinematics::reachShortfall(arm, at) - extent - kHandStandoff;
      if (short_by > 0.0) {
        char where[320];
        std::snprintf(where, sizeof where,
                      "(%.3f, %.3f) on the table is %.2f m beyond the reach of %s (it reaches at most %.2f m "
                      "from its shoulder; the object extends %.2f m from its origin)",
                      p[0], p[1], short_by, arm.tip_link.c_str(), arm.length, extent);
        throw std::runtime_error("scenario '" + path + "': '" + key + "': " + where);
      }
    }
  }
}

TrialWorld makeTrialWorld(WorldCache& worlds, const objects::ObjectInstance& o, const Placement& placement, unsigned seed) {
  const Scenario& s = worlds.scenario();
  sim::KinectNoiseOptions noise = worlds.simOptions().kinect_noise;
  noise.seed = seed;
  TrialWorld w;
  w.distractors = distractorsOf(s, o, placement, worlds.simOptions().table, seed, worlds.scenarioPath());
  w.robot = std::make_unique<sim::MujocoRobot>(
      w.distractors.empty() ? worlds.world(o) : worlds.world(o, placement, w.distractors), noise);
  w.robot->placeFreeBody(kTargetBody, objectPose(placement, w.robot->options(), o));
  w.robot->step(static_cast<int>(std::lround(s.settle_time / w.robot->model()->opt.timestep)));
  const Eigen::Isometry3d T_world_base = w.robot->T_world_base();
  w.T_base_object = T_world_base.inverse() * sim::bodyPose(*w.robot, kTargetBody);
  w.rest_z = sim::bodyPose(*w.robot, kTargetBody).translation().z();
  for (std::size_t k = 0; k < w.distractors.size(); ++k)
    w.distractor_rest.push_back(sim::bodyPose(*w.robot, kDistractorBody + std::to_string(k)).translation());

  w.pick = pickOptionsFor(s, w.robot->options(), T_world_base, seed);
  return w;
}

namespace {
constexpr int kVideoWidth = 640, kVideoHeight = 480;
constexpr double kVideoFps = 30.0;
}  // namespace

TrialVideo::TrialVideo(sim::MujocoRobot& robot, const std::string& path, const Eigen::Vector3d& lookat, double distance,
                       double azimuth)
    : robot_(robot), recorder_(std::make_unique<sim::VideoRecorder>(path, kVideoWidth, kVideoHeight, kVideoFps)) {
  view_.lookat = lookat;
  view_.distance = distance;
  view_.azimuth = azimuth;
  view_.elevation = -25.0;
  // The scene as the trial starts: a trial that ends before the simulation moves (e.g. at IK)
  // still gets a video.
  recorder_->addFrame(robot_.renderView(kVideoWidth, kVideoHeight, view_));
  robot_.setObserver(1.0 / kVideoFps, [this](const mjModel*, const mjData*) {
    recorder_->addFrame(robot_.renderView(kVideoWidth, kVideoHeight, view_));
  });
}

TrialVideo::~TrialVideo() { robot_.setObserver(0.0, nullptr); }

void TrialVideo::finish() {
  robot_.setObserver(0.0, nullptr);
  // The end held for a second, so that the last state can be seen.
  const std::vector<std::uint8_t> last = robot_.renderView(kVideoWidth, kVideoHeight, view_);
  for (int k = 0; k < kVideoFps; ++k) recorder_->addFrame(last);
  recorder_->finish();
}

shape::ControlPoses trueControlPoses(const objects::ObjectInstance& o, const Eigen::Isometry3d& T) {
  return {T * o.left.T_object_pregrasp, T * o.left.T_object_grasp, T * o.right.T_object_pregrasp,
          T * o.right.T_object_grasp};
}

void checkGraspReach(const Scenario& s, const sim::SimOptions& so, const kinematics::RobotModel& model,
                     const std::vector<objects::ObjectInstance>& instances, const std::string& path) {
  if (!s.meshes.empty() || instances.empty()) return;
  struct Point {
    Placement place;
    std::string key;
  };
  std::vector<Point> points;
  std::size_t tried = std::min<std::size_t>(instances.size(), kReachCheckInstances);
  const bool region = s.placement.has_value();
  if (region) {
    const PlacementRegion& r = *s.placement;
    const double yaw = 0.5 * (r.yaw[0] + r.yaw[1]);
    points.push_back({{0.5 * (r.x[0] + r.x[1]), 0.5 * (r.y[0] + r.y[1]), yaw}, "placement"});
    for (const double x : r.x)
      for (const double y : r.y) points.push_back({{x, y, yaw}, "placement"});
    tried = std::min<std::size_t>(tried, 2);
  } else {
    for (std::size_t k = 0; k < s.yaws.size(); ++k)
      points.push_back({{s.x, s.y, s.yaw_offset + s.yaws[k]}, "yaws[" + std::to_string(k) + "]"});
  }
  WorldCache worlds(s, so, path);
  std::string last_failure;
  auto reached = [&](const Placement& place) {
    for (std::size_t i = 0; i < tried; ++i) {
      TrialWorld w = makeTrialWorld(worlds, instances[i], place, s.seed);
      const pipeline::GraspConfigurations ik = trueGraspIk(model, w, instances[i]);
      if (ik.failure.empty()) return true;
      last_failure = instances[i].name + ": " + ik.failure;
    }
    return false;
  };
  auto where = [](const Placement& p) {
    char text[96];
    std::snprintf(text, sizeof text, "x %.3f, y %.3f, yaw %.3f", p.x, p.y, p.yaw);
    return std::string(text);
  };
  const std::string advice = "; 'dualpick bench reach --category " + s.category + "' maps where the arms reach";
  if (region) {
    for (const Point& p : points)
      if (reached(p.place)) return;
    throw std::runtime_error("scenario '" + path + "': 'placement': the arms reach the true grasps of its first " +
                             std::to_string(tried) + " instance(s) at none of its centre (" + where(points.front().place) +
                             ") and corners: " + last_failure + advice);
  }
  for (const Point& p : points)
    if (!reached(p.place))
      throw std::runtime_error("scenario '" + path + "': '" + p.key + "' (" + where(p.place) + "): the arms reach the true grasps of none of its first " +
                               std::to_string(tried) + " instance(s): " + last_failure + advice);
}

pipeline::GraspTargets trueGraspTargets(const objects::ObjectInstance& o, const Eigen::Isometry3d& T,
                                        double nominal_bar_radius) {
  pipeline::GraspTargets t;
  t.poses = trueControlPoses(o, T);
  t.bar_axis_point = {o.left.palm_contact + nominal_bar_radius * Eigen::Vector3d::UnitX(),
                      o.right.palm_contact + nominal_bar_radius * Eigen::Vector3d::UnitX()};
  return t;
}

pipeline::GraspConfigurations trueGraspIk(const kinematics::RobotModel& model, const TrialWorld& world,
                                          const objects::ObjectInstance& instance) {
  const pipeline::GraspTargets targets =
      pipeline::pressed(trueGraspTargets(instance, world.T_base_object, world.pick.nominal_bar_radius), world.pick.press);
  return pipeline::solveGraspIk(model, targets, world.robot->robotPositions(), world.pick);
}

}  // namespace dualpick::eval
