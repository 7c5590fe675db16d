// The original STOMP (Kalakrishnan, Chitta, Theodorou, Pastor, Schaal, ICRA 2011) as a peer of
// STOMP-New: the same joint-space keyframes (start and goal fixed, linear interpolation as the
// initial trajectory) and the same cost terms (costs.h), plus the control cost
// 1/2 sum_j |A theta_j + b_j|^2 (sum of squared finite-difference accelerations per joint j, the
// fixed start and goal entering as the boundary terms b_j; R = A^T A); noise drawn per joint from
// N(0, R^-1); per-keyframe probabilities exp(-h (S - min) / (max - min)); the probability-weighted
// update smoothed by M (R^-1 with columns scaled to a maximum of 1 / n). There is no closure
// handling besides the closure term in the state cost (that is the point of the comparison with
// STOMP-New's projection). Validity is judged exactly as for STOMP-New (planner.h: checkPath);
// the planner returns as soon as a rollout or an update passes that dense check.
//
// solveStomp is a pure function of its arguments (std::mt19937 seeded from PlanningOptions::seed)
// and thread-safe as long as each call has its own problem.obstacles.
#pragma once

#include <Eigen/Core>
#include <random>

#include "dualpick/core/planning/planner.h"

namespace dualpick::planning {

struct StompOptions {
  int keyframes = 15;  // N, start and goal included (as STOMP-New, so both search the same space)
  int rollouts = 10;   // K new noisy trajectories per iteration (as STOMP-New)
  // The best of the previous iteration's K new rollouts (by their total cost) that join this
  // iteration's K new ones, their noise taken relative to the new trajectory (the reuse of
  // common STOMP implementations; costs not re-evaluated: the trajectories are the same). Reused
  // for one iteration only: an elite kept for good anchors the update, and with closure the search
  // then stalls outside the closure tolerance. 0: the paper's plain K rollouts.
  int reused_rollouts = 5;
  // Largest standard deviation of the N(0, R^-1) noise [rad] at iteration 0 (R^-1 is normalised
  // so that its largest diagonal element is 1; the middle keyframes get this, those near the
  // fixed ends less). Decay and floor as STOMP-New's noise, for a like-for-like comparison.
  double noise_stddev = 0.1;
  double noise_decay = 0.97;       // multiplied in per iteration
  double min_noise_stddev = 0.01;  // rad, floor of the decayed noise
  double sensitivity = 10.0;       // h of exp(-h (S - min) / (max - min)) (the paper's value)
  // Weight of the control cost in the per-keyframe rollout costs and the trajectory cost; small
  // so that the state cost terms (each up to 1 when valid, >= C when violated) dominate, as in
  // the paper where the control cost only regularises (M already smooths the update).
  double control_cost_weight = 1e-4;
};
// Empty when fine, else the offending field and value.
std::string invalidStompOptions(const StompOptions& o);
Settings settingsOf(const StompOptions& o);

PlanResult solveStomp(const DualArmProblem& problem, const PlanningOptions& common, const StompOptions& options,
                      const Termination& termination = {});

// ---- the paper's matrices over n = `interior` free keyframes (start and goal excluded), n >= 1 ----
// A, (n + 2) x n: finite-difference accelerations at every keyframe, start and goal included
// (the keyframe before the start and after the goal repeat them: rest at both ends). Applied to
// the interior values of one joint it gives the accelerations up to the boundary terms of the
// fixed endpoints.
Eigen::MatrixXd stompDifferenceMatrix(int interior);
// R = A^T A, n x n, symmetric positive definite (pentadiagonal 1 -4 6 -4 1).
Eigen::MatrixXd stompControlMatrix(int interior);
// M: R^-1 with each column scaled so that its largest element is 1 / n (the paper's N, the
// number of free waypoints), i.e. M = R^-1 D with D positive diagonal. M is persymmetric, and M
// D^-1 = R^-1 is symmetric positive definite, so M's eigenvalues are real and positive; M itself
// is NOT symmetric (the column maxima differ: those near the fixed ends are smaller), and for
// n >= 13 not even its symmetric part is positive definite. On smooth updates its gain is about
// 0.5-0.6 (a bump shaped like a column of R^-1) to 0.94 (a constant offset, n = 13).
Eigen::MatrixXd stompSmoothingMatrix(int interior);
// L, n x n lower triangular, with L L^T = R^-1 / max_i (R^-1)_ii: sigma L z (z ~ N(0, I)) has
// covariance proportional to R^-1 and largest standard deviation sigma.
Eigen::MatrixXd stompNoiseFactor(int interior);
// Fills `noise` (n x joints, already sized) column by column with stddev * factor * z, z drawn
// from `rng`: one N(0, stddev^2 R^-1 / max diag) sample per joint, joints independent.
void sampleStompNoise(const Eigen::MatrixXd& factor, double stddev, std::mt19937& rng, Eigen::MatrixXd& noise);

}  // namespace dualpick::planning
