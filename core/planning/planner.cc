#include "dualpick/core/planning/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace dualpick::planning {

std::string invalidPlanningOptions(const PlanningOptions& o) {
  std::ostringstream s;
  if (o.dense_checks_per_transition < 0)
    s << "dense_checks_per_transition must be >= 0, got " << o.dense_checks_per_transition;
  else if (!std::isfinite(o.max_check_step))
    s << "max_check_step must be finite, got " << o.max_check_step;
  else if (!(o.velocity_scale > 0.0 && o.velocity_scale <= 1.0))
    s << "velocity_scale must be in (0, 1], got " << o.velocity_scale;
  else if (!(o.acceleration_limit > 0.0 && std::isfinite(o.acceleration_limit)))
    s << "acceleration_limit must be finite and > 0, got " << o.acceleration_limit;
  else if (!(o.min_segment_time >= 0.0))
    s << "min_segment_time must be >= 0, got " << o.min_segment_time;
  return s.str();
}

Settings settingsOf(const PlanningOptions& o) {
  return {{"dense_checks_per_transition", o.dense_checks_per_transition},
          {"max_check_step", o.max_check_step},
          {"continuous_timing", o.timing == Timing::kContinuous ? 1.0 : 0.0},
          {"velocity_scale", o.velocity_scale},
          {"acceleration_limit", o.acceleration_limit},
          {"min_segment_time", o.min_segment_time},
          {"d_safe", o.costs.d_safe},
          {"joint_limit_margin", o.costs.joint_limit_margin},
          {"closure_t_max", o.costs.closure_t_max},
          {"closure_o_max", o.costs.closure_o_max}};
}

const char* toString(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kSolved: return "solved";
    case PlannerStatus::kTimeout: return "timeout";
    case PlannerStatus::kIterationLimit: return "iteration limit";
    case PlannerStatus::kInvalidStart: return "invalid start";
    case PlannerStatus::kInvalidGoal: return "invalid goal";
    case PlannerStatus::kInvalidProblem: return "invalid problem";
    case PlannerStatus::kCancelled: return "cancelled";
  }
  return "unknown";
}

std::optional<PlanResult> rejectRequest(const DualArmProblem& problem, const PlanningOptions& options,
                                        std::optional<DualArmCosts>& costs_out) {
  auto reject = [](PlannerStatus status, std::string reason) {
    PlanResult r;
    r.status = status;
    r.reason = std::move(reason);
    return std::optional<PlanResult>(std::move(r));
  };
  if (auto r = invalidPlanningOptions(options); !r.empty()) return reject(PlannerStatus::kInvalidProblem, "options: " + r);
  const auto check = validateProblem(problem);
  switch (check.issue) {
    case ProblemIssue::kNone: break;
    case ProblemIssue::kInvalidProblem: return reject(PlannerStatus::kInvalidProblem, check.reason);
    case ProblemIssue::kInvalidStart: return reject(PlannerStatus::kInvalidStart, check.reason);
    case ProblemIssue::kInvalidGoal: return reject(PlannerStatus::kInvalidGoal, check.reason);
  }
  DualArmCosts& costs = costs_out.emplace(problem, options.costs);
  if (const auto c = costs.configuration(problem.start); c.violations != kViolationNone)
    return reject(PlannerStatus::kInvalidStart, "start violates: " + describeViolations(c.violations));
  if (const auto c = costs.configuration(problem.goal); c.violations != kViolationNone)
    return reject(PlannerStatus::kInvalidGoal, "goal violates: " + describeViolations(c.violations) +
                                                   (problem.closure ? " (closure measured against the start)" : ""));
  return std::nullopt;
}

PathCheck checkPath(DualArmCosts& costs, const std::vector<Eigen::VectorXd>& keyframes, const PlanningOptions& options) {
  PathCheck c;
  c.cost = costs.trajectory(keyframes, options.dense_checks_per_transition, c.transitions, options.max_check_step);
  for (const auto& t : c.transitions) c.violations |= t.violations;
  c.valid = keyframes.size() >= 2 && c.violations == kViolationNone;
  return c;
}

void pruneKeyframes(DualArmCosts& costs, std::vector<Eigen::VectorXd>& keyframes, const PlanningOptions& options) {
  if (keyframes.size() < 3) return;
  std::vector<TransitionCost> t;
  auto segmentValid = [&](size_t a, size_t b) {
    costs.trajectory({keyframes[a], keyframes[b]}, options.dense_checks_per_transition, t, options.max_check_step);
    return t.front().valid();
  };
  std::vector<Eigen::VectorXd> kept = {keyframes.front()};
  size_t i = 0;
  while (i + 1 < keyframes.size()) {
    size_t j = i + 1;  // kept when nothing farther is valid
    while (j + 1 < keyframes.size() && segmentValid(i, j + 1)) ++j;
    kept.push_back(keyframes[j]);
    i = j;
  }
  keyframes.swap(kept);
}

void smoothKeyframes(DualArmCosts& costs, std::vector<Eigen::VectorXd>& keyframes, const PlanningOptions& options,
                     int passes, bool closure_projection, int projection_iterations) {
  // A change is kept when the new segments are valid and come no nearer the obstacles than the
  // old ones (their obstacle term, within d_safe, is not larger): a path pulled tight would
  // graze the table where the model's geometry and the simulation's differ.
  std::vector<TransitionCost> t;
  auto obstacleCost = [&](const std::vector<Eigen::VectorXd>& path) {
    costs.trajectory(path, options.dense_checks_per_transition, t, options.max_check_step);
    double c = 0.0;
    for (const auto& tc : t) {
      if (!tc.valid()) return std::numeric_limits<double>::infinity();
      c += tc.obstacle;
    }
    return c;
  };
  auto& k = keyframes;
  for (int pass = 0; pass < passes; ++pass) {
    bool changed = false;
    // Drop keyframes whose neighbours see each other.
    for (std::size_t i = 1; i + 1 < k.size();) {
      if (obstacleCost({k[i - 1], k[i + 1]}) <= obstacleCost({k[i - 1], k[i], k[i + 1]})) {
        k.erase(k.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      } else {
        ++i;
      }
    }
    // Move the others halfway towards their neighbours' midpoint.
    for (std::size_t i = 1; i + 1 < k.size(); ++i) {
      Eigen::VectorXd q = 0.5 * k[i] + 0.25 * (k[i - 1] + k[i + 1]);
      if (closure_projection) costs.projectClosure(q, projection_iterations);
      q = q.cwiseMax(costs.lower()).cwiseMin(costs.upper());
      if (obstacleCost({k[i - 1], q, k[i + 1]}) > obstacleCost({k[i - 1], k[i], k[i + 1]})) continue;
      k[i] = q;
      changed = true;
    }
    if (!changed) break;
  }
}

namespace {

BlendedTimingOptions blendedOptions(const PlanningOptions& o) {
  BlendedTimingOptions s;
  s.min_segment_time = o.min_segment_time;
  return s;
}

}  // namespace

robot::JointTrajectory timePlan(const std::vector<std::string>& joints, const std::vector<Eigen::VectorXd>& keyframes,
                                const Eigen::VectorXd& velocity_limits, const PlanningOptions& options) {
  if (options.timing == Timing::kContinuous)
    return blendedTiming(joints, keyframes, std::vector<bool>(keyframes.size(), true),
                        velocity_limits * options.velocity_scale, options.acceleration_limit, blendedOptions(options));
  return robot::JointTrajectory::timeParametrised(joints, keyframes, velocity_limits, options.velocity_scale,
                                                  options.min_segment_time, options.acceleration_limit);
}

TimedPath timeCheckedPath(DualArmCosts& costs, const std::vector<std::string>& joints,
                          const std::vector<Eigen::VectorXd>& keyframes, const PathCheck& path_check,
                          const PlanningOptions& options) {
  const Eigen::VectorXd vmax = costs.velocityLimits() * options.velocity_scale;
  // The samples are checked as the keyframes were: as many per segment at least, none farther
  // apart than max_check_step (checkPath adds straight-line checks between far samples).
  PlanningOptions sample_check = options;
  sample_check.dense_checks_per_transition = 0;
  const int per_segment = options.dense_checks_per_transition + 1;
  std::vector<bool> stops(keyframes.size(), false);
  stops.front() = stops.back() = true;
  for (std::size_t round = 0; round < keyframes.size(); ++round) {
    TimedPath timed;
    std::vector<BlendInterval> blends;
    timed.trajectory = blendedTiming(joints, keyframes, stops, vmax, options.acceleration_limit, blendedOptions(options), &blends);
    const robot::JointTrajectory& tr = timed.trajectory;
    const double T = tr.duration();
    int count = per_segment * static_cast<int>(keyframes.size() - 1);
    if (options.max_check_step > 0.0) {
      double length = 0.0;  // of the largest joint move, an upper bound on its path
      for (std::size_t k = 1; k < tr.positions.size(); ++k)
        length += (tr.positions[k] - tr.positions[k - 1]).cwiseAbs().maxCoeff();
      count = std::max(count, static_cast<int>(std::ceil(length / options.max_check_step)));
    }
    std::vector<Eigen::VectorXd> samples;
    std::vector<double> at;
    for (int i = 0; i <= count; ++i) {
      at.push_back(T * i / count);
      samples.push_back(tr.positionAt(at.back()));
    }
    timed.check = checkPath(costs, samples, sample_check);
    if (timed.check.valid) {
      timed.stops = static_cast<int>(std::count(stops.begin() + 1, stops.end() - 1, true));
      return timed;
    }
    // Rest at the keyframe whose blend is nearest each failing transition (its path then keeps to
    // the checked segments there).
    bool added = false;
    for (std::size_t i = 0; i < timed.check.transitions.size(); ++i) {
      if (timed.check.transitions[i].valid()) continue;
      const double t0 = at[i], t1 = at[i + 1];
      std::size_t best = 0;
      double best_gap = std::numeric_limits<double>::infinity();
      for (std::size_t k = 1; k + 1 < keyframes.size(); ++k) {
        if (stops[k]) continue;
        const double gap = std::max({0.0, blends[k].begin - t1, t0 - blends[k].end});
        if (gap < best_gap) {
          best_gap = gap;
          best = k;
        }
      }
      // A failure off every blend lies on the checked segments: stopping helps nowhere.
      if (best > 0 && best_gap <= 1e-9) {
        stops[best] = true;
        added = true;
      }
    }
    if (!added) break;
  }
  PlanningOptions rest = options;
  rest.timing = Timing::kRestToRest;
  TimedPath timed;
  timed.trajectory = timePlan(joints, keyframes, costs.velocityLimits(), rest);
  timed.check = path_check;
  timed.stops = static_cast<int>(keyframes.size()) - 2;
  timed.rest_to_rest = true;
  return timed;
}

void finishPlan(PlanResult& result, const DualArmProblem& problem, DualArmCosts& costs, const PlanningOptions& options,
                std::vector<Eigen::VectorXd> keyframes, const PathCheck& check, PlannerStatus status, std::string reason,
                PlannerStatus failure_status) {
  result.cost = check.cost;
  std::optional<TimedPath> timed;
  if (!keyframes.empty() && check.valid && options.timing == Timing::kContinuous)
    timed = timeCheckedPath(costs, problem.joints, keyframes, check, options);
  result.max_closure_translation = result.max_closure_rotation = result.max_closure_angle = 0.0;
  for (const auto& t : (timed ? timed->check : check).transitions) {
    result.max_closure_translation = std::max(result.max_closure_translation, t.max_t_dev);
    result.max_closure_rotation = std::max(result.max_closure_rotation, t.max_o_dev);
    result.max_closure_angle = std::max(result.max_closure_angle, t.max_angle);
  }
  if (!check.valid) {
    if (status == PlannerStatus::kSolved) status = failure_status;
    if (!keyframes.empty()) reason += "; best trajectory still violates: " + describeViolations(check.violations);
  }
  result.status = status;
  result.reason = std::move(reason);
  if (timed) {
    result.trajectory = std::move(timed->trajectory);
    result.trajectory_stops = timed->stops;
  } else if (!keyframes.empty()) {
    result.trajectory = timePlan(problem.joints, keyframes, costs.velocityLimits(), options);
    result.trajectory_stops = static_cast<int>(keyframes.size()) - 2;
  }
  result.keyframes = std::move(keyframes);
}

// N keyframes along start, initial_path..., goal, evenly spaced by length in joint space (the
// straight line when there is no initial path).
std::vector<Eigen::VectorXd> initialKeyframes(const DualArmProblem& problem, int N) {
  std::vector<Eigen::VectorXd> polyline = {problem.start};
  polyline.insert(polyline.end(), problem.initial_path.begin(), problem.initial_path.end());
  polyline.push_back(problem.goal);
  std::vector<double> at = {0.0};  // cumulative length at each vertex
  for (std::size_t k = 1; k < polyline.size(); ++k) at.push_back(at.back() + (polyline[k] - polyline[k - 1]).norm());
  std::vector<Eigen::VectorXd> out(static_cast<std::size_t>(N));
  std::size_t k = 1;
  for (int i = 0; i < N; ++i) {
    const double s = at.back() * static_cast<double>(i) / (N - 1);
    while (k + 1 < polyline.size() && at[k] < s) ++k;
    const double span = at[k] - at[k - 1];
    const double f = span > 0.0 ? std::clamp((s - at[k - 1]) / span, 0.0, 1.0) : 1.0;
    out[static_cast<std::size_t>(i)] = polyline[k - 1] + f * (polyline[k] - polyline[k - 1]);
  }
  out.front() = problem.start;
  out.back() = problem.goal;
  return out;
}

}  // namespace dualpick::planning
