#include "dualpick/core/planning/stomp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace dualpick::planning {

namespace {

using Keyframes = std::vector<Eigen::VectorXd>;

// A trajectory with its dense check and costs.
struct Rollout {
  Keyframes keyframes;
  std::vector<TransitionCost> transitions;
  Eigen::VectorXd control;  // per keyframe (interior only; the ends stay 0)
  double state_cost = 0.0;  // Eq. 1 summed over transitions
  double total = 0.0;       // state + control
  bool valid = false;
};

// Squared-acceleration control cost per keyframe, weight w: the acceleration at every keyframe
// (start and goal repeated beyond the ends, as stompDifferenceMatrix) of 1/2 w |a|^2, the terms of
// the start and goal charged to their interior neighbours; the sum is 1/2 w sum_j |A theta_j + b_j|^2.
void controlCosts(const Keyframes& k, double w, Eigen::VectorXd& out) {
  const int N = static_cast<int>(k.size());
  out.setZero(N);
  auto half_sq = [&](const Eigen::VectorXd& a) { return 0.5 * w * a.squaredNorm(); };
  for (int i = 1; i + 1 < N; ++i) out[i] = half_sq(k[i - 1] - 2.0 * k[i] + k[i + 1]);
  out[1] += half_sq(k[1] - k[0]);
  out[N - 2] += half_sq(k[N - 2] - k[N - 1]);
}

void evaluate(DualArmCosts& costs, const PlanningOptions& common, double control_weight, Rollout& r) {
  r.state_cost = costs.trajectory(r.keyframes, common.dense_checks_per_transition, r.transitions, common.max_check_step);
  r.valid = std::all_of(r.transitions.begin(), r.transitions.end(), [](const TransitionCost& t) { return t.valid(); });
  controlCosts(r.keyframes, control_weight, r.control);
  r.total = r.state_cost + r.control.sum();
}

Eigen::MatrixXd inverseControlMatrix(int interior) {
  const Eigen::MatrixXd R = stompControlMatrix(interior);
  return R.llt().solve(Eigen::MatrixXd::Identity(interior, interior));
}

void requireInterior(int interior) {
  if (interior < 1) throw std::invalid_argument("stomp matrices: interior must be >= 1, got " + std::to_string(interior));
}

}  // namespace

Eigen::MatrixXd stompDifferenceMatrix(int interior) {
  requireInterior(interior);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(interior + 2, interior);
  for (int j = 0; j < interior; ++j) {
    A(j, j) = 1.0;
    A(j + 1, j) = -2.0;
    A(j + 2, j) = 1.0;
  }
  return A;
}

Eigen::MatrixXd stompControlMatrix(int interior) {
  const Eigen::MatrixXd A = stompDifferenceMatrix(interior);
  return A.transpose() * A;
}

Eigen::MatrixXd stompSmoothingMatrix(int interior) {
  Eigen::MatrixXd M = inverseControlMatrix(interior);
  for (int j = 0; j < interior; ++j) M.col(j) /= M.col(j).maxCoeff() * interior;
  return M;
}

Eigen::MatrixXd stompNoiseFactor(int interior) {
  requireInterior(interior);
  const Eigen::MatrixXd Rinv = inverseControlMatrix(interior);
  const Eigen::MatrixXd normalised = Rinv / Rinv.diagonal().maxCoeff();
  return normalised.llt().matrixL();
}

void sampleStompNoise(const Eigen::MatrixXd& factor, double stddev, std::mt19937& rng, Eigen::MatrixXd& noise) {
  if (noise.rows() != factor.rows())
    throw std::invalid_argument("sampleStompNoise: noise has " + std::to_string(noise.rows()) + " rows, factor " +
                                std::to_string(factor.rows()));
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd z(factor.rows());
  for (Eigen::Index j = 0; j < noise.cols(); ++j) {
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = stddev * normal(rng);
    noise.col(j).noalias() = factor.triangularView<Eigen::Lower>() * z;
  }
}

Settings settingsOf(const StompOptions& o) {
  return {{"keyframes", o.keyframes},
          {"rollouts", o.rollouts},
          {"reused_rollouts", o.reused_rollouts},
          {"noise_stddev", o.noise_stddev},
          {"noise_decay", o.noise_decay},
          {"min_noise_stddev", o.min_noise_stddev},
          {"sensitivity", o.sensitivity},
          {"control_cost_weight", o.control_cost_weight}};
}

std::string invalidStompOptions(const StompOptions& o) {
  std::ostringstream s;
  if (o.keyframes < 3)
    s << "keyframes must be >= 3, got " << o.keyframes;
  else if (o.rollouts < 1)
    s << "rollouts must be >= 1, got " << o.rollouts;
  else if (o.reused_rollouts < 0)
    s << "reused_rollouts must be >= 0, got " << o.reused_rollouts;
  else if (!(o.noise_stddev > 0.0) || !std::isfinite(o.noise_stddev))
    s << "noise_stddev must be finite and > 0, got " << o.noise_stddev;
  else if (!(o.noise_decay > 0.0 && o.noise_decay <= 1.0))
    s << "noise_decay must be in (0, 1], got " << o.noise_decay;
  else if (!(o.min_noise_stddev > 0.0) || !std::isfinite(o.min_noise_stddev))
    s << "min_noise_stddev must be finite and > 0, got " << o.min_noise_stddev;
  else if (!(o.sensitivity > 0.0) || !std::isfinite(o.sensitivity))
    s << "sensitivity must be finite and > 0, got " << o.sensitivity;
  else if (!(o.control_cost_weight >= 0.0) || !std::isfinite(o.control_cost_weight))
    s << "control_cost_weight must be finite and >= 0, got " << o.control_cost_weight;
  return s.str();
}

PlanResult solveStomp(const DualArmProblem& problem, const PlanningOptions& common, const StompOptions& options,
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

  if (auto r = invalidStompOptions(options); !r.empty()) return finish(PlannerStatus::kInvalidProblem, "options: " + r);
  std::optional<DualArmCosts> costs_storage;
  if (auto rejected = rejectRequest(problem, common, costs_storage)) {
    result = std::move(*rejected);
    return finish(result.status, result.reason);
  }
  DualArmCosts& costs = *costs_storage;
  const int J = costs.size();
  const int N = options.keyframes;
  const int n = N - 2;  // free keyframes
  const double w = options.control_cost_weight;

  // Initial trajectory: linear interpolation, nothing else (the paper's initialisation).
  Rollout current;
  current.keyframes.resize(N);
  for (int i = 0; i < N; ++i)
    current.keyframes[i] = problem.start + (problem.goal - problem.start) * (static_cast<double>(i) / (N - 1));
  evaluate(costs, common, w, current);
  Rollout best = current;

  auto report = [&](const Rollout& r, PlannerStatus status, std::string reason) {
    PathCheck check;
    check.transitions = r.transitions;
    check.cost = r.state_cost;
    check.valid = r.valid;
    for (const auto& t : r.transitions) check.violations |= t.violations;
    finishPlan(result, problem, costs, common, r.keyframes, check, status, std::move(reason));
    return finish(result.status, result.reason);
  };
  if (current.valid) return report(current, PlannerStatus::kSolved, "initial trajectory valid");

  const Eigen::MatrixXd factor = stompNoiseFactor(n);
  const Eigen::MatrixXd M = stompSmoothingMatrix(n);
  std::mt19937 rng(common.seed);
  const int K_new = options.rollouts;
  const int K_max = K_new + options.reused_rollouts;
  std::vector<Rollout> rollouts;  // this iteration's: reused ones first, then the new ones
  rollouts.reserve(static_cast<size_t>(K_max));
  std::vector<Rollout> kept;  // the best of the previous iteration, for reuse
  Eigen::MatrixXd eps(n, J);
  std::vector<Eigen::MatrixXd> noise;  // per rollout, n x J: its keyframes minus the current ones
  Eigen::MatrixXd S, delta(n, J);
  Rollout updated;

  for (int iteration = 0;; ++iteration) {
    result.iterations = iteration;
    if (termination.cancel != nullptr && termination.cancel->load())
      return report(best, PlannerStatus::kCancelled, "cancelled after " + std::to_string(iteration) + " iterations");
    if (elapsed() >= termination.time_limit_s)
      return report(best, PlannerStatus::kTimeout,
                    "no valid trajectory within " + std::to_string(termination.time_limit_s) + " s");
    if (iteration >= termination.max_iterations)
      return report(best, PlannerStatus::kIterationLimit,
                    "no valid trajectory within " + std::to_string(termination.max_iterations) + " iterations");

    const double sigma = std::max(options.min_noise_stddev, options.noise_stddev * std::pow(options.noise_decay, iteration));
    rollouts.clear();
    for (auto& r : kept) rollouts.push_back(std::move(r));
    kept.clear();
    const int first_new = static_cast<int>(rollouts.size());
    bool out_of_time = false;
    for (int k = 0; k < K_new; ++k) {
      sampleStompNoise(factor, sigma, rng, eps);
      Rollout r;
      r.keyframes = current.keyframes;
      for (int i = 1; i <= n; ++i)
        r.keyframes[i] = (current.keyframes[i] + eps.row(i - 1).transpose()).cwiseMax(costs.lower()).cwiseMin(costs.upper());
      evaluate(costs, common, w, r);
      if (r.valid) {
        result.iterations = iteration + 1;
        return report(r, PlannerStatus::kSolved, "valid rollout in iteration " + std::to_string(iteration));
      }
      if (r.total < best.total) best = r;
      rollouts.push_back(std::move(r));
      if (elapsed() >= termination.time_limit_s) {
        out_of_time = true;
        break;
      }
    }
    if (out_of_time) continue;  // the check at the top reports the timeout

    // Noise of every rollout relative to the current trajectory (the clamped draw for new ones,
    // the old trajectory's offset for reused ones) and per-keyframe costs S(k, i).
    const int K = static_cast<int>(rollouts.size());
    noise.resize(static_cast<size_t>(K));
    S.resize(K, n);
    for (int k = 0; k < K; ++k) {
      const Rollout& r = rollouts[static_cast<size_t>(k)];
      noise[static_cast<size_t>(k)].resize(n, J);
      for (int i = 1; i <= n; ++i) {
        noise[static_cast<size_t>(k)].row(i - 1) = (r.keyframes[i] - current.keyframes[i]).transpose();
        S(k, i - 1) = r.transitions[i - 1].total + r.transitions[i].total + r.control[i];
      }
    }
    // Probability-weighted noise per keyframe.
    Eigen::VectorXd P(K);
    for (int i = 0; i < n; ++i) {
      const double lo = S.col(i).minCoeff(), range = S.col(i).maxCoeff() - lo;
      for (int k = 0; k < K; ++k) P[k] = range > 0.0 ? std::exp(-options.sensitivity * (S(k, i) - lo) / range) : 1.0;
      P /= P.sum();
      delta.row(i).setZero();
      for (int k = 0; k < K; ++k) delta.row(i) += P[k] * noise[static_cast<size_t>(k)].row(i);
    }
    // Smoothed update, every joint: theta <- theta + M delta, clamped to the limits.
    const Eigen::MatrixXd smoothed = M * delta;
    updated.keyframes = current.keyframes;
    for (int i = 1; i <= n; ++i)
      updated.keyframes[i] =
          (current.keyframes[i] + smoothed.row(i - 1).transpose()).cwiseMax(costs.lower()).cwiseMin(costs.upper());
    evaluate(costs, common, w, updated);
    if (updated.valid) {
      result.iterations = iteration + 1;
      return report(updated, PlannerStatus::kSolved, "valid update in iteration " + std::to_string(iteration));
    }
    // The update is always taken (the paper); the cheapest trajectory seen (update or rollout) is
    // what a failure reports.
    current = updated;
    if (current.total < best.total) best = current;
    // Keep the cheapest of this iteration's new rollouts (whole-trajectory cost) for the next
    // iteration only: a reused rollout is not reused again, else one early elite anchors the
    // update for good (with closure the plain sampler then stalls outside the closure tolerance).
    if (options.reused_rollouts > 0) {
      std::vector<int> order(static_cast<size_t>(K - first_new));
      std::iota(order.begin(), order.end(), first_new);
      const int keep = std::min(options.reused_rollouts, static_cast<int>(order.size()));
      std::partial_sort(order.begin(), order.begin() + keep, order.end(), [&](int a, int b) {
        const double ta = rollouts[static_cast<size_t>(a)].total, tb = rollouts[static_cast<size_t>(b)].total;
        return ta < tb || (ta == tb && a < b);
      });
      for (int m = 0; m < keep; ++m) kept.push_back(std::move(rollouts[static_cast<size_t>(order[static_cast<size_t>(m)])]));
    }
  }
}

}  // namespace dualpick::planning
