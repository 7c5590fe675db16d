#include "dualpick/core/planning/ompl_planners.h"

#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/Constraint.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace dualpick::planning {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// ---- reproducibility ----
// ompl::RNG::setSeed is process-wide and only allowed before the first RNG exists, so it cannot
// give one reproducible run per seed. Instead every random generator that influences a result is
// an instance we construct and re-seed with RNG::setLocalSeed (the generators are protected
// members of OMPL's classes): the state samplers (through the space's sampler allocator), the
// planner's and the simplifier's own generators. Each gets its own stream derived from
// PlanningOptions::seed. The one unseeded generator left is the pivot choice of OMPL's GNAT
// nearest-neighbour structure, which only shapes the search tree of an exact nearest-neighbour
// query, not its answer. Results are then a function of the seed as long as the planner finds its
// path and the simplifier converges within their time limits.
std::uint_fast32_t streamSeed(unsigned seed, std::uint64_t stream) {
  // splitmix64 of (seed, stream)
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ (stream * 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<std::uint_fast32_t>(z & 0xFFFFFFFFull);
}
enum Stream : std::uint64_t { kStreamPlanner = 1, kStreamSimplifier = 2, kStreamSamplers = 16 };

class SeededRealVectorSampler : public ob::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededBiEst : public og::BiEST {
 public:
  SeededBiEst(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::BiEST(si) { rng_.setLocalSeed(seed); }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// Every sampler the space hands out gets the next stream of the seed, in allocation order. A
// ProjectedStateSpace's samplers wrap (and only draw through) the ambient space's.
void seedSamplers(const ob::StateSpacePtr& ambient, unsigned seed) {
  auto counter = std::make_shared<std::uint64_t>(0);
  ambient->setStateSamplerAllocator([seed, counter](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededRealVectorSampler>(s, streamSeed(seed, kStreamSamplers + (*counter)++));
  });
}

void quietOmpl() {
  static const bool once = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return true;
  }();
  (void)once;
}

// ---- spaces, states, validity ----
ob::StateSpacePtr jointSpace(const DualArmCosts& costs) {
  const int n = costs.size();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i) {
    bounds.setLow(static_cast<unsigned>(i), costs.lower()[i]);
    bounds.setHigh(static_cast<unsigned>(i), costs.upper()[i]);
  }
  space->setBounds(bounds);
  return space;
}

void readState(const ob::State* s, bool constrained, int n, Eigen::VectorXd& out) {
  if (constrained)
    out = *s->as<ob::ConstrainedStateSpace::StateType>();
  else
    out = Eigen::Map<const Eigen::VectorXd>(s->as<ob::RealVectorStateSpace::StateType>()->values, n);
}

void writeState(const Eigen::VectorXd& theta, bool constrained, ob::State* s) {
  if (constrained)
    static_cast<Eigen::Map<Eigen::VectorXd>&>(*s->as<ob::ConstrainedStateSpace::StateType>()) = theta;
  else
    Eigen::Map<Eigen::VectorXd>(s->as<ob::RealVectorStateSpace::StateType>()->values, theta.size()) = theta;
}

// Valid: no cost term violated (costs.h), the same test the dense check applies.
class CostValidityChecker : public ob::StateValidityChecker {
 public:
  CostValidityChecker(ob::SpaceInformation* si, DualArmCosts& costs, bool constrained)
      : ob::StateValidityChecker(si), costs_(&costs), constrained_(constrained), theta_(costs.size()) {}
  bool isValid(const ob::State* s) const override {
    readState(s, constrained_, costs_->size(), theta_);
    return costs_->configuration(theta_).violations == kViolationNone;
  }

 private:
  DualArmCosts* costs_;  // not owned; one planning thread
  bool constrained_;
  mutable Eigen::VectorXd theta_;
};

// Straight joint-space motions, checked at exactly the configurations the common dense check
// (DualArmCosts::trajectory with PlanningOptions' density) visits on that segment, plus its end:
// strictly inside, max(dense_checks_per_transition, ceil(max |dq| / max_check_step) - 1) evenly
// spaced configurations, so no joint moves more than max_check_step between two checks. A path
// whose every segment passed here passes checkPath (up to rounding of the interpolation).
class DenseMotionValidator : public ob::MotionValidator {
 public:
  DenseMotionValidator(ob::SpaceInformation* si, DualArmCosts& costs, const PlanningOptions& common)
      : ob::MotionValidator(si),
        costs_(&costs),
        dense_(common.dense_checks_per_transition),
        max_step_(common.max_check_step),
        a_(costs.size()),
        b_(costs.size()),
        theta_(costs.size()) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    load(s1, s2);
    if (!valid(b_)) return fail();
    const int checks = interiorChecks();
    for (int k = 1; k <= checks; ++k)
      if (!valid(at(k, checks))) return fail();
    ++valid_;
    return true;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    load(s1, s2);
    const int checks = interiorChecks();
    for (int k = 1; k <= checks + 1; ++k) {
      const Eigen::VectorXd& q = k <= checks ? at(k, checks) : b_;
      if (valid(q)) continue;
      last_valid.second = static_cast<double>(k - 1) / (checks + 1);
      if (last_valid.first != nullptr) writeState(at(k - 1, checks), false, last_valid.first);
      return fail();
    }
    ++valid_;
    return true;
  }

 private:
  void load(const ob::State* s1, const ob::State* s2) const {
    readState(s1, false, costs_->size(), a_);
    readState(s2, false, costs_->size(), b_);
  }
  int interiorChecks() const {
    int checks = dense_;
    if (max_step_ > 0.0)
      checks = std::max(checks, static_cast<int>(std::ceil((b_ - a_).cwiseAbs().maxCoeff() / max_step_)) - 1);
    return checks;
  }
  const Eigen::VectorXd& at(int k, int checks) const {  // the formula of DualArmCosts::trajectory
    const double s = static_cast<double>(k) / (checks + 1);
    theta_ = a_ + s * (b_ - a_);
    return theta_;
  }
  bool valid(const Eigen::VectorXd& q) const { return costs_->configuration(q).violations == kViolationNone; }
  bool fail() const {
    ++invalid_;
    return false;
  }

  DualArmCosts* costs_;  // not owned; one planning thread
  int dense_;
  double max_step_;
  mutable Eigen::VectorXd a_, b_, theta_;
};

// The closure as an OMPL constraint: f = -closureError (so that J, the Jacobian DualArmCosts
// returns with it, is df/dtheta). The projection is OMPL's Newton iteration (theta -= J^+ f)
// with a small damping and each iterate clamped to the joint limits: OMPL's own projection
// ignores the bounds, and its samplers clamp afterwards, which pushes nearly all uniform samples
// of the 14-D box back off the manifold.
class ClosureConstraint : public ob::Constraint {
 public:
  ClosureConstraint(DualArmCosts& costs, double tolerance)
      : ob::Constraint(static_cast<unsigned>(costs.size()), 6, tolerance), costs_(&costs), J_(6, costs.size()) {}
  using ob::Constraint::function;
  using ob::Constraint::jacobian;
  using ob::Constraint::project;
  bool project(Eigen::Ref<Eigen::VectorXd> x) const override {
    constexpr double kDamping = 1e-9;
    for (unsigned it = 0;; ++it) {
      theta_ = x;
      costs_->closureError(theta_, e_, J_);
      if (e_.norm() <= getTolerance()) return true;
      if (it >= getMaxIterations()) return false;
      Eigen::Matrix<double, 6, 6> A = J_ * J_.transpose();
      A.diagonal().array() += kDamping;
      x = (theta_ + J_.transpose() * A.ldlt().solve(e_)).cwiseMax(costs_->lower()).cwiseMin(costs_->upper());
    }
  }
  void function(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const override {
    theta_ = x;
    costs_->closureError(theta_, e_, J_);
    out = -e_;
  }
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> out) const override {
    theta_ = x;
    costs_->closureError(theta_, e_, J_);
    out = J_;
  }

 private:
  DualArmCosts* costs_;  // not owned; called from the planning thread only
  mutable Eigen::VectorXd theta_;
  mutable Eigen::Matrix<double, 6, 1> e_;
  mutable Eigen::Matrix<double, 6, Eigen::Dynamic> J_;
};

// ---- the shared solve ----
std::string seconds(double s) {
  std::ostringstream o;
  o << s << " s";
  return o.str();
}

std::vector<Eigen::VectorXd> keyframesOf(const og::PathGeometric& path, bool constrained, int n) {
  std::vector<Eigen::VectorXd> k(path.getStateCount(), Eigen::VectorXd(n));
  for (std::size_t i = 0; i < k.size(); ++i) readState(path.getState(i), constrained, n, k[i]);
  return k;
}

// Bisects each keyframe transition whose straight segment fails the common dense check, the
// midpoint projected onto the closure manifold, so that the straight segments the dense check
// interpolates stay within the closure tolerance. Stops after
// `max_rounds` or when a midpoint cannot be projected or is invalid (checkPath then reports).
void refineStraightSegments(std::vector<Eigen::VectorXd>& keyframes, DualArmCosts& costs,
                            const ob::Constraint& constraint, const PlanningOptions& common, int max_rounds) {
  std::vector<TransitionCost> t;
  for (int round = 0; round < max_rounds; ++round) {
    costs.trajectory(keyframes, common.dense_checks_per_transition, t, common.max_check_step);
    std::vector<Eigen::VectorXd> refined;
    refined.reserve(2 * keyframes.size());
    bool changed = false;
    for (std::size_t i = 0; i + 1 < keyframes.size(); ++i) {
      refined.push_back(keyframes[i]);
      if (t[i].valid()) continue;
      Eigen::VectorXd mid = 0.5 * (keyframes[i] + keyframes[i + 1]);
      if (!constraint.project(mid)) continue;
      mid = mid.cwiseMax(costs.lower()).cwiseMin(costs.upper());
      if (costs.configuration(mid).violations != kViolationNone) continue;
      refined.push_back(mid);
      changed = true;
    }
    refined.push_back(keyframes.back());
    keyframes.swap(refined);
    if (!changed) return;
  }
}

enum class OmplAlgorithm { kRrtConnect, kBiEst };

// The planner, its step set (in joint space, or along the manifold) when the options give one.
ob::PlannerPtr makePlanner(OmplAlgorithm algorithm, const ob::SpaceInformationPtr& si, std::uint_fast32_t seed,
                           double range) {
  if (algorithm == OmplAlgorithm::kBiEst) {
    auto p = std::make_shared<SeededBiEst>(si, seed);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  auto p = std::make_shared<SeededRRTConnect>(si, seed);
  if (range > 0.0) p->setRange(range);
  return p;
}

PlanResult solveWithOmpl(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                         const Termination& termination, bool constrained, OmplAlgorithm algorithm, const char* name) {
  quietOmpl();
  const Stopwatch clock;
  PlanResult result;
  auto finish = [&](PlannerStatus status, std::string reason) {
    result.status = status;
    result.reason = std::string(name) + ": " + reason;
    result.planning_time_s = clock.seconds();
    return result;
  };
  if (auto r = invalidOmplOptions(options); !r.empty()) return finish(PlannerStatus::kInvalidProblem, "options: " + r);
  if (problem.closure != constrained)
    return finish(PlannerStatus::kInvalidProblem,
                  constrained ? "this planner handles closure problems only (problem.closure is false)"
                              : "this planner does not handle the closure constraint (problem.closure is true)");
  std::optional<DualArmCosts> costs_storage;
  if (auto rejected = rejectRequest(problem, common, costs_storage)) {
    result = std::move(*rejected);
    return finish(result.status, result.reason);
  }
  DualArmCosts& costs = *costs_storage;
  const int n = costs.size();

  // Space, validity, motions.
  const ob::StateSpacePtr ambient = jointSpace(costs);
  seedSamplers(ambient, common.seed);
  ob::ConstraintPtr constraint;
  ob::SpaceInformationPtr si;
  if (constrained) {
    constraint = std::make_shared<ClosureConstraint>(costs, options.constraint_tolerance);
    auto space = std::make_shared<ob::ProjectedStateSpace>(ambient, constraint);
    space->setDelta(options.manifold_delta);
    si = std::make_shared<ob::ConstrainedSpaceInformation>(space);  // motions along the manifold
  } else {
    si = std::make_shared<ob::SpaceInformation>(ambient);
    si->setMotionValidator(std::make_shared<DenseMotionValidator>(si.get(), costs, common));
  }
  si->setStateValidityChecker(std::make_shared<CostValidityChecker>(si.get(), costs, constrained));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  // A projected space only connects states on its manifold (within constraint_tolerance). The
  // start is the closure reference (on it); a goal that meets the closure cost term's tolerance
  // may still be off by more, so the planner aims at its projection, and the keyframes end at the
  // goal itself.
  Eigen::VectorXd start_q = problem.start, goal_q = problem.goal;
  if (constrained) {
    for (Eigen::VectorXd* q : {&start_q, &goal_q}) {
      const bool is_start = q == &start_q;
      if (constraint->isSatisfied(*q)) continue;
      if (!constraint->project(*q) || costs.configuration(*q).violations != kViolationNone) {
        return finish(is_start ? PlannerStatus::kInvalidStart : PlannerStatus::kInvalidGoal,
                      std::string(is_start ? "start" : "goal") + " has no valid projection onto the closure manifold");
      }
    }
  }
  ob::State* start = si->allocState();
  ob::State* goal = si->allocState();
  writeState(start_q, constrained, start);
  writeState(goal_q, constrained, goal);
  pdef->setStartAndGoalStates(start, goal);
  si->freeState(start);
  si->freeState(goal);

  const ob::PlannerPtr planner = makePlanner(algorithm, si, streamSeed(common.seed, kStreamPlanner),
                                             constrained ? options.manifold_range : options.range);
  planner->setProblemDefinition(pdef);
  planner->setup();

  auto cancelled = [&] { return termination.cancel != nullptr && termination.cancel->load(); };
  const ob::PlannerTerminationCondition ptc(
      [&] { return cancelled() || clock.seconds() >= termination.time_limit_s; });
  const ob::PlannerStatus status = planner->solve(ptc);
  const double found_after = clock.seconds();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    if (cancelled()) return finish(PlannerStatus::kCancelled, "cancelled after " + seconds(found_after));
    const std::string why = status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION
                                ? "no path found within " + seconds(termination.time_limit_s)
                                : std::string("OMPL says: ") + status.asString();
    return finish(PlannerStatus::kTimeout, why);
  }

  // Simplification: shortcutting and B-spline smoothing, each step keeping every motion valid
  // (through the same validity checker and motion validator that planned it).
  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  const std::size_t raw_states = path.getStateCount();
  const double simplify_until = std::min(termination.time_limit_s, found_after + options.simplify_time_s);
  if (options.simplify_time_s > 0.0 && clock.seconds() < simplify_until) {
    const og::PathGeometric before(path);
    SeededSimplifier simplifier(si, streamSeed(common.seed, kStreamSimplifier));
    const ob::PlannerTerminationCondition simplify_ptc(
        [&] { return cancelled() || clock.seconds() >= simplify_until; });
    if (!simplifier.simplify(path, simplify_ptc, false) || !path.check()) path = before;
  }

  // Keyframes: the path's states. With closure, first interpolated so that consecutive states are
  // close along the manifold (OMPL's valid segment count, manifold_delta / 2 apart in joint
  // space), then bisected where a straight segment still leaves a tolerance: the dense check and
  // the timed trajectory go straight in joint space between keyframes.
  if (constrained) path.interpolate();
  std::vector<Eigen::VectorXd> keyframes = keyframesOf(path, constrained, n);
  // The exact start and goal (the planner aimed at their projections onto the manifold).
  keyframes.front() = problem.start;
  keyframes.back() = problem.goal;
  if (constrained) refineStraightSegments(keyframes, costs, *constraint, common, options.refine_rounds);
  const size_t before_pruning = keyframes.size();
  pruneKeyframes(costs, keyframes, common);

  const PathCheck check = checkPath(costs, keyframes, common);
  std::ostringstream reason;
  reason << "path found after " << found_after << " s (" << raw_states << " states), " << before_pruning
         << " keyframes after simplification" << (constrained ? " and interpolation along the manifold" : "") << ", "
         << keyframes.size() << " after pruning";
  finishPlan(result, problem, costs, common, std::move(keyframes), check, PlannerStatus::kSolved, reason.str());
  return finish(result.status, result.reason);
}

}  // namespace

Settings settingsOf(const OmplOptions& o) {
  return {{"range", o.range},
          {"manifold_range", o.manifold_range},
          {"simplify_time_s", o.simplify_time_s},
          {"constraint_tolerance", o.constraint_tolerance},
          {"manifold_delta", o.manifold_delta},
          {"refine_rounds", o.refine_rounds}};
}

std::string invalidOmplOptions(const OmplOptions& o) {
  std::ostringstream s;
  if (!(o.range >= 0.0) || !std::isfinite(o.range))
    s << "range must be finite and >= 0, got " << o.range;
  else if (!(o.manifold_range >= 0.0) || !std::isfinite(o.manifold_range))
    s << "manifold_range must be finite and >= 0, got " << o.manifold_range;
  else if (!(o.simplify_time_s >= 0.0) || !std::isfinite(o.simplify_time_s))
    s << "simplify_time_s must be finite and >= 0, got " << o.simplify_time_s;
  else if (!(o.constraint_tolerance > 0.0) || !std::isfinite(o.constraint_tolerance))
    s << "constraint_tolerance must be finite and > 0, got " << o.constraint_tolerance;
  else if (!(o.manifold_delta > 0.0) || !std::isfinite(o.manifold_delta))
    s << "manifold_delta must be finite and > 0, got " << o.manifold_delta;
  else if (o.refine_rounds < 0)
    s << "refine_rounds must be >= 0, got " << o.refine_rounds;
  return s.str();
}

PlanResult solveOmplRrtConnect(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                               const Termination& termination) {
  return solveWithOmpl(problem, common, options, termination, false, OmplAlgorithm::kRrtConnect, "ompl_rrtconnect");
}

PlanResult solveOmplBiEst(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                          const Termination& termination) {
  return solveWithOmpl(problem, common, options, termination, false, OmplAlgorithm::kBiEst, "ompl_biest");
}

PlanResult solveOmplProjectedBiEst(const DualArmProblem& problem, const PlanningOptions& common,
                                   const OmplOptions& options, const Termination& termination) {
  return solveWithOmpl(problem, common, options, termination, true, OmplAlgorithm::kBiEst, "ompl_projected_biest");
}

PlanResult solveOmplProjected(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                              const Termination& termination) {
  return solveWithOmpl(problem, common, options, termination, true, OmplAlgorithm::kRrtConnect, "ompl_projected");
}

}  // namespace dualpick::planning
