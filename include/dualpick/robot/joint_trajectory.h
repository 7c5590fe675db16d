// JointTrajectory: a time-parametrised path through named joints, piecewise cubic (Hermite)
// between waypoints. A plain value; copy freely; const methods are thread-safe.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace dualpick::robot {

struct JointTrajectory {
  std::vector<std::string> joint_names;
  std::vector<double> times;                 // s from the start, strictly increasing, times[0] == 0
  std::vector<Eigen::VectorXd> positions;    // one per time, size joint_names.size()
  std::vector<Eigen::VectorXd> velocities;   // empty (then derived: zero at the ends, finite
                                             // differences inside) or one per time

  double duration() const { return times.empty() ? 0.0 : times.back(); }
  // Throws std::invalid_argument naming what is inconsistent (sizes, times, non-finite values).
  void validate() const;
  // Position and velocity at t (clamped to [0, duration]).
  void sample(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const;
  // Also the acceleration (piecewise linear; jumps at waypoints where the cubic changes).
  void sample(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;
  Eigen::VectorXd positionAt(double t) const;

  // A path through `waypoints` timed so no joint exceeds `velocity_limits` * `velocity_scale`
  // (each segment a smooth cubic from rest to rest between waypoints is conservative; here the
  // segment time is 1.5 * max|dq| / vmax, the peak velocity of a rest-to-rest cubic) and no joint
  // exceeds `acceleration_limit` (rad/s^2; the cubic's peak 6 |dq| / T^2 at its ends).
  static JointTrajectory timeParametrised(const std::vector<std::string>& joint_names,
                                          const std::vector<Eigen::VectorXd>& waypoints,
                                          const Eigen::VectorXd& velocity_limits, double velocity_scale = 0.5,
                                          double min_segment_time = 0.1,
                                          double acceleration_limit = std::numeric_limits<double>::infinity());
};

}  // namespace dualpick::robot
