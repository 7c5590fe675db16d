// Initial 6D pose of an object from its points: translation from the points, yaw from their
// principal components about the table normal, the sign resolved by the category's asymmetry.
// The starting pose for shape registration. Pure function; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>

namespace dualpick::perception {

// What the category's canonical frame looks like from its lowest points (both categories have
// their origin under the bulk of their lowest part: a can's body, a drill's battery).
struct CategoryPosePrior {
  double slice_height = 0.04;  // m: points this far above the bottom give the horizontal centre
  // The camera sees only the near side of that slice: its centre is moved this far (m) away from
  // the camera, horizontally (measured on training scenes with bench perception).
  double view_offset = 0.04;
  // > 0: +x points from the centre to the mean of this fraction of the points farthest from it
  // horizontally (a can's spout tip reaches farthest); 0: the principal axis of all points, its
  // sign towards the longer side (a drill's chuck).
  double farthest_fraction = 0.0;
  // The principal axis from the points in this top fraction of the height range only (a drill's
  // motor body and chuck: the battery's big vertical faces would otherwise dominate), its sign
  // towards where the top part lies ahead of the bottom slice; 1: all points, the sign towards
  // the longer side.
  double axis_top_fraction = 1.0;
};

struct PoseEstimationOptions {
  // Table normal (up) in the base frame; the object's z axis is put along it.
  Eigen::Vector3d up_base = Eigen::Vector3d::UnitZ();
  // The canonical origin is on the resting plane: this quantile of the points' heights.
  double bottom_quantile = 0.02;
  // Sign of the principal axis: the side whose extent (this quantile) from the centre is longer
  // (a can's spout reaches farther than its handle, a drill's chuck farther than its back).
  double extent_quantile = 0.02;
  CategoryPosePrior watering_can{0.04, 0.065, 0.03, 1.0};
  CategoryPosePrior drill{0.04, 0.043, 0.0, 0.35};
  // The camera position in the base frame (for the view direction); NaN: the base origin (the
  // camera is on the robot's chest, above it, within a few centimetres horizontally).
  Eigen::Vector3d camera_base = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int min_points = 10;
  // Height along up_base of the plane the object stands on (ObjectCloudResult::support_height):
  // the origin's height when it lies within [bottom - support_below, bottom + support_above] of the
  // points' bottom quantile; NaN or outside: the bottom quantile.
  double support_height = std::numeric_limits<double>::quiet_NaN();
  double support_below = 0.05;
  double support_above = 0.02;
};

enum class PoseStatus { kOk, kTooFewPoints, kDegenerate, kBadInput };
const char* toString(PoseStatus status);

struct PoseEstimate {
  PoseStatus status = PoseStatus::kOk;
  std::string reason;
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
  double elongation = 0.0;  // ratio of the two horizontal principal extents (>= 1); near 1: yaw unreliable
  bool on_support = false;  // the origin's height is the supporting plane's (else the points' bottom)
  bool ok() const { return status == PoseStatus::kOk; }
};

// Throws std::invalid_argument for a category without a prior (naming the known ones).
PoseEstimate estimatePose(const Eigen::MatrixXd& points_base, const std::string& category,
                          const PoseEstimationOptions& options = {});

}  // namespace dualpick::perception
