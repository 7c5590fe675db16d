// Simulated Kinect v2: registered colour + depth from an MJCF camera, rendered headless with
// OSMesa, with the Fankhauser et al. noise model. A SimKinect renders in the OpenGL context of
// the thread that made it (OffscreenContext::thisThread) and owns its random engine: use it from
// that thread only. Not copyable.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dualpick/robot/rgbd_frame.h"
#include "dualpick/sim/kinect_noise.h"
#include "dualpick/sim/offscreen_context.h"

namespace dualpick::sim {

struct SimKinectOptions {
  robot::CameraIntrinsics intrinsics;  // Kinect v2 depth camera defaults; fx must equal fy
  std::string camera = "kinect2";      // MJCF camera; its fovy must match the intrinsics
  KinectNoiseOptions noise;            // its seed seeds the SimKinect's engine
  double fovy_tolerance_deg = 0.05;    // allowed |MJCF fovy - 2 atan(height / 2 / fy)|
  bool show_sites = false;             // sites are not physical: hidden from the sensor
  // Multisampling of renderRgb's frames (trial videos). 0: under software GL a 640x480 frame
  // takes about half the time of MuJoCo's default 4, and looks alike (`bench sim` times both).
  int view_samples = 0;
};

// A view for video frames: a named MJCF camera, or (when fixed_camera is empty) MuJoCo's free
// camera looking at `lookat` from `distance` metres, azimuth/elevation in degrees.
struct ViewCamera {
  std::string fixed_camera;
  Eigen::Vector3d lookat = Eigen::Vector3d(0.6, 0.0, 0.9);
  double distance = 2.8;
  double azimuth = 200.0;
  double elevation = -25.0;
  std::string label;  // drawn at the top left when not empty (stage names in trial videos)
};

// Renders the camera with an off-axis frustum built from the intrinsics, so that the principal
// point lands exactly at (cx, cy) and the focal length is exactly fx = fy (no crop, no warp):
// after mjv_updateScene, the GL camera's frustum_center/bottom/top are replaced by
//   center = n (W - 2 cx - 1) / (2 fx),  top = n (cy + 0.5) / fy,  bottom = -n (H - cy - 0.5) / fy
// (n = near clip; pixel index u has its centre at window coordinate u + 0.5).
class SimKinect {
 public:
  // Throws std::out_of_range when the camera is missing, std::invalid_argument when its fovy
  // does not match the intrinsics (naming the camera and both values), when fx != fy, or when
  // the model's clip planes (visual/map znear, zfar times statistic extent) do not contain
  // [min_depth, max_depth]; std::runtime_error when OpenGL/OSMesa fails. The model must outlive
  // this object.
  // sensor: render state from makeSensorContext for a model with the same visual assets (a copy
  // of one compiled world), made in this thread; shared instead of built again. Throws
  // std::invalid_argument when its buffer or its model's counts do not match.
  explicit SimKinect(const mjModel* model, SimKinectOptions options = {}, std::shared_ptr<RenderContext> sensor = nullptr);
  // The sensor's render state for `model` (mjvScene, mjrContext with a buffer of the intrinsics'
  // size) in the calling thread's GL context (OffscreenContext::thisThread). mjr_makeContext
  // takes 30-70 ms of a pick world under software GL; a batch builds a robot per trial from a
  // few compiled worlds. The model must outlive it; destroy it with that context current.
  static std::shared_ptr<RenderContext> makeSensorContext(const mjModel* model, const SimKinectOptions& options);
  ~SimKinect();
  SimKinect(const SimKinect&) = delete;
  SimKinect& operator=(const SimKinect&) = delete;

  // One frame from the state in `data` (kinematics must be current: mj_forward or mj_step done).
  // T_base_world maps world coordinates into the robot base frame. mjv_updateScene needs a
  // non-const mjData; it only reads it, except that it may set data->warning[mjWARN_VGEOMFULL].
  // colour = false: RgbdFrame::rgb is left empty and no shadows are drawn (a third faster; the
  // depth is the same).
  robot::RgbdFrame render(const mjData* data, double stamp, const Eigen::Isometry3d& T_base_world, bool colour = true);

  // RGB (row 0 at the top, 3 bytes a pixel) of any view, for videos; grows an internal
  // off-screen buffer as needed. Throws std::invalid_argument for a non-positive size and
  // std::out_of_range for an unknown camera name.
  std::vector<std::uint8_t> renderRgb(const mjData* data, int width, int height, const ViewCamera& view);

  // Optical frame (z forward, x right, y down) of the sensor camera in the world.
  Eigen::Isometry3d worldCameraPose(const mjData* data) const;

  const SimKinectOptions& options() const { return options_; }
  void reseed(std::uint64_t seed) { rng_.seed(seed); }

 private:
  const mjModel* model_;
  SimKinectOptions options_;
  int camera_id_ = -1;
  std::mt19937_64 rng_;
  std::shared_ptr<OffscreenContext> gl_;  // the thread's (OffscreenContext::thisThread)
  std::shared_ptr<RenderContext> sensor_;
  std::unique_ptr<RenderContext> video_;
  std::vector<float> raw_depth_;
};

}  // namespace dualpick::sim
