// How much of a hypothesised object surface the camera saw through: a surface point whose pixel
// measured a depth farther than the point (by more than a margin) lies in space the sensor
// showed to be empty. A partial view's points fit a can turned half round about as well as the
// true pose (the one-sided fits of template_yaw and registration), but the wrong pose puts
// its spout or handle where the sensor saw the table behind: the violations tell them apart.
// Pure function; thread-safe.
#pragma once

#include <Eigen/Core>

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

}  // namespace dualpick::perception
