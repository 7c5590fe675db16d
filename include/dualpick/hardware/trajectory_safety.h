// Safety checks a real robot runs before it moves: a trajectory against joint limits at dense
// samples, its start against the measured state, and the measured state's freshness and form.
// Pure functions of plain values (no ROS); thread-safe.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "dualpick/robot/joint_trajectory.h"

namespace dualpick::hardware {

// Limits of named joints (rad, rad/s, rad/s^2), one entry per name.
struct JointLimits {
  std::vector<std::string> names;
  Eigen::VectorXd lower, upper, velocity, acceleration;
};

struct TrajectorySafetyOptions {
  double sample_dt = 0.002;          // s between dense samples (waypoint times are sampled too)
  double position_margin = 1e-6;     // rad beyond [lower, upper] still accepted (rounding)
  double velocity_margin = 1.0;      // accepted fraction of the velocity limits
  double acceleration_margin = 1.0;  // accepted fraction of the acceleration limits
  double start_tolerance = 0.05;     // rad: |trajectory(0) - measured| per joint
};

enum class SafetyStatus {
  kOk,
  kInvalid,            // malformed trajectory or state (sizes, times, non-finite values)
  kUnknownJoint,       // a joint without limits / not measured
  kPositionLimit,
  kVelocityLimit,
  kAccelerationLimit,
  kStartMismatch,      // the trajectory does not start at the measured state
  kStale,              // the measured state is too old
};

// Why a check refused: the joint, the sample time and the limit, also in `reason`.
struct SafetyResult {
  SafetyStatus status = SafetyStatus::kOk;
  std::string reason;
  std::string joint;                                       // empty when not about one joint
  double time = std::numeric_limits<double>::quiet_NaN();  // s into the trajectory
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return status == SafetyStatus::kOk; }
};

const char* toString(SafetyStatus status);

// Positions, velocities and accelerations of every joint within its limits at samples every
// sample_dt and at both sides of every waypoint (where the cubic's acceleration jumps).
// Joints missing from `limits` are refused (kUnknownJoint).
SafetyResult checkTrajectoryLimits(const robot::JointTrajectory& trajectory, const JointLimits& limits,
                                   const TrajectorySafetyOptions& options = {});

// The trajectory's first sample within options.start_tolerance of the measured positions of
// the same joints (`names` / `positions` as measured, any order, a superset).
SafetyResult checkTrajectoryStart(const robot::JointTrajectory& trajectory, const std::vector<std::string>& names,
                                  const Eigen::VectorXd& positions, const TrajectorySafetyOptions& options = {});

// A measured state of age now - stamp must be at most max_age s (and not from the future by
// more than max_age: a clock jump is as untrustworthy as an old state).
SafetyResult checkStateFresh(double stamp, double now, double max_age);

// A joint-state message as received: one position per name (velocity, effort empty or one per
// name), every value finite, no name twice, every name of `required` present.
SafetyResult checkStateMessage(const std::vector<std::string>& names, const std::vector<double>& position,
                               const std::vector<double>& velocity, const std::vector<double>& effort,
                               const std::vector<std::string>& required);

}  // namespace dualpick::hardware
