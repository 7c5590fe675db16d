// The object's point cloud in the robot base frame from a mask and the registered depth (PCL
// voxel grid and statistical outlier removal). Pure function; thread-safe.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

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
  // The supporting plane's height: the depth in a ring of pixels round the object's region, the
  // densest height bin along up_base (the table round the object; the segmentation and the mask's
  // erosion lose the object's lowest centimetres, so its own points put the origin too high).
  Eigen::Vector3d up_base = Eigen::Vector3d::UnitZ();
  int support_ring_px = 8;      // ring width round the dominant region
  double support_bin = 0.01;    // m, height histogram bin
  int support_min_points = 40;  // ring points in the densest bin and its neighbours, fewer: none found
};

enum class ObjectCloudStatus { kOk, kEmptyMask, kNoValidDepth, kTooFewPoints, kBadInput };
const char* toString(ObjectCloudStatus status);

struct ObjectCloudResult {
  ObjectCloudStatus status = ObjectCloudStatus::kOk;
  std::string reason;
  Eigen::MatrixXd points_base;  // N x 3, robot base frame
  int raw_points = 0;           // masked pixels with valid depth
  // Pixels of the object's region (before the mask's erosion) without depth: a surface nearer
  // than the camera's min_depth returns none, so a large share says the object is too near to see.
  int region_without_depth = 0;
  std::vector<int> depthless_pixels;  // those pixels, row-major indices (v * width + u)
  // Height (along up_base, base frame) of the plane round the object; NaN when the ring shows none.
  double support_height = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return status == ObjectCloudStatus::kOk; }
};

ObjectCloudResult objectCloud(const robot::RgbdFrame& frame, const ObjectMask& mask,
                              const ObjectCloudOptions& options = {});

}  // namespace dualpick::perception
