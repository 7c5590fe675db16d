// What else stands on the table: the points of every segmented object but the one to pick, as
// obstacles for the arms (a box or another tool beside it). Labels, not geometry, tell them from
// the robot's own arms and the table (both background to the segmenter), so no self-filter is
// needed. Pure function; thread-safe.
#pragma once

#include <Eigen/Core>

#include "dualpick/core/perception/dominant_object.h"
#include "dualpick/core/perception/labels.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::perception {

struct SceneObstacleOptions {
  double voxel = 0.02;             // m: one point per occupied voxel
  // Points this near the picked object's own points are left to it (pixels at its silhouette the
  // segmenter gave another class), so that no obstacle sits where a hand must close.
  double object_clearance = 0.03;  // m
  double min_height = 0.01;        // m above the support plane: lower points are the table
  double max_distance = 0.6;       // m from the object's centroid (horizontally): beyond, no arm goes
  int min_voxel_pixels = 4;        // fewer pixels in a voxel: a stray label, not an object
};

// Points (N x 3, robot base frame, one per voxel) of the pixels labelled with any object class
// but those of `target.region`, with valid depth, higher than min_height above support_height
// and within max_distance of the centroid of object_points_base (N x 3), in voxels of at least
// min_voxel_pixels such pixels. Empty when there are
// none. Throws std::invalid_argument when labels, mask and frame differ in size.
Eigen::MatrixXd sceneObstacles(const LabelImage& labels, const ObjectMask& target, const robot::RgbdFrame& frame,
                               const Eigen::MatrixXd& object_points_base, double support_height,
                               const SceneObstacleOptions& options = {});

}  // namespace dualpick::perception
