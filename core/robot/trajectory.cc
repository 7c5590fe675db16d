#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dualpick/robot/joint_trajectory.h"

namespace dualpick::robot {

void JointTrajectory::validate() const {
  const size_t n = joint_names.size();
  if (n == 0) throw std::invalid_argument("trajectory: no joint names");
  if (times.empty()) throw std::invalid_argument("trajectory: no waypoints");
  if (positions.size() != times.size())
    throw std::invalid_argument("trajectory: " + std::to_string(positions.size()) + " positions for " +
                                std::to_string(times.size()) + " times");
  if (!velocities.empty() && velocities.size() != times.size())
    throw std::invalid_argument("trajectory: " + std::to_string(velocities.size()) + " velocities for " +
                                std::to_string(times.size()) + " times");
  if (times.front() != 0.0) throw std::invalid_argument("trajectory: times[0] must be 0");
  for (size_t i = 0; i < times.size(); ++i) {
    if (i > 0 && !(times[i] > times[i - 1]))
      throw std::invalid_argument("trajectory: times must increase strictly (index " + std::to_string(i) + ")");
    if (static_cast<size_t>(positions[i].size()) != n || !positions[i].allFinite())
      throw std::invalid_argument("trajectory: waypoint " + std::to_string(i) + " has wrong size or non-finite values");
    if (!velocities.empty() && (static_cast<size_t>(velocities[i].size()) != n || !velocities[i].allFinite()))
      throw std::invalid_argument("trajectory: velocity " + std::to_string(i) + " has wrong size or non-finite values");
  }
}

namespace {

// Velocity at waypoint i when none is given: zero at the ends, the mean of the adjacent
// slopes inside, and zero where the path turns (keeps each cubic from overshooting).
Eigen::VectorXd derivedVelocity(const JointTrajectory& tr, size_t i) {
  const size_t last = tr.times.size() - 1;
  if (i == 0 || i == last) return Eigen::VectorXd::Zero(tr.positions[i].size());
  const Eigen::VectorXd before = (tr.positions[i] - tr.positions[i - 1]) / (tr.times[i] - tr.times[i - 1]);
  const Eigen::VectorXd after = (tr.positions[i + 1] - tr.positions[i]) / (tr.times[i + 1] - tr.times[i]);
  Eigen::VectorXd v = 0.5 * (before + after);
  for (Eigen::Index k = 0; k < v.size(); ++k)
    if (before[k] * after[k] <= 0.0) v[k] = 0.0;
  return v;
}

}  // namespace

void JointTrajectory::sample(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  Eigen::VectorXd qdd;
  sample(t, q, qd, qdd);
}

void JointTrajectory::sample(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
  if (times.size() == 1 || t <= 0.0 || t >= times.back()) {
    q = t >= times.back() ? positions.back() : positions.front();
    qd = Eigen::VectorXd::Zero(q.size());
    qdd = Eigen::VectorXd::Zero(q.size());
    return;
  }
  const size_t i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double h = times[i + 1] - times[i];
  const double s = (t - times[i]) / h;
  const Eigen::VectorXd v0 = velocities.empty() ? derivedVelocity(*this, i) : velocities[i];
  const Eigen::VectorXd v1 = velocities.empty() ? derivedVelocity(*this, i + 1) : velocities[i + 1];
  const Eigen::VectorXd& p0 = positions[i];
  const Eigen::VectorXd& p1 = positions[i + 1];
  // Cubic Hermite basis and its first two derivatives in t.
  const double s2 = s * s, s3 = s2 * s;
  q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * v1;
  qd = ((6 * s2 - 6 * s) / h) * p0 + (3 * s2 - 4 * s + 1) * v0 + ((-6 * s2 + 6 * s) / h) * p1 + (3 * s2 - 2 * s) * v1;
  qdd = ((12 * s - 6) / (h * h)) * p0 + ((6 * s - 4) / h) * v0 + ((-12 * s + 6) / (h * h)) * p1 + ((6 * s - 2) / h) * v1;
}

Eigen::VectorXd JointTrajectory::positionAt(double t) const {
  Eigen::VectorXd q, qd;
  sample(t, q, qd);
  return q;
}

JointTrajectory JointTrajectory::timeParametrised(const std::vector<std::string>& joint_names,
                                                  const std::vector<Eigen::VectorXd>& waypoints,
                                                  const Eigen::VectorXd& velocity_limits, double velocity_scale,
                                                  double min_segment_time, double acceleration_limit) {
  if (waypoints.empty()) throw std::invalid_argument("timeParametrised: no waypoints");
  if (velocity_limits.size() != static_cast<Eigen::Index>(joint_names.size()) || (velocity_limits.array() <= 0).any())
    throw std::invalid_argument("timeParametrised: velocity limits must be positive, one per joint");
  if (!(velocity_scale > 0.0 && velocity_scale <= 1.0))
    throw std::invalid_argument("timeParametrised: velocity_scale must be in (0, 1]");
  if (!(acceleration_limit > 0.0))
    throw std::invalid_argument("timeParametrised: acceleration_limit must be > 0, got " + std::to_string(acceleration_limit));
  JointTrajectory tr;
  tr.joint_names = joint_names;
  tr.times.push_back(0.0);
  tr.positions.push_back(waypoints.front());
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const Eigen::ArrayXd ratio = (waypoints[i] - waypoints[i - 1]).array().abs() / (velocity_limits.array() * velocity_scale);
    // A rest-to-rest cubic peaks at 1.5x its mean velocity and at 6 |dq| / h^2 acceleration.
    const double dq = (waypoints[i] - waypoints[i - 1]).cwiseAbs().maxCoeff();
    const double h = std::max({min_segment_time, 1.5 * ratio.maxCoeff(), std::sqrt(6.0 * dq / acceleration_limit)});
    tr.times.push_back(tr.times.back() + h);
    tr.positions.push_back(waypoints[i]);
  }
  // Rest at every waypoint: the bound above then holds on each segment.
  tr.velocities.assign(waypoints.size(), Eigen::VectorXd::Zero(waypoints.front().size()));
  tr.validate();
  return tr;
}

}  // namespace dualpick::robot
