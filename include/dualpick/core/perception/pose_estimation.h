// Initial 6D pose of an object from its points: translation from the points, yaw from their
// principal components about the table normal, the sign resolved by the category's asymmetry.
// The starting pose for shape registration. Pure function; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>

namespace dualpick::perception {

struct PoseEstimationOptions {
  // Table normal (up) in the base frame; the object's z axis is put along it.
  Eigen::Vector3d up_base = Eigen::Vector3d::UnitZ();
  // The canonical origin is on the resting plane: this quantile of the points' heights.
  double bottom_quantile = 0.02;
  // Sign of the principal axis: the side whose extent (this quantile) from the centre is longer
  // (a can's spout reaches farther than its handle, a drill's chuck farther than its back).
  double extent_quantile = 0.02;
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

// The category's objects::Category::pose_prior; throws std::invalid_argument for an unknown
// category (naming the known ones).
PoseEstimate estimatePose(const Eigen::MatrixXd& points_base, const std::string& category,
                          const PoseEstimationOptions& options = {});

}  // namespace dualpick::perception
