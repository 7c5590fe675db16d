// STOMP-New (Pavlichenko & Behnke; dual-arm extension with the closure term, Humanoids 2018):
// stochastic trajectory optimisation over joint-space keyframes, start and goal fixed, cost
// per transition (costs.h), early exit as soon as a trajectory is valid at every densely
// interpolated configuration. solveStompNew is a pure function of its arguments (seeded from
// PlanningOptions::seed) and thread-safe as long as each call has its own problem.obstacles.
#pragma once

#include "dualpick/core/planning/planner.h"

namespace dualpick::planning {

struct StompNewOptions {
  int keyframes = 15;  // N, start and goal included
  int rollouts = 10;   // noisy trajectories per iteration (K)
  // rad, per joint at iteration 0. Large: the reach protocol needs the arms lifted ~0.5 rad off
  // the straight path, which a small noise seldom finds in the time limit (bench trajopt reach).
  double noise_stddev = 0.6;
  // With the closure projection the noise lives in the closure's null space and must stay within
  // the projection's basin: the full noise_stddev there fails more sphere-avoidance problems.
  double closure_noise_stddev = 0.1;
  double noise_decay = 0.97;      // multiplied in per iteration
  double min_noise_stddev = 0.01; // rad
  // Our addition: restart from the initial trajectory with the full noise when the cost has not
  // improved for this many iterations (0: never), so a decayed search does not stall in a local
  // minimum at the noise floor. Short, so that the pick trials' slow reaches restart early instead
  // of searching on at a decayed noise (bench trajopt reach is solved either way). From the
  // initial trajectory, not the best one: restarting from the best one times out more often.
  int stall_iterations = 8;
  double sensitivity = 10.0;      // h of exp(-h (S - min) / (max - min))
  // Our addition to the paper's sampler (false gives the paper's plain STOMP-New): with the
  // closure constraint, project the initial and every updated keyframe onto the closure manifold
  // (damped Gauss-Newton) and draw the noise in the closure Jacobian's null space.
  bool closure_projection = true;
  // Our addition: rollouts are costed with this many configurations between keyframes and only
  // checked densely (PlanningOptions) when that passes (< 0: always densely, the paper's way).
  int coarse_checks_per_transition = 2;
  int projection_iterations = 6;
  // Our addition: the first valid trajectory still carries the rollout's noise (a reach from
  // below the table travels several times the joint distance between its ends, tens of seconds at
  // approach speed). This many smoothing sweeps and the pruning of keyframes (smoothKeyframes)
  // follow; 0 returns it as found, the paper's way.
  int smoothing_passes = 10;
};
// Empty when fine, else the offending field and value.
std::string invalidStompNewOptions(const StompNewOptions& o);
Settings settingsOf(const StompNewOptions& o);

PlanResult solveStompNew(const DualArmProblem& problem, const PlanningOptions& common, const StompNewOptions& options,
                         const Termination& termination = {});

}  // namespace dualpick::planning
