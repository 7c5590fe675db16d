#include "dualpick/hardware/trajectory_safety.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace dualpick::hardware {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

SafetyResult refuse(SafetyStatus status, const std::string& joint, double time, double value, double limit,
                    const std::string& what) {
  SafetyResult r;
  r.status = status;
  r.joint = joint;
  r.time = time;
  r.value = value;
  r.limit = limit;
  r.reason = what;
  return r;
}

// Sample times: every dt, plus each waypoint approached from both sides.
std::vector<double> sampleTimes(const robot::JointTrajectory& tr, double dt) {
  std::vector<double> t;
  const double T = tr.duration();
  const auto n = static_cast<long>(std::ceil(T / dt));
  for (long k = 0; k <= n; ++k) t.push_back(std::min(T, static_cast<double>(k) * dt));
  const double eps = 1e-9 * std::max(1.0, T);
  for (const double w : tr.times) {
    t.push_back(std::max(0.0, w - eps));
    t.push_back(w);
    t.push_back(std::min(T, w + eps));
  }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

}  // namespace

const char* toString(SafetyStatus status) {
  switch (status) {
    case SafetyStatus::kOk: return "ok";
    case SafetyStatus::kInvalid: return "invalid";
    case SafetyStatus::kUnknownJoint: return "unknown joint";
    case SafetyStatus::kPositionLimit: return "position limit";
    case SafetyStatus::kVelocityLimit: return "velocity limit";
    case SafetyStatus::kAccelerationLimit: return "acceleration limit";
    case SafetyStatus::kStartMismatch: return "start mismatch";
    case SafetyStatus::kStale: return "stale state";
  }
  return "?";
}

SafetyResult checkTrajectoryLimits(const robot::JointTrajectory& trajectory, const JointLimits& limits,
                                   const TrajectorySafetyOptions& options) {
  const auto n = static_cast<Eigen::Index>(limits.names.size());
  if (limits.lower.size() != n || limits.upper.size() != n || limits.velocity.size() != n ||
      limits.acceleration.size() != n)
    throw std::invalid_argument("checkTrajectoryLimits: limits need one lower, upper, velocity and acceleration per name");
  if (!(options.sample_dt > 0)) throw std::invalid_argument("checkTrajectoryLimits: sample_dt must be > 0");
  try {
    trajectory.validate();
  } catch (const std::invalid_argument& e) {
    return refuse(SafetyStatus::kInvalid, "", 0.0, 0.0, 0.0, e.what());
  }
  std::vector<Eigen::Index> index;
  for (const auto& name : trajectory.joint_names) {
    const auto it = std::find(limits.names.begin(), limits.names.end(), name);
    if (it == limits.names.end())
      return refuse(SafetyStatus::kUnknownJoint, name, 0.0, 0.0, 0.0, "joint '" + name + "' has no known limits");
    index.push_back(it - limits.names.begin());
  }
  Eigen::VectorXd q, qd, qdd;
  for (const double t : sampleTimes(trajectory, options.sample_dt)) {
    trajectory.sample(t, q, qd, qdd);
    for (size_t i = 0; i < index.size(); ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      const Eigen::Index k = index[i];
      const std::string& name = trajectory.joint_names[i];
      const std::string at = " at t = " + num(t) + " s";
      if (q[e] < limits.lower[k] - options.position_margin)
        return refuse(SafetyStatus::kPositionLimit, name, t, q[e], limits.lower[k],
                      "joint '" + name + "' position " + num(q[e]) + " rad below its lower limit " +
                          num(limits.lower[k]) + " rad" + at);
      if (q[e] > limits.upper[k] + options.position_margin)
        return refuse(SafetyStatus::kPositionLimit, name, t, q[e], limits.upper[k],
                      "joint '" + name + "' position " + num(q[e]) + " rad above its upper limit " +
                          num(limits.upper[k]) + " rad" + at);
      const double vmax = limits.velocity[k] * options.velocity_margin;
      if (std::abs(qd[e]) > vmax)
        return refuse(SafetyStatus::kVelocityLimit, name, t, qd[e], vmax,
                      "joint '" + name + "' velocity " + num(qd[e]) + " rad/s exceeds its limit " + num(vmax) +
                          " rad/s" + at);
      const double amax = limits.acceleration[k] * options.acceleration_margin;
      if (std::abs(qdd[e]) > amax)
        return refuse(SafetyStatus::kAccelerationLimit, name, t, qdd[e], amax,
                      "joint '" + name + "' acceleration " + num(qdd[e]) + " rad/s^2 exceeds its limit " +
                          num(amax) + " rad/s^2" + at);
    }
  }
  return {};
}

SafetyResult checkTrajectoryStart(const robot::JointTrajectory& trajectory, const std::vector<std::string>& names,
                                  const Eigen::VectorXd& positions, const TrajectorySafetyOptions& options) {
  if (positions.size() != static_cast<Eigen::Index>(names.size()))
    throw std::invalid_argument("checkTrajectoryStart: " + std::to_string(names.size()) + " names for " +
                                std::to_string(positions.size()) + " positions");
  if (trajectory.positions.empty() ||
      trajectory.positions.front().size() != static_cast<Eigen::Index>(trajectory.joint_names.size()))
    return refuse(SafetyStatus::kInvalid, "", 0.0, 0.0, 0.0, "trajectory: no first waypoint of the right size");
  const Eigen::VectorXd& q0 = trajectory.positions.front();
  for (size_t i = 0; i < trajectory.joint_names.size(); ++i) {
    const std::string& name = trajectory.joint_names[i];
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      return refuse(SafetyStatus::kUnknownJoint, name, 0.0, 0.0, 0.0, "joint '" + name + "' is not measured");
    const double measured = positions[it - names.begin()];
    const double error = std::abs(q0[static_cast<Eigen::Index>(i)] - measured);
    if (!(error <= options.start_tolerance))
      return refuse(SafetyStatus::kStartMismatch, name, 0.0, error, options.start_tolerance,
                    "trajectory starts " + num(error) + " rad away from the measured position of joint '" + name +
                        "' (" + num(measured) + " rad; tolerance " + num(options.start_tolerance) + " rad) at t = 0 s");
  }
  return {};
}

SafetyResult checkStateFresh(double stamp, double now, double max_age) {
  const double age = now - stamp;
  if (!std::isfinite(age) || age > max_age || age < -max_age)
    return refuse(SafetyStatus::kStale, "", 0.0, age, max_age,
                  "joint state is " + num(age) + " s old (stamp " + num(stamp) + " s, now " + num(now) +
                      " s; limit " + num(max_age) + " s)");
  return {};
}

SafetyResult checkStateMessage(const std::vector<std::string>& names, const std::vector<double>& position,
                               const std::vector<double>& velocity, const std::vector<double>& effort,
                               const std::vector<std::string>& required) {
  auto invalid = [](const std::string& joint, const std::string& what) {
    return refuse(SafetyStatus::kInvalid, joint, 0.0, 0.0, 0.0, what);
  };
  const std::string counts = std::to_string(names.size()) + " names";
  if (position.size() != names.size())
    return invalid("", "joint state has " + counts + " but " + std::to_string(position.size()) + " positions");
  if (!velocity.empty() && velocity.size() != names.size())
    return invalid("", "joint state has " + counts + " but " + std::to_string(velocity.size()) + " velocities");
  if (!effort.empty() && effort.size() != names.size())
    return invalid("", "joint state has " + counts + " but " + std::to_string(effort.size()) + " efforts");
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!seen.insert(names[i]).second) return invalid(names[i], "joint state names joint '" + names[i] + "' twice");
    if (!std::isfinite(position[i]))
      return invalid(names[i], "joint state position of joint '" + names[i] + "' is " + num(position[i]));
    if (!velocity.empty() && !std::isfinite(velocity[i]))
      return invalid(names[i], "joint state velocity of joint '" + names[i] + "' is " + num(velocity[i]));
    if (!effort.empty() && !std::isfinite(effort[i]))
      return invalid(names[i], "joint state effort of joint '" + names[i] + "' is " + num(effort[i]));
  }
  for (const auto& name : required)
    if (!seen.count(name)) return invalid(name, "joint state lacks joint '" + name + "'");
  return {};
}

}  // namespace dualpick::hardware
