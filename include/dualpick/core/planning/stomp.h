// The original STOMP (Kalakrishnan et al., ICRA 2011) as a peer of STOMP-New: the same joint
// space keyframes and state costs (costs.h, per configuration), plus the control cost
// 1/2 theta^T R theta with R = A^T A from the finite-difference acceleration matrix A; noise drawn
// from N(0, R^-1); the probability-weighted update smoothed by M (R^-1 with columns scaled to a
// maximum of 1 / N). Validity is judged exactly as for STOMP-New (planner.h: checkPath).
#pragma once

#include "dualpick/core/planning/planner.h"

namespace dualpick::planning {

struct StompOptions {
  int keyframes = 15;   // N, start and goal included
  int rollouts = 10;    // K noisy trajectories per iteration
  int reused_rollouts = 5;  // best rollouts of the previous iteration kept for importance sampling
  double noise_stddev = 0.1;   // scale of the N(0, R^-1) noise (after normalising R^-1 to max 1)
  double noise_decay = 0.97;
  double min_noise_stddev = 0.01;
  double sensitivity = 10.0;        // h of exp(-h (S - min) / (max - min))
  double control_cost_weight = 1e-4;  // of 1/2 theta^T R theta in the rollout costs
};
std::string invalidStompOptions(const StompOptions& o);

PlanResult solveStomp(const DualArmProblem& problem, const PlanningOptions& common, const StompOptions& options,
                      const Termination& termination = {});

}  // namespace dualpick::planning
