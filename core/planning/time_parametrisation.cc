#include "dualpick/core/planning/time_parametrisation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dualpick::planning {

const char* toString(Timing timing) {
  switch (timing) {
    case Timing::kRestToRest: return "rest";
    case Timing::kContinuous: return "continuous";
  }
  return "?";
}

Timing timingFromString(const std::string& name) {
  for (const Timing t : {Timing::kRestToRest, Timing::kContinuous})
    if (name == toString(t)) return t;
  throw std::invalid_argument("timing '" + name + "' is not one of: rest, continuous");
}

namespace {

// The shortest blend and line between blends (s). A cubic piece of duration h turns the rounding
// of its ends' positions (about 1e-15 rad) into accelerations of 6e-15 / h^2: at 1 ms, 6e-9 rad/s^2.
constexpr double kMinPieceTime = 1e-3;

// One run from rest to rest through p[0..N] (consecutive points distinct): segment k (1..N) from
// p[k-1] to p[k] lasts T[k] between its keyframes' blend centres, at velocity vel[k]; the blend
// round keyframe k lasts tb[k] (the largest joint velocity change over the acceleration limit),
// half on either side. The blends must fit: (tb[k-1] + tb[k]) / 2 <= T[k].
struct Run {
  std::vector<Eigen::VectorXd> p;
  std::vector<double> T, tb;
  std::vector<Eigen::VectorXd> vel;  // vel[0] = vel[N+1] = 0
};

void blendTimes(Run& r, double amax) {
  const std::size_t N = r.p.size() - 1;
  const auto n = r.p.front().size();
  r.vel.assign(N + 2, Eigen::VectorXd::Zero(n));
  for (std::size_t k = 1; k <= N; ++k) r.vel[k] = (r.p[k] - r.p[k - 1]) / r.T[k];
  r.tb.assign(N + 1, 0.0);
  for (std::size_t k = 0; k <= N; ++k) {
    // A longer blend only lowers its acceleration; none at all where nothing changes.
    const double dv = (r.vel[k + 1] - r.vel[k]).cwiseAbs().maxCoeff();
    r.tb[k] = dv > 0.0 ? std::max(dv / amax, kMinPieceTime) : 0.0;
  }
}

// The largest (tb[k-1] + tb[k]) / (2 T[k]) over the segments, and stretches each segment whose
// blends overlap by the square root of its excess (a segment alone: the blends shrink as 1 / T).
double stretchOverlaps(Run& r) {
  double worst = 0.0;
  for (std::size_t k = 1; k < r.p.size(); ++k) {
    const double rho = 0.5 * (r.tb[k - 1] + r.tb[k]) / r.T[k];
    worst = std::max(worst, rho);
    if (rho > 1.0) r.T[k] *= std::sqrt(rho);
  }
  return worst;
}

void timeRun(Run& r, const Eigen::VectorXd& vmax, double amax, const BlendedTimingOptions& o) {
  const std::size_t N = r.p.size() - 1;
  r.T.assign(N + 1, 0.0);
  for (std::size_t k = 1; k <= N; ++k)
    r.T[k] = std::max(o.min_segment_time, ((r.p[k] - r.p[k - 1]).array().abs() / vmax.array()).maxCoeff());
  for (int it = 0; it < o.max_iterations; ++it) {
    blendTimes(r, amax);
    if (stretchOverlaps(r) <= 1.0 + 1e-9) break;
  }
  blendTimes(r, amax);
  // Times scaled by c: velocities and blends by 1 / c, so every overlap ratio drops by c^2.
  double worst = 0.0;
  for (std::size_t k = 1; k <= N; ++k) worst = std::max(worst, 0.5 * (r.tb[k - 1] + r.tb[k]) / r.T[k]);
  if (worst > 1.0) {
    for (double& T : r.T) T *= std::sqrt(worst) * (1.0 + 1e-9);
    blendTimes(r, amax);
  }
  // Lines between blends of at least kMinPieceTime: the stretch c >= (kMinPieceTime + blends) / T
  // of the tightest segment (the blends only shrink with it).
  double c = 1.0;
  for (std::size_t k = 1; k <= N; ++k) c = std::max(c, (kMinPieceTime + 0.5 * (r.tb[k - 1] + r.tb[k])) / r.T[k]);
  if (c > 1.0) {
    for (double& T : r.T) T *= c;
    blendTimes(r, amax);
  }
}

// Appends a run's knots (blend ends, at their lines' positions and velocities) from time t0.
void appendRun(const Run& r, double t0, robot::JointTrajectory& tr, std::vector<BlendInterval>& blends) {
  const std::size_t N = r.p.size() - 1;
  double centre = t0 + 0.5 * r.tb[0];
  auto add = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    if (!tr.times.empty() && t <= tr.times.back()) return;  // no blend: one knot
    tr.times.push_back(t);
    tr.positions.push_back(q);
    tr.velocities.push_back(v);
  };
  for (std::size_t k = 0; k <= N; ++k) {
    if (k > 0) centre += r.T[k];
    const double half = 0.5 * r.tb[k];
    add(centre - half, r.p[k] - half * r.vel[k], r.vel[k]);
    add(centre + half, r.p[k] + half * r.vel[k + 1], r.vel[k + 1]);
    blends.push_back({centre - half, centre + half});
  }
}

}  // namespace

robot::JointTrajectory blendedTiming(const std::vector<std::string>& joints, const std::vector<Eigen::VectorXd>& keyframes,
                                    const std::vector<bool>& stops, const Eigen::VectorXd& velocity_limits,
                                    double acceleration_limit, const BlendedTimingOptions& options,
                                    std::vector<BlendInterval>* blends_out) {
  const auto n = static_cast<Eigen::Index>(joints.size());
  if (keyframes.empty()) throw std::invalid_argument("blendedTiming: no keyframes");
  if (stops.size() != keyframes.size())
    throw std::invalid_argument("blendedTiming: " + std::to_string(stops.size()) + " stops for " +
                                std::to_string(keyframes.size()) + " keyframes");
  if (velocity_limits.size() != n || !(velocity_limits.array() > 0.0).all() || !velocity_limits.allFinite())
    throw std::invalid_argument("blendedTiming: velocity limits must be finite and positive, one per joint");
  if (!(acceleration_limit > 0.0) || !std::isfinite(acceleration_limit))
    throw std::invalid_argument("blendedTiming: acceleration_limit must be finite and > 0, got " +
                                std::to_string(acceleration_limit));
  if (!(options.min_segment_time >= 0.0)) throw std::invalid_argument("blendedTiming: min_segment_time must be >= 0");
  for (std::size_t i = 0; i < keyframes.size(); ++i)
    if (keyframes[i].size() != n || !keyframes[i].allFinite())
      throw std::invalid_argument("blendedTiming: keyframe " + std::to_string(i) + " has wrong size or non-finite values");

  robot::JointTrajectory tr;
  tr.joint_names = joints;
  std::vector<BlendInterval> blends;  // per distinct keyframe
  std::vector<std::size_t> distinct(keyframes.size());  // keyframe -> its blend
  Run run;
  run.p = {keyframes.front()};
  std::size_t count = 0;
  auto close = [&]() {
    if (run.p.size() < 2) return;
    timeRun(run, velocity_limits, acceleration_limit, options);
    if (!blends.empty()) blends.pop_back();  // the run's first keyframe ended the previous run
    appendRun(run, tr.times.empty() ? 0.0 : tr.times.back(), tr, blends);
    run.p = {run.p.back()};
  };
  for (std::size_t i = 1; i < keyframes.size(); ++i) {
    if ((keyframes[i] - run.p.back()).cwiseAbs().maxCoeff() > 1e-12) {
      run.p.push_back(keyframes[i]);
      ++count;
    }
    distinct[i] = count;
    if (stops[i] || i + 1 == keyframes.size()) close();
  }
  if (tr.times.empty()) {  // nothing moves: stay for the shortest segment time
    tr.times = {0.0, std::max(options.min_segment_time, 1e-3)};
    tr.positions = {keyframes.front(), keyframes.front()};
    tr.velocities.assign(2, Eigen::VectorXd::Zero(n));
    blends = {{0.0, 0.0}};
  }
  if (blends_out) {
    blends_out->clear();
    for (std::size_t i = 0; i < keyframes.size(); ++i) blends_out->push_back(blends[distinct[i]]);
  }
  tr.validate();
  return tr;
}

}  // namespace dualpick::planning
