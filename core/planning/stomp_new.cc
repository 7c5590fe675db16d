#include "dualpick/core/planning/stomp_new.h"

#include <algorithm>
#include <optional>
#include <cmath>
#include <random>
#include <stdexcept>

namespace dualpick::planning {

namespace {

using Keyframes = std::vector<Eigen::VectorXd>;




struct Evaluated {
  Keyframes keyframes;
  std::vector<TransitionCost> transitions;
  double cost = 0.0;
  bool valid = false;
};

bool allValid(const std::vector<TransitionCost>& t) {
  return std::all_of(t.begin(), t.end(), [](const TransitionCost& c) { return c.valid(); });
}

// Coarse first (the optimisation's cost signal), the dense validity check only when the coarse
// one passes; a dense failure keeps the dense costs, so the violation it found steers the update.
void evaluate(DualArmCosts& costs, const PlanningOptions& common, const StompNewOptions& options, Evaluated& e) {
  if (options.coarse_checks_per_transition >= 0) {
    e.cost = costs.trajectory(e.keyframes, options.coarse_checks_per_transition, e.transitions, 0.0);
    e.valid = false;
    if (!allValid(e.transitions)) return;
  }
  e.cost = costs.trajectory(e.keyframes, common.dense_checks_per_transition, e.transitions, common.max_check_step);
  e.valid = allValid(e.transitions);
}

}  // namespace

Settings settingsOf(const StompNewOptions& o) {
  return {{"keyframes", o.keyframes},
          {"rollouts", o.rollouts},
          {"noise_stddev", o.noise_stddev},
          {"closure_noise_stddev", o.closure_noise_stddev},
          {"noise_decay", o.noise_decay},
          {"min_noise_stddev", o.min_noise_stddev},
          {"stall_iterations", o.stall_iterations},
          {"sensitivity", o.sensitivity},
          {"closure_projection", o.closure_projection ? 1.0 : 0.0},
          {"coarse_checks_per_transition", o.coarse_checks_per_transition},
          {"projection_iterations", o.projection_iterations},
          {"smoothing_passes", o.smoothing_passes}};
}

std::string invalidStompNewOptions(const StompNewOptions& o) {
  if (o.keyframes < 3) return "keyframes must be >= 3";
  if (o.rollouts < 1) return "rollouts must be >= 1";
  if (!(o.noise_stddev > 0.0) || !(o.closure_noise_stddev > 0.0) || !(o.min_noise_stddev > 0.0) ||
      !(o.noise_decay > 0.0 && o.noise_decay <= 1.0))
    return "noise_stddev, closure_noise_stddev, min_noise_stddev must be > 0 and noise_decay in (0, 1]";
  if (!(o.sensitivity > 0.0)) return "sensitivity must be > 0";
  if (o.projection_iterations < 0) return "projection_iterations must be >= 0";
  if (o.smoothing_passes < 0) return "smoothing_passes must be >= 0";
  return {};
}

PlanResult solveStompNew(const DualArmProblem& problem, const PlanningOptions& common, const StompNewOptions& options,
                         const Termination& termination) {
  const Stopwatch clock;
  auto elapsed = [&] { return clock.seconds(); };
  PlanResult result;
  auto finish = [&](PlannerStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.planning_time_s = elapsed();
    return result;
  };

  if (auto r = invalidStompNewOptions(options); !r.empty()) return finish(PlannerStatus::kInvalidProblem, "options: " + r);
  std::optional<DualArmCosts> costs_storage;
  if (auto rejected = rejectRequest(problem, common, costs_storage)) {
    result = std::move(*rejected);
    return finish(result.status, result.reason);
  }
  DualArmCosts& costs = *costs_storage;
  const int J = costs.size();
  const int N = options.keyframes;
  const bool project = problem.closure && options.closure_projection;
  auto projectInterior = [&](Keyframes& k) {
    if (!project) return;
    for (int i = 1; i + 1 < N; ++i) costs.projectClosure(k[i], options.projection_iterations);
  };

  // Initial trajectory: linear interpolation, or the problem's initial path resampled evenly by
  // its length in joint space (projected onto the closure manifold when asked).
  Evaluated current;
  current.keyframes = initialKeyframes(problem, N);
  projectInterior(current.keyframes);
  evaluate(costs, common, options, current);
  Evaluated best = current;
  const Evaluated initial = current;
  double best_since_restart = current.cost;

  auto report = [&](const Evaluated& e, PlannerStatus status, std::string reason) {
    PathCheck check;
    Keyframes keyframes = e.keyframes;
    if (e.valid && options.smoothing_passes > 0) {
      smoothKeyframes(costs, keyframes, common, options.smoothing_passes, project, options.projection_iterations);
      check = checkPath(costs, keyframes, common);
      if (!check.valid)  // every move and every dropped keyframe was checked: a bug if not
        throw std::logic_error("solveStompNew: the smoothed trajectory fails its check: " +
                               describeViolations(check.violations));
    } else if (e.valid) {  // densely checked already
      check.transitions = e.transitions;
      check.cost = e.cost;
      check.valid = true;
    } else {
      check = checkPath(costs, keyframes, common);
    }
    finishPlan(result, problem, costs, common, keyframes, check, status, std::move(reason));
    return finish(result.status, result.reason);
  };
  if (current.valid) return report(current, PlannerStatus::kSolved, "initial trajectory valid");

  std::mt19937 rng(common.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int K = options.rollouts;
  std::vector<Evaluated> rollouts(K);
  std::vector<Keyframes> noise(K, Keyframes(N, Eigen::VectorXd::Zero(J)));
  std::vector<Eigen::MatrixXd> null_space(N);
  Eigen::MatrixXd S(K, N);  // per-keyframe cost of each rollout
  Evaluated updated;
  Keyframes delta(N, Eigen::VectorXd::Zero(J));
  Eigen::VectorXd eps(J);

  int noise_epoch = 0;       // iteration at which the noise decay (re)started
  int last_improvement = 0;  // iteration at which `best` last improved by a relative 1e-3
  for (int iteration = 0;; ++iteration) {
    result.iterations = iteration;
    if (options.stall_iterations > 0 && iteration - std::max(last_improvement, noise_epoch) >= options.stall_iterations) {
      noise_epoch = iteration;  // restart: the initial trajectory, full noise (the rng goes on)
      current = initial;
      best_since_restart = initial.cost;
    }
    if (termination.cancel != nullptr && termination.cancel->load())
      return report(best, PlannerStatus::kCancelled, "cancelled after " + std::to_string(iteration) + " iterations");
    if (elapsed() >= termination.time_limit_s)
      return report(best, PlannerStatus::kTimeout,
                    "no valid trajectory within " + std::to_string(termination.time_limit_s) + " s");
    if (iteration >= termination.max_iterations)
      return report(best, PlannerStatus::kIterationLimit,
                    "no valid trajectory within " + std::to_string(termination.max_iterations) + " iterations");

    const double sigma0 = project ? options.closure_noise_stddev : options.noise_stddev;
    const double sigma = std::max(options.min_noise_stddev, sigma0 * std::pow(options.noise_decay, iteration - noise_epoch));
    if (project)
      for (int i = 1; i + 1 < N; ++i) costs.closureNullSpace(current.keyframes[i], null_space[i]);
    for (int k = 0; k < K; ++k) {
      Evaluated& r = rollouts[k];
      r.keyframes = current.keyframes;
      for (int i = 1; i + 1 < N; ++i) {
        for (int j = 0; j < J; ++j) eps[j] = sigma * normal(rng);
        if (project) eps = null_space[i] * eps;
        r.keyframes[i] = (current.keyframes[i] + eps).cwiseMax(costs.lower()).cwiseMin(costs.upper());
        if (project) costs.projectClosure(r.keyframes[i], options.projection_iterations);
        noise[k][i] = r.keyframes[i] - current.keyframes[i];
      }
      evaluate(costs, common, options, r);
      if (r.valid) {
        result.iterations = iteration + 1;
        return report(r, PlannerStatus::kSolved, "valid rollout in iteration " + std::to_string(iteration));
      }
      for (int i = 1; i + 1 < N; ++i) S(k, i) = r.transitions[i - 1].total + r.transitions[i].total;
      if (elapsed() >= termination.time_limit_s) break;
    }
    // Probability-weighted update per keyframe.
    for (int i = 1; i + 1 < N; ++i) {
      const double lo = S.col(i).minCoeff(), hi = S.col(i).maxCoeff();
      const double range = hi - lo;
      Eigen::VectorXd P(K);
      for (int k = 0; k < K; ++k) P[k] = range > 0.0 ? std::exp(-options.sensitivity * (S(k, i) - lo) / range) : 1.0;
      P /= P.sum();
      delta[i].setZero();
      for (int k = 0; k < K; ++k) delta[i] += P[k] * noise[k][i];
    }
    // Smooth the update along the trajectory ([1 2 1] / 4, ends fixed).
    updated.keyframes = current.keyframes;
    for (int i = 1; i + 1 < N; ++i) {
      const Eigen::VectorXd prev = i > 1 ? delta[i - 1] : Eigen::VectorXd::Zero(J);
      const Eigen::VectorXd next = i + 2 < N ? delta[i + 1] : Eigen::VectorXd::Zero(J);
      updated.keyframes[i] =
          (current.keyframes[i] + 0.25 * prev + 0.5 * delta[i] + 0.25 * next).cwiseMax(costs.lower()).cwiseMin(costs.upper());
    }
    projectInterior(updated.keyframes);
    evaluate(costs, common, options, updated);
    if (updated.valid) {
      result.iterations = iteration + 1;
      return report(updated, PlannerStatus::kSolved, "valid update in iteration " + std::to_string(iteration));
    }
    // Keep the best: the update, or the best rollout when it is cheaper.
    const Evaluated* next = &updated;
    for (const auto& r : rollouts)
      if (r.cost < next->cost && !r.transitions.empty()) next = &r;
    current = *next;
    if (current.cost < best_since_restart * (1.0 - 1e-3)) last_improvement = iteration;
    best_since_restart = std::min(best_since_restart, current.cost);
    if (current.cost < best.cost) best = current;
  }
}

}  // namespace dualpick::planning
