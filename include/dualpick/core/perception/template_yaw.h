// The yaw of the initial pose chosen by fitting the category's template cloud (its canonical
// shape) to the observed points: a truncated one-sided chamfer (each observed point to its
// nearest template point) minimised over the yaw about the initial pose's up axis and a
// horizontal shift, by ICP from starts spread over the full circle. The principal axes of a
// partial view can be off by a quarter turn (a drill's side handle) or point the wrong way; the
// template's whole asymmetric shape decides instead. Only the yaw is taken: the translation stays
// the initial one (the template is another instance: its fitted shift places the origin worse,
// bench perception). Pure function; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "dualpick/core/perception/pose_estimation.h"

namespace dualpick::perception {

struct TemplateYawOptions {
  int yaw_starts = 12;        // starts, evenly over the circle from the initial yaw
  int iterations = 20;        // ICP iterations per start (fewer when it converges)
  double truncation = 0.03;   // m: a residual beyond this counts as this (occlusion, clutter, shape)
  int max_points = 500;       // observed points used (an even-stride subsample)
  double max_shift = 0.08;    // m: the horizontal shift of the fit stays this small
  double converged = 1e-5;    // m / rad: a step smaller than this ends a start
};

struct TemplateYawResult {
  PoseStatus status = PoseStatus::kOk;
  std::string reason;
  // The initial pose turned about its up axis by yaw_change (translation unchanged).
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
  double cost = 0.0;          // RMS truncated residual (m) of the best start
  double yaw_margin = 0.0;    // cost of the best start more than 0.5 rad away in yaw, minus cost
  double yaw_change = 0.0;    // rad, the result's yaw minus the initial yaw, in (-pi, pi]
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // the fit's horizontal shift (base frame), not applied
  bool ok() const { return status == PoseStatus::kOk; }
};

// points_base: N x 3 observed object points; template_object: M x 3 points of the category's
// shape in its object frame (origin on the resting plane, z up). kTooFewPoints below 10 points
// of either; kBadInput for non-finite or non-N x 3 input; kDegenerate when no start brings any
// observed point within the truncation of the template. Throws std::invalid_argument for
// options out of range (naming the field).
TemplateYawResult fitTemplateYaw(const Eigen::MatrixXd& points_base, const Eigen::MatrixXd& template_object,
                                 const Eigen::Isometry3d& T_initial, const TemplateYawOptions& options = {});

}  // namespace dualpick::perception
