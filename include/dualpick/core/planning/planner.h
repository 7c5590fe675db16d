// What every dual-arm planner shares, kept apart from the algorithms (as OMPL's
// ProblemDefinition / Planner::solve(PlannerTerminationCondition) / PlannerStatus): the
// termination condition, the status and result returned by value, and the common options that
// judge validity (the STOMP-New cost terms at densely interpolated configurations, costs.h) and
// time the result. Every planner's answer goes through checkPlan, so "valid" means the same for
// STOMP-New, STOMP and the OMPL peers.
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dualpick/core/planning/costs.h"
#include "dualpick/core/planning/problem.h"
#include "dualpick/core/planning/time_parametrisation.h"
#include "dualpick/robot/joint_trajectory.h"

namespace dualpick::planning {

struct PlanningOptions {
  CostOptions costs;
  unsigned seed = 1;
  // Validity: configurations checked strictly between consecutive waypoints (at least), and
  // more on long segments so that no joint moves more than max_check_step between two checks.
  int dense_checks_per_transition = 8;
  double max_check_step = 0.05;  // rad (<= 0: off)
  // Time parametrisation of the result (PlanResult::trajectory, time_parametrisation.h).
  Timing timing = Timing::kContinuous;
  double velocity_scale = 0.5;      // of each joint's URDF velocity limit
  double acceleration_limit = 3.0;  // rad/s^2, every planned joint (the URDF gives none)
  double min_segment_time = 0.1;    // s, between two keyframes
};
// Empty when fine, else the offending field and value.
std::string invalidPlanningOptions(const PlanningOptions& o);

// An options struct's numeric fields by name, for the records of a run (bench trajopt's JSON).
using Settings = std::vector<std::pair<std::string, double>>;
Settings settingsOf(const PlanningOptions& o);

enum class PlannerStatus { kSolved, kTimeout, kIterationLimit, kInvalidStart, kInvalidGoal, kInvalidProblem, kCancelled };
const char* toString(PlannerStatus status);

// When to stop besides success: whichever comes first. `cancel` (not owned) may be set from
// another thread. Planners without iterations (sampling-based) ignore max_iterations.
struct Termination {
  double time_limit_s = 10.0;
  int max_iterations = 1000;
  const std::atomic<bool>* cancel = nullptr;
};

struct PlanResult {
  PlannerStatus status = PlannerStatus::kInvalidProblem;
  std::string reason;
  bool valid() const { return status == PlannerStatus::kSolved; }
  std::vector<Eigen::VectorXd> keyframes;  // waypoints over problem.joints, start and goal included
  // The keyframes timed within velocity_scale * each joint's velocity limit and
  // acceleration_limit. Continuous timing of a valid path: checked as densely as the path itself
  // (timeCheckedPath), at rest only at the keyframes where passing through would fail the check.
  // Otherwise (rest to rest, or an invalid path) timePlan's. Empty unless there are keyframes.
  robot::JointTrajectory trajectory;
  int trajectory_stops = 0;  // interior keyframes the trajectory rests at
  double cost = 0.0;  // Eq. 1 summed over transitions
  int iterations = 0;
  double planning_time_s = 0.0;
  // Densely measured (every checked configuration of the timed trajectory when it was checked,
  // else of the keyframes' straight segments): the paper's t_dev / o_dev maxima, and the largest
  // geodesic angle between the relative hand orientations. Zero without closure.
  double max_closure_translation = 0.0, max_closure_rotation = 0.0, max_closure_angle = 0.0;
};

// The common front of every planner: options, problem structure, then start and goal against
// the cost terms. Returns the rejection (status and reason), or nothing when the request is fine
// and `costs` then holds the problem's cost terms.
std::optional<PlanResult> rejectRequest(const DualArmProblem& problem, const PlanningOptions& options,
                                        std::optional<DualArmCosts>& costs);

// Dense check of a waypoint path with the cost terms.
struct PathCheck {
  std::vector<TransitionCost> transitions;
  double cost = 0.0;
  bool valid = false;
  unsigned violations = kViolationNone;  // union over transitions
};
PathCheck checkPath(DualArmCosts& costs, const std::vector<Eigen::VectorXd>& keyframes, const PlanningOptions& options);

// Drops keyframes while every straight segment that replaces dropped ones stays valid by the
// dense check (greedy: from each kept keyframe, on while the segment to the next one is valid).
// A rest-to-rest timing stops at every keyframe, so fewer keyframes give faster trajectories;
// segments that were invalid before stay as they were.
// N >= 2 keyframes from start to goal through problem.initial_path, evenly spaced by length in
// joint space: the straight line when the problem has no initial path.
std::vector<Eigen::VectorXd> initialKeyframes(const DualArmProblem& problem, int N);

void pruneKeyframes(DualArmCosts& costs, std::vector<Eigen::VectorXd>& keyframes, const PlanningOptions& options);

// Shortens a path in up to `passes` sweeps, each dropping the keyframes whose neighbours are
// joined by a valid segment, then moving each remaining interior keyframe halfway towards its
// neighbours' midpoint (then onto the closure manifold with projection_iterations Gauss-Newton
// steps when closure_projection). A change is kept only when the segments it makes are valid by
// the dense check and no nearer the obstacles (obstacle term) than those it replaces; invalid
// segments stay as they were. Deterministic.
void smoothKeyframes(DualArmCosts& costs, std::vector<Eigen::VectorXd>& keyframes, const PlanningOptions& options,
                     int passes, bool closure_projection, int projection_iterations);

// Fills result from `keyframes` and their check (cost, closure maxima, timed trajectory) and sets
// status and reason; a path that fails the check is never reported as kSolved (the status
// becomes `failure_status` and the reason names the violated terms).
void finishPlan(PlanResult& result, const DualArmProblem& problem, DualArmCosts& costs, const PlanningOptions& options,
                std::vector<Eigen::VectorXd> keyframes, const PathCheck& check, PlannerStatus status, std::string reason,
                PlannerStatus failure_status = PlannerStatus::kTimeout);

// The keyframes timed along their straight segments, whatever lies between them unchecked: a
// rest-to-rest cubic per segment (Timing::kRestToRest), or the continuous timing at rest at every
// keyframe (kContinuous: the same path, without slowing down inside a segment).
// velocity_limits: the joints' own; options.velocity_scale scales them.
robot::JointTrajectory timePlan(const std::vector<std::string>& joints, const std::vector<Eigen::VectorXd>& keyframes,
                                const Eigen::VectorXd& velocity_limits, const PlanningOptions& options);

// The continuous timing of a path that passed the dense check, through as many keyframes as it
// can without stopping: the spline is sampled as densely as the path was checked and checked
// with the same cost terms; at a keyframe next to a piece that fails, the arms stop (the spline
// then keeps to the checked segments there), until it passes. When it does not pass even at rest at
// every keyframe (its samples fall elsewhere on the same segments), the rest-to-rest timing.
struct TimedPath {
  robot::JointTrajectory trajectory;
  PathCheck check;              // of the trajectory's samples; the path's own for rest to rest
  int stops = 0;                // interior keyframes the trajectory rests at
  bool rest_to_rest = false;    // fell back to timePlan's rest-to-rest timing
};
TimedPath timeCheckedPath(DualArmCosts& costs, const std::vector<std::string>& joints,
                          const std::vector<Eigen::VectorXd>& keyframes, const PathCheck& path_check,
                          const PlanningOptions& options);

// Wall-clock since construction.
class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

 private:
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace dualpick::planning
