// How much of a hypothesised object surface the camera saw through: a surface point whose pixel
// measured a depth farther than the point (by more than a margin) lies in space the sensor
// showed to be empty. A partial view's points fit a can turned half round about as well as the
// true pose (the one-sided fits of template_yaw and registration), but the wrong pose puts
// its spout or handle where the sensor saw the table behind: the violations tell them apart.
// Pure function; thread-safe.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "dualpick/core/shape/registration.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::perception {

struct FreeSpaceOptions {
  double margin = 0.02;  // m the measured depth must lie beyond the point to count it
};

struct FreeSpaceResult {
  int points = 0;      // surface points that project into the image onto a valid depth
  int violations = 0;  // of them, seen through
  double fraction() const { return points > 0 ? static_cast<double>(violations) / points : 0.0; }
};

// surface_base: N x 3 points (robot base frame) of the hypothesised surface. Points behind the
// camera, outside the image or on pixels without depth count as neither. Throws
// std::invalid_argument for a frame whose depth does not match its intrinsics.
FreeSpaceResult freeSpaceViolations(const Eigen::MatrixXd& surface_base, const robot::RgbdFrame& frame,
                                    const FreeSpaceOptions& options = {});

struct FreeSpacePullOptions {
  double margin = 0.02;    // m, as FreeSpaceOptions::margin: what counts as seen through
  double bin = 0.02;       // m: the depth layers whose non-empty pixels are found once each
  double max_pull = 0.10;  // m: a point farther than this from any space not shown empty is left alone
};

// The registration's free-space pull (shape::FreeSpacePull) from a depth frame: a point whose
// pixel measured a surface more than `margin` beyond it moves to the nearer of (a) the same
// depth on the nearest pixel that did not show that depth empty (a nearer surface, or no return:
// a surface nearer than the Kinect's minimum range gives none), and (b) its own ray at the
// measured depth less the margin. The frame is copied; the pull is thread-safe. Throws
// std::invalid_argument for a frame whose depth does not match its intrinsics, or options out
// of range (margin >= 0, bin > 0, max_pull > 0).
shape::FreeSpacePull freeSpacePull(const robot::RgbdFrame& frame, const FreeSpacePullOptions& options = {});

struct UnseenRayOptions {
  int max_rays = 150;  // evenly subsampled (deterministic) when there are more pixels
};

// The registration's unseen sight lines (shape::UnseenRays) through the given pixels (row-major
// indices, e.g. ObjectCloudResult::depthless_pixels): from the camera to the ray's point at the
// frame's max_depth (a pixel without depth may be nearer than min_depth or a dropout farther off). Throws std::invalid_argument for a pixel outside the image, a frame whose
// depth does not match its intrinsics, or max_rays < 1.
shape::UnseenRays unseenRays(const robot::RgbdFrame& frame, const std::vector<int>& pixels,
                             const UnseenRayOptions& options = {});

}  // namespace dualpick::perception
