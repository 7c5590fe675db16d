// Object detection for the pick loop: from one registered RGB-D frame to the object's points in
// the robot base frame and a starting pose for shape registration. One registry entry per
// detector (names come from the entries). Detectors are values built per trial; not
// thread-safe (one per thread).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dualpick/core/perception/scene_obstacles.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::pipeline {

// The supporting surface in the base frame: points of the object are above it and within its
// extent (x, y), the rest of the scene (robot below it, floor) is not.
struct TableRegion {
  double top_z = 0.0;                       // m, base frame
  double min_x = 0.0, max_x = 0.0;          // m
  double min_y = 0.0, max_y = 0.0;          // m
};

struct DetectorOptions {
  TableRegion table;
  double clearance = 0.008;      // m above the top: table points and their noise stay out
  double max_height = 0.6;       // m above the top: nothing of the robot's head or arms above
  double voxel = 0.005;          // m, grid of the returned cloud
  double cluster_gap = 0.04;     // m, points closer than this belong to one object (depth shadows split parts)
  int min_points = 50;           // fewer points: no object
  std::string weights;           // network detector: segmentation weights file
  perception::SceneObstacleOptions obstacles;  // network detector: the other objects' points
};

enum class DetectionStatus { kDetected, kNoObject, kInvalidInput, kModelError };
const char* toString(DetectionStatus status);

struct Detection {
  DetectionStatus status = DetectionStatus::kInvalidInput;
  std::string reason;
  Eigen::MatrixXd points_base = Eigen::MatrixXd(0, 3);  // N x 3, the dominant object
  // N x 3, one per voxel: what else stands on the table near it (the network detector's other
  // classes: distractors, other categories); obstacles for the arms. Empty for the tabletop
  // detector, which knows no classes and keeps its largest cluster only.
  Eigen::MatrixXd obstacle_points_base = Eigen::MatrixXd(0, 3);
  // The object's pixels (row-major indices) without depth: a surface nearer than the camera's
  // minimum depth, or no return (perception::unseenRays). Empty for the tabletop detector, which sees depth only.
  std::vector<int> depthless_pixels;
  // Translation: the object's origin on the table; rotation: a yaw about base z (the table
  // normal) along the points' principal axis (the pick loop chooses the yaw again on the
  // category's shape, perception/template_yaw.h, so its sign may be either).
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
  double segmentation_s = 0.0, cloud_s = 0.0, pose_s = 0.0;
  bool ok() const { return status == DetectionStatus::kDetected; }
};

class ObjectDetector {
 public:
  virtual ~ObjectDetector() = default;
  virtual Detection detect(const robot::RgbdFrame& frame, const std::string& category) = 0;
};

struct DetectorEntry {
  const char* name;
  const char* description;
  bool reads_colour;  // false: depth only (the pick loop then captures no colour)
  // Throws std::runtime_error naming the option or file it cannot use.
  std::unique_ptr<ObjectDetector> (*make)(const DetectorOptions& options);
};
const std::vector<DetectorEntry>& detectors();
const DetectorEntry& detector(const std::string& name);  // throws std::invalid_argument listing the names

// The entries' factories (tabletop_detector.cc, network_detector.cc).
std::unique_ptr<ObjectDetector> makeTabletopDetector(const DetectorOptions& options);
std::unique_ptr<ObjectDetector> makeNetworkDetector(const DetectorOptions& options);

// The yaw (mod pi) of the principal axis of the points' footprint (x, y; base frame, N x 3).
double principalYaw(const Eigen::MatrixXd& points_base);

}  // namespace dualpick::pipeline
