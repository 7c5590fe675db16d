// The object's point cloud in the robot base frame from a mask and the registered depth (PCL
// voxel grid and statistical outlier removal). Pure function; thread-safe.
#pragma once

#include <Eigen/Core>
#include <string>

#include "dualpick/core/perception/dominant_object.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::perception {

struct ObjectCloudOptions {
  double voxel = 0.004;        // m, voxel grid leaf
  // Statistical outlier removal: k nearest, and points farther than mean + this many sigma are
  // removed. Lenient: a can's spout (a 1-2 cm tube) must survive, it gives the yaw.
  int outlier_neighbours = 8;
  double outlier_stddev = 3.0;
  int min_points = 30;          // fewer points after filtering: kTooFewPoints
};

enum class ObjectCloudStatus { kOk, kEmptyMask, kNoValidDepth, kTooFewPoints, kBadInput };
const char* toString(ObjectCloudStatus status);

struct ObjectCloudResult {
  ObjectCloudStatus status = ObjectCloudStatus::kOk;
  std::string reason;
  Eigen::MatrixXd points_base;  // N x 3, robot base frame
  int raw_points = 0;           // masked pixels with valid depth
  bool ok() const { return status == ObjectCloudStatus::kOk; }
};

ObjectCloudResult objectCloud(const robot::RgbdFrame& frame, const ObjectMask& mask,
                              const ObjectCloudOptions& options = {});

}  // namespace dualpick::perception
