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
  double noise_stddev = 0.1;      // rad, per joint at iteration 0
  double noise_decay = 0.97;      // multiplied in per iteration
  double min_noise_stddev = 0.01; // rad
  double sensitivity = 10.0;      // h of exp(-h (S - min) / (max - min))
  // Our addition to the paper's sampler (false gives the paper's plain STOMP-New): with the
  // closure constraint, project the initial and every updated keyframe onto the closure manifold
  // (damped Gauss-Newton) and draw the noise in the closure Jacobian's null space.
  bool closure_projection = true;
  int projection_iterations = 6;
};
// Empty when fine, else the offending field and value.
std::string invalidStompNewOptions(const StompNewOptions& o);

PlanResult solveStompNew(const DualArmProblem& problem, const PlanningOptions& common, const StompNewOptions& options,
                         const Termination& termination = {});

}  // namespace dualpick::planning
