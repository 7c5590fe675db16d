// dualpick demo: the foundation end to end. Loads the robot at the table, captures a Kinect
// frame, runs a dual-arm motion (below the table -> hands in front of the chest -> lifted ->
// back) with both hands closing and opening, and writes PNGs, an mp4 and a JSON summary.
// Runs on any robot backend (--backend sim|ros); the mp4 needs the simulation.
#include <spdlog/spdlog.h>

#include <yaml-cpp/yaml.h>

#include <memory>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/robot_backends.h"
#include "dualpick/sim/image_io.h"
#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/sim_kinect.h"
#include "dualpick/sim/video_recorder.h"

namespace dualpick::eval {
namespace {

struct DemoMotion {
  std::vector<std::string> joints;
  std::vector<Eigen::VectorXd> reach, lift;
};

// Reads scenarios/demo_motion.yaml; errors name the file and the field.
DemoMotion loadMotion(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("motion '" + path + "': " + e.what());
  }
  DemoMotion motion;
  try {
    motion.joints = root["joints"].as<std::vector<std::string>>();
    for (const char* key : {"reach", "lift"}) {
      auto& list = std::string(key) == "reach" ? motion.reach : motion.lift;
      for (const auto& row : root[key].as<std::vector<std::vector<double>>>()) {
        if (row.size() != motion.joints.size())
          throw std::runtime_error("motion '" + path + "': a '" + key + "' waypoint has " + std::to_string(row.size()) +
                                   " values for " + std::to_string(motion.joints.size()) + " joints");
        list.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), static_cast<Eigen::Index>(row.size())));
      }
      if (list.size() < 2) throw std::runtime_error("motion '" + path + "': '" + key + "' needs two waypoints or more");
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("motion '" + path + "': missing or malformed 'joints', 'reach' or 'lift': " + e.what());
  }
  return motion;
}

nlohmann::json toJson(const robot::ExecutionResult& r) {
  return {{"ok", r.ok()},
          {"reason", r.reason},
          {"duration_s", r.duration},
          {"max_tracking_error_rad", r.max_tracking_error},
          {"rms_tracking_error_rad", r.rms_tracking_error},
          {"final_error_rad", r.final_error}};
}

}  // namespace

Runner setupDemo(CLI::App& app) {
  struct Args {
    std::string options, out = "results/demo", backend = "sim", ros_config;
    std::string motion = std::string(DUALPICK_SOURCE_DIR) + "/scenarios/demo_motion.yaml";
    bool video = true;
    int width = 640, height = 480;
    double fps = 30.0, speed = 0.35;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--options", a->options, "Simulation options YAML")->check(CLI::ExistingFile);
  app.add_option("--backend", a->backend, "Robot backend")->check(CLI::IsMember(robotBackendNames()));
  app.add_option("--ros-config", a->ros_config, "ROS backend options YAML (hardware/config/centauro_ros.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--out", a->out, "Output directory");
  app.add_option("--motion", a->motion, "Joint waypoints of the motion (YAML)")->check(CLI::ExistingFile);
  app.add_flag("!--no-video", a->video, "Skip the mp4");
  app.add_option("--fps", a->fps, "Video frame rate")->check(CLI::PositiveNumber);
  app.add_option("--speed", a->speed, "Fraction of the joint velocity limits")->check(CLI::Range(0.01, 1.0));
  return [a]() {
    const DemoMotion motion = loadMotion(a->motion);
    makeDirectories(a->out);
    RobotBackendOptions backend;
    backend.backend = a->backend;
    backend.sim_options = a->options;
    backend.ros_config = a->ros_config;
    const std::unique_ptr<robot::RobotInterface> robot_owner = makeRobot(backend);
    robot::RobotInterface& robot = *robot_owner;
    auto* const sim_robot = dynamic_cast<sim::MujocoRobot*>(robot_owner.get());  // null on a real robot
    spdlog::info("backend {}", a->backend);
    nlohmann::json summary;

    // 1. One Kinect frame from the start pose.
    const auto frame = robot.captureRgbd();
    if (!frame.ok) throw std::runtime_error("Kinect frame failed: " + frame.reason);
    const auto& f = frame.frame;
    const int w = f.intrinsics.width, h = f.intrinsics.height;
    sim::writePngRgb(a->out + "/kinect_rgb.png", w, h, f.rgb);
    sim::writePngRgb(a->out + "/kinect_depth.png", w, h, sim::colourizeDepth(f.depth, f.intrinsics.min_depth, 2.5));
    sim::writePngDepth16(a->out + "/kinect_depth16.png", f);
    size_t valid = 0;
    for (const float z : f.depth) valid += z > 0 ? 1 : 0;
    const Eigen::Vector3d p = f.T_base_camera.translation();
    summary["kinect"] = {{"width", w},
                         {"height", h},
                         {"valid_fraction", static_cast<double>(valid) / f.depth.size()},
                         {"T_base_camera_translation", {p.x(), p.y(), p.z()}}};
    spdlog::info("Kinect frame {}x{}, {:.1f}% valid depth, camera at ({:.3f}, {:.3f}, {:.3f}) in the base frame", w, h,
                 100.0 * valid / f.depth.size(), p.x(), p.y(), p.z());

    // 2. The dual-arm motion, filmed.
    std::unique_ptr<sim::VideoRecorder> video;
    if (a->video && !sim_robot) spdlog::warn("no video: the '{}' backend renders no views", a->backend);
    if (a->video && sim_robot) {
      video = std::make_unique<sim::VideoRecorder>(a->out + "/demo.mp4", a->width, a->height, a->fps);
      sim::ViewCamera view;  // free camera in front of the robot, to its right, looking back at it
      view.lookat = Eigen::Vector3d(0.55, 0.0, 1.0);
      view.distance = 2.3;
      view.azimuth = 145.0;
      view.elevation = -22.0;
      sim_robot->setObserver(1.0 / a->fps, [sim_robot, &video, a, view](const mjModel*, const mjData*) {
        video->addFrame(sim_robot->renderView(a->width, a->height, view));
      });
    }
    const auto state = robot.jointState();
    Eigen::VectorXd vmax(static_cast<Eigen::Index>(motion.joints.size()));
    for (size_t i = 0; i < motion.joints.size(); ++i) {
      const auto it = std::find(state.names.begin(), state.names.end(), motion.joints[i]);
      if (it == state.names.end()) throw std::runtime_error("motion '" + a->motion + "': unknown joint '" + motion.joints[i] + "'");
      vmax[static_cast<Eigen::Index>(i)] = state.velocity_limit[it - state.names.begin()];
    }
    nlohmann::json motions = nlohmann::json::array();
    auto move = [&](const std::string& name, const std::vector<Eigen::VectorXd>& waypoints) {
      const auto r = robot.execute(robot::JointTrajectory::timeParametrised(motion.joints, waypoints, vmax, a->speed));
      spdlog::info("{}: {} in {:.2f} s, tracking max {:.4f} rad rms {:.4f} rad, final {:.4f} rad", name, r.reason,
                   r.duration, r.max_tracking_error, r.rms_tracking_error, r.final_error);
      nlohmann::json j = toJson(r);
      j["name"] = name;
      motions.push_back(j);
      return r.ok();
    };
    nlohmann::json hand_results = nlohmann::json::array();
    auto hands = [&](const std::string& posture) {
      for (const auto arm : {robot::Arm::kLeft, robot::Arm::kRight}) {
        const auto r = posture == "open" ? robot.openHand(arm) : robot.closeHand(arm, posture, 1.0);
        const char* side = arm == robot::Arm::kLeft ? "left" : "right";
        spdlog::info("{} hand {}: {}", side, posture, r.reason);
        hand_results.push_back({{"hand", side}, {"posture", posture}, {"ok", r.ok()}, {"reason", r.reason}});
      }
    };
    auto reversed = [](std::vector<Eigen::VectorXd> v) {
      std::reverse(v.begin(), v.end());
      return v;
    };
    bool ok = move("reach above the table", motion.reach);
    if (ok) ok = move("lift both hands", motion.lift);
    if (ok) hands("power");
    if (ok) hands("open");
    if (ok) ok = move("lower both hands", reversed(motion.lift));
    if (ok) ok = move("return below the table", reversed(motion.reach));
    if (sim_robot) sim_robot->setObserver(0.0, nullptr);
    summary["motions"] = motions;
    summary["hands"] = hand_results;
    if (video) {
      video->finish();
      summary["video"] = {{"path", video->path()}, {"frames", video->frames()}};
      spdlog::info("wrote {} ({} frames)", video->path(), video->frames());
    }
    summary["backend"] = a->backend;
    summary["ok"] = ok;
    writeResult(a->out + "/summary.json", summary);
    spdlog::info("wrote {}/summary.json", a->out);
    return ok ? 0 : 2;
  };
}

}  // namespace dualpick::eval
