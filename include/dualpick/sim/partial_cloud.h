// Single-view partial clouds of an object on the table as the simulated Kinect v2 sees it
// (with its noise model), for shape-space fitting tests and training data. The object is
// segmented by GROUND TRUTH (its simulated pose and bounding box), which is fine for training
// data but not a perception result. Pure function of its inputs (deterministic for a given
// SimOptions::kinect_noise.seed); builds its own MuJoCo world and GL context per call; call
// from one thread at a time (concurrent off-screen rendering is untested).
#pragma once

#include "dualpick/robot/rgbd_frame.h"

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::sim {

struct PartialCloudOptions {
  // Where the object's canonical origin (its bottom) is put, world frame; the default is on
  // the table top (0.80 m) in front of the robot. The object's collision model is lifted so
  // that its lowest point rests there.
  Eigen::Vector3d position_world{0.9, 0.0, 0.80};
  double yaw = 0.0;           // rad about world z
  SimOptions sim;             // world and Kinect (intrinsics, noise and its seed)
  double crop_margin = 0.01;  // m, growth of the object's bounding box when cropping
  double settle_time = 0.3;   // s of physics before the capture
  // m: points below table top + this are dropped. 6 mm is ~3.5 sigma of the Kinect's axial
  // noise at ~0.7 m; 3 mm leaves ~1 % noisy table points around the object's foot.
  double table_clearance = 0.006;
};

enum class PartialCloudStatus { kOk, kCaptureFailed, kObjectLost };
const char* toString(PartialCloudStatus status);

struct PartialCloud {
  PartialCloudStatus status = PartialCloudStatus::kOk;
  std::string reason;                          // empty when ok
  std::vector<Eigen::Vector3d> points_object;  // canonical object frame (settled pose)
  std::vector<Eigen::Vector3d> points_camera;  // Kinect optical frame, same order
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();  // settled pose
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  int valid_pixels = 0;  // valid depth pixels in the whole frame
  robot::RgbdFrame frame;  // the captured frame, depth only (what the camera saw empty)
  // The object's pixels without depth (row-major indices; nearer than the Kinect's minimum depth,
  // or no return): those whose sight line meets the object's surface, as a segmentation would
  // label them.
  std::vector<int> depthless_pixels;
};

// Builds a MujocoRobot with the object (sim::objectMjcf) at position_world rotated by yaw,
// steps settle_time, captures one noisy Kinect frame, back-projects every valid pixel and
// keeps those inside the object's bounding box in its settled pose (the object-frame box of
// its surface, grown by crop_margin) and above the table top + table_clearance.
// kObjectLost: the object moved more than 5 cm while settling (e.g. placed off the table).
// Throws std::invalid_argument naming the option out of range (crop_margin, settle_time,
// table_clearance, position_world, yaw) and whatever objectMjcf / MujocoRobot throw.
PartialCloud partialCloud(const objects::ObjectInstance& instance, const PartialCloudOptions& options = {});

}  // namespace dualpick::sim
