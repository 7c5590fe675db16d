// dualpick bench sim: physics and rendering throughput of the robot at the table with both
// hands moving, against the reference model (auto-converted 2018 URDF) stepped in the same
// process when ../shared/assets is present.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/reference_problems.h"
#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/sim_kinect.h"

namespace dualpick::eval {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct SimRun {
  double steps_per_second = 0, realtime_factor = 0, contacts_per_step = 0;
};

SimRun benchProject(sim::MujocoRobot& robot, int steps) {
  robot.teleport(armJoints(), table1Start());
  const auto& layout = robot.layout();
  std::vector<std::string> hand;
  Eigen::VectorXd lo, hi;
  std::vector<double> l, h;
  for (const auto* joints : {&layout.left_hand, &layout.right_hand})
    for (const int j : *joints) {
      const auto& joint = robot.robotModel().joints()[j];
      hand.push_back(joint.name);
      l.push_back(joint.lower);
      h.push_back(joint.upper);
    }
  lo = Eigen::Map<Eigen::VectorXd>(l.data(), static_cast<Eigen::Index>(l.size()));
  hi = Eigen::Map<Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
  const Eigen::VectorXd arms0 = table1Start();
  const double dt = robot.model()->opt.timestep;
  long contacts = 0;
  const auto t0 = Clock::now();
  for (int k = 0; k < steps; ++k) {
    if (k % 10 == 0) {  // targets change at 50 Hz, as a controller would stream them
      const double t = k * dt;
      const double s = 0.5 - 0.5 * std::cos(2.0 * M_PI * t / 2.0);  // fingers close and open every 2 s
      robot.setTargets(hand, lo + 0.8 * s * (hi - lo));
      Eigen::VectorXd arms = arms0;
      arms.array() += 0.15 * std::sin(2.0 * M_PI * t / 3.0);
      robot.setTargets(armJoints(), arms);
    }
    robot.step(1);
    contacts += robot.contactCount();
  }
  const double wall = seconds(t0, Clock::now());
  SimRun run;
  run.steps_per_second = steps / wall;
  run.realtime_factor = run.steps_per_second * dt;
  run.contacts_per_step = static_cast<double>(contacts) / steps;
  return run;
}

// Milliseconds per trial-video frame (640x480, the trial videos' size), after one untimed frame.
double videoFrameMs(sim::SimKinect& camera, const mjData* data, int frames) {
  sim::ViewCamera view;
  view.label = "approach";
  camera.renderRgb(data, 640, 480, view);
  const auto t0 = Clock::now();
  for (int i = 0; i < frames; ++i) camera.renderRgb(data, 640, 480, view);
  return 1e3 * seconds(t0, Clock::now()) / frames;
}

SimRun benchReference(const std::string& path, int steps) {
  auto model = sim::loadModelFromFile(path);
  auto data = sim::makeData(model.get());
  long contacts = 0;
  const auto t0 = Clock::now();
  for (int k = 0; k < steps; ++k) {
    mj_step(model.get(), data.get());
    contacts += data->ncon;
  }
  const double wall = seconds(t0, Clock::now());
  SimRun run;
  run.steps_per_second = steps / wall;
  run.realtime_factor = run.steps_per_second * model->opt.timestep;
  run.contacts_per_step = static_cast<double>(contacts) / steps;
  return run;
}

}  // namespace

Runner setupBenchSim(CLI::App& simcmd_app) {
  CLI::App* simcmd = &simcmd_app;
  struct Args {
    std::string options, json, reference;
    int steps = 20000, frames = 20, repeats = 3;
  };
  auto a = std::make_shared<Args>();
  a->reference = std::string(DUALPICK_ASSETS_DIR) + "/robot/centauro/mjcf/"
                 "centauro_upper_body.autoconverted.xml";
  simcmd->add_option("--options", a->options, "Simulation options YAML")->check(CLI::ExistingFile);
  simcmd->add_option("--json", a->json, "Write the results as JSON to this file");
  simcmd->add_option("--steps", a->steps, "Physics steps to time")->check(CLI::PositiveNumber);
  simcmd->add_option("--frames", a->frames, "Kinect frames to time")->check(CLI::PositiveNumber);
  simcmd->add_option("--repeats", a->repeats, "Interleaved runs of each model; the fastest counts")
      ->check(CLI::PositiveNumber);
  simcmd->add_option("--reference", a->reference, "Baseline MJCF stepped in the same process (skipped if absent)");
  return [a]() {
    const sim::SimOptions sim_options = simOptionsFrom(a->options);
    sim::MujocoRobot robot(sim_options);
    const bool have_reference = std::filesystem::exists(a->reference);
    // Interleaved so that a slow spell of a shared machine hits both models alike.
    SimRun ours, ref;
    for (int r = 0; r < a->repeats; ++r) {
      robot.reset();
      const SimRun run = benchProject(robot, a->steps);
      if (run.steps_per_second > ours.steps_per_second) ours = run;
      if (!have_reference) continue;
      const SimRun base = benchReference(a->reference, a->steps);
      if (base.steps_per_second > ref.steps_per_second) ref = base;
    }
    robot.captureRgbd();  // the first frame creates the GL context: not part of the timing
    const auto t0 = Clock::now();
    for (int i = 0; i < a->frames; ++i) {
      const auto frame = robot.captureRgbd();
      if (!frame.ok) throw std::runtime_error("Kinect frame failed: " + frame.reason);
    }
    const double frame_ms = 1e3 * seconds(t0, Clock::now()) / a->frames;
    // Video frames: ours (SimKinectOptions::view_samples) against MuJoCo's default multisampling.
    sim::SimKinectOptions view_options;
    view_options.intrinsics = sim_options.kinect;
    sim::SimKinect ours_view(robot.model(), view_options);
    view_options.view_samples = 4;
    sim::SimKinect msaa(robot.model(), view_options);
    double video_ms = 1e30, msaa_ms = 1e30;
    for (int r = 0; r < a->repeats; ++r) {
      video_ms = std::min(video_ms, videoFrameMs(ours_view, robot.data(), a->frames));
      msaa_ms = std::min(msaa_ms, videoFrameMs(msaa, robot.data(), a->frames));
    }

    nlohmann::json out = {{"steps_per_second", ours.steps_per_second},
                          {"realtime_factor", ours.realtime_factor},
                          {"kinect_frame_ms", frame_ms},
                          {"video_frame_ms", video_ms},
                          {"video_frame_ms_msaa4", msaa_ms},
                          {"contacts_per_step", ours.contacts_per_step},
                          {"steps", a->steps},
                          {"repeats", a->repeats},
                          {"timestep", robot.model()->opt.timestep},
                          {"nv", robot.model()->nv},
                          {"ngeom", robot.model()->ngeom}};
    spdlog::info("dualpick model: {:.0f} steps/s ({:.1f}x real time), {:.2f} contacts/step, Kinect frame {:.1f} ms",
                 ours.steps_per_second, ours.realtime_factor, ours.contacts_per_step, frame_ms);
    spdlog::info("video frame (640x480): {:.1f} ms with {} samples, {:.1f} ms with 4; ratio {:.2f}", video_ms,
                 ours_view.options().view_samples, msaa_ms, msaa_ms / video_ms);
    if (have_reference) {
      out["baseline"] = {{"model", a->reference},
                         {"steps_per_second", ref.steps_per_second},
                         {"realtime_factor", ref.realtime_factor},
                         {"contacts_per_step", ref.contacts_per_step}};
      out["speedup_vs_baseline"] = ours.steps_per_second / ref.steps_per_second;
      spdlog::info("baseline (auto-converted 2018 URDF, passive): {:.0f} steps/s ({:.1f}x real time), {:.2f} "
                   "contacts/step; ratio ours/baseline = {:.2f}",
                   ref.steps_per_second, ref.realtime_factor, ref.contacts_per_step,
                   ours.steps_per_second / ref.steps_per_second);
    } else {
      spdlog::warn("baseline model '{}' not found: no ratio", a->reference);
    }
    if (!a->json.empty()) writeResult(a->json, out);
    return 0;
  };
}

}  // namespace dualpick::eval
