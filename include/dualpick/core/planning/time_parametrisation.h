// How planned keyframes become a timed trajectory within the joints' velocity and acceleration
// limits. Two timings:
// - rest to rest: a cubic from rest to rest on every straight segment between keyframes, so the
//   arms stop at every keyframe;
// - continuous: linear segments with parabolic blends (every joint at constant velocity along a
//   segment, a constant acceleration from one segment's velocity to the next around each keyframe,
//   all joints' blends over the same interval), with the shortest segment times a search finds.
//   At rest only at the ends and where asked (stops). The path keeps to the straight segments
//   except inside a blend round a keyframe passed without stopping, where it cuts the corner.
// Both are exact cubic Hermite pieces (JointTrajectory): a blend is a parabola, a segment a line.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualpick/robot/joint_trajectory.h"

namespace dualpick::planning {

enum class Timing { kRestToRest, kContinuous };
const char* toString(Timing timing);
// "rest" or "continuous"; throws std::invalid_argument naming the value and the choices.
Timing timingFromString(const std::string& name);

struct BlendedTimingOptions {
  double min_segment_time = 0.1;  // s: the shortest time from one keyframe to the next
  int max_iterations = 100;       // of the segment-time search (a final uniform stretch keeps the limits)
};

// The continuous timing through `keyframes` (at least one), at rest at the first and last and at
// every keyframe i with stops[i] (stops.size() == keyframes.size()). No joint exceeds
// `velocity_limits` (rad/s, > 0, one per joint) or `acceleration_limit` (rad/s^2) anywhere.
// Consecutive equal keyframes are merged (a stop if either was). `blends`, when given, receives
// per keyframe the interval [begin, end] (s) of its blend: where the path leaves the segments.
// Throws std::invalid_argument naming a bad size, limit or option.
struct BlendInterval {
  double begin = 0.0, end = 0.0;
};
robot::JointTrajectory blendedTiming(const std::vector<std::string>& joints, const std::vector<Eigen::VectorXd>& keyframes,
                                    const std::vector<bool>& stops, const Eigen::VectorXd& velocity_limits,
                                    double acceleration_limit, const BlendedTimingOptions& options = {},
                                    std::vector<BlendInterval>* blends = nullptr);

}  // namespace dualpick::planning
