#include "dualpick/core/planning/problem.h"

#include <cmath>
#include <set>
#include <sstream>

namespace dualpick::planning {

ObstacleDistance::~ObstacleDistance() = default;

namespace {

ProblemCheck fail(ProblemIssue issue, const std::string& reason) { return {issue, reason}; }

std::string outsideLimits(const kinematics::RobotModel& model, const std::vector<std::string>& joints,
                          const Eigen::VectorXd& q) {
  for (size_t i = 0; i < joints.size(); ++i) {
    const auto& joint = model.joints()[model.jointIndex(joints[i])];
    if (joint.type == kinematics::JointType::kContinuous) continue;
    const double v = q[static_cast<Eigen::Index>(i)];
    if (v < joint.lower || v > joint.upper) {
      std::ostringstream s;
      s << "joint '" << joints[i] << "' = " << v << " outside its limits [" << joint.lower << ", " << joint.upper
        << "]";
      return s.str();
    }
  }
  return {};
}

}  // namespace

ProblemCheck validateProblem(const DualArmProblem& p) {
  if (p.model == nullptr) return fail(ProblemIssue::kInvalidProblem, "no robot model");
  const auto& model = *p.model;
  if (p.joints.empty()) return fail(ProblemIssue::kInvalidProblem, "no joints to plan");
  std::set<std::string> seen;
  for (const auto& name : p.joints) {
    if (!model.hasJoint(name)) return fail(ProblemIssue::kInvalidProblem, "unknown joint '" + name + "'");
    const auto& joint = model.joints()[model.jointIndex(name)];
    if (!joint.movable()) return fail(ProblemIssue::kInvalidProblem, "joint '" + name + "' is fixed");
    if (joint.mimic) return fail(ProblemIssue::kInvalidProblem, "joint '" + name + "' is a mimic joint");
    if (joint.velocity <= 0.0)
      return fail(ProblemIssue::kInvalidProblem, "joint '" + name + "' has no positive velocity limit");
    if (!seen.insert(name).second) return fail(ProblemIssue::kInvalidProblem, "joint '" + name + "' listed twice");
  }
  const auto n = static_cast<Eigen::Index>(p.joints.size());
  if (p.start.size() != n)
    return fail(ProblemIssue::kInvalidStart, "start has " + std::to_string(p.start.size()) + " entries, expected " +
                                                 std::to_string(n));
  if (p.goal.size() != n)
    return fail(ProblemIssue::kInvalidGoal, "goal has " + std::to_string(p.goal.size()) + " entries, expected " +
                                                std::to_string(n));
  if (!p.start.allFinite()) return fail(ProblemIssue::kInvalidStart, "start is not finite");
  if (!p.goal.allFinite()) return fail(ProblemIssue::kInvalidGoal, "goal is not finite");
  if (p.fixed_q.size() != 0 && p.fixed_q.size() != model.dof())
    return fail(ProblemIssue::kInvalidProblem, "fixed_q has " + std::to_string(p.fixed_q.size()) +
                                                   " entries, the robot has " + std::to_string(model.dof()));
  if (p.fixed_q.size() != 0 && !p.fixed_q.allFinite())
    return fail(ProblemIssue::kInvalidProblem, "fixed_q is not finite");
  for (const auto* link : {&p.left_hand, &p.right_hand})
    if (!model.hasLink(*link)) return fail(ProblemIssue::kInvalidProblem, "unknown end-effector link '" + *link + "'");
  for (const auto& c : p.orientation) {
    if (!model.hasLink(c.link))
      return fail(ProblemIssue::kInvalidProblem, "orientation constraint on unknown link '" + c.link + "'");
    if (!(c.axis_link.norm() > 0.0) || !(c.direction_root.norm() > 0.0) || !(c.max_angle > 0.0))
      return fail(ProblemIssue::kInvalidProblem,
                  "orientation constraint on '" + c.link + "' needs non-zero axes and max_angle > 0");
  }
  if (auto r = outsideLimits(model, p.joints, p.start); !r.empty())
    return fail(ProblemIssue::kInvalidStart, "start: " + r);
  if (auto r = outsideLimits(model, p.joints, p.goal); !r.empty()) return fail(ProblemIssue::kInvalidGoal, "goal: " + r);
  for (std::size_t i = 0; i < p.initial_path.size(); ++i)
    if (p.initial_path[i].size() != n || !p.initial_path[i].allFinite())
      return fail(ProblemIssue::kInvalidProblem, "initial_path[" + std::to_string(i) + "] has " +
                                                     std::to_string(p.initial_path[i].size()) +
                                                     " entries or non-finite ones, expected " + std::to_string(n) + " finite");
  return {};
}

}  // namespace dualpick::planning
