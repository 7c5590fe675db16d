// STOMP-New (Pavlichenko & Behnke; dual-arm extension with the closure term, Humanoids 2018):
// stochastic trajectory optimisation over joint-space keyframes, start and goal fixed, cost
// per transition (costs.h), early exit as soon as a trajectory is valid at every densely
// interpolated configuration. solve() is a pure function of its arguments (seeded from the
// options) and thread-safe as long as each call has its own problem.obstacles instance.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "dualpick/core/planning/costs.h"
#include "dualpick/core/planning/problem.h"
#include "dualpick/robot/joint_trajectory.h"

namespace dualpick::planning {

struct StompNewOptions {
  CostOptions costs;
  int keyframes = 15;  // N, start and goal included
  int rollouts = 10;   // noisy trajectories per iteration (K)
  double noise_stddev = 0.1;      // rad, per joint at iteration 0
  double noise_decay = 0.97;      // multiplied in per iteration
  double min_noise_stddev = 0.01; // rad
  double sensitivity = 10.0;      // h of exp(-h (S - min) / (max - min))
  int max_iterations = 1000;
  double time_limit_s = 10.0;
  unsigned seed = 1;
  int dense_checks_per_transition = 8;  // configurations checked strictly between keyframes (at least)
  double max_check_step = 0.05;         // rad: more checks on long transitions (<= 0: off)
  // Our addition to the paper's sampler (false gives the paper's plain STOMP-New): with the
  // closure constraint, project the initial and every updated keyframe onto the closure manifold
  // (damped Gauss-Newton) and draw the noise in the closure Jacobian's null space.
  bool closure_projection = true;
  int projection_iterations = 6;
  // Time parametrisation of the result (see PlanResult::trajectory).
  double velocity_scale = 0.5;
  double min_segment_time = 0.1;  // s
};

enum class PlannerStatus { kSolved, kTimeout, kIterationLimit, kInvalidStart, kInvalidGoal, kInvalidProblem, kCancelled };
const char* toString(PlannerStatus status);

// When to stop besides success: whichever comes first. `cancel` (not owned) may be set from
// another thread.
struct Termination {
  double time_limit_s = 10.0;
  int max_iterations = 1000;
  const std::atomic<bool>* cancel = nullptr;
  static Termination fromOptions(const StompNewOptions& o, const std::atomic<bool>* cancel = nullptr) {
    return {o.time_limit_s, o.max_iterations, cancel};
  }
};

struct PlanResult {
  PlannerStatus status = PlannerStatus::kInvalidProblem;
  std::string reason;
  bool valid() const { return status == PlannerStatus::kSolved; }
  std::vector<Eigen::VectorXd> keyframes;  // the best trajectory found (over problem.joints)
  // Keyframes timed with JointTrajectory::timeParametrised: rest at every keyframe, each segment
  // a rest-to-rest cubic along the straight joint-space segment that was checked densely, peak
  // speed <= velocity_scale * velocity limit, acceleration <= 6 |dq| / T^2 per segment (bounded
  // by the min_segment_time floor). Empty unless there are keyframes.
  robot::JointTrajectory trajectory;
  double cost = 0.0;  // Eq. 1 summed over transitions
  int iterations = 0;
  double planning_time_s = 0.0;
  // Densely measured (every checked configuration): the paper's t_dev / o_dev maxima, and the
  // largest geodesic angle between the relative hand orientations. Zero without closure.
  double max_closure_translation = 0.0, max_closure_rotation = 0.0, max_closure_angle = 0.0;
};

PlanResult solve(const DualArmProblem& problem, const StompNewOptions& options, const Termination& termination);
inline PlanResult solve(const DualArmProblem& problem, const StompNewOptions& options = {}) {
  return solve(problem, options, Termination::fromOptions(options));
}

}  // namespace dualpick::planning
