#include "dualpick/core/kinematics/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

namespace dualpick::kinematics {
namespace {

constexpr double kRotationOrthonormalityTol = 1e-6;  // |R^T R - I| of a target accepted as a rotation
constexpr double kMuInitial = 1.0;
constexpr double kMuMin = 1e-6;
constexpr double kMuMax = 1e8;           // damping multiplier beyond which an attempt is stalled
constexpr double kMuDecrease = 0.3;      // after an accepted step
constexpr double kMuIncrease = 10.0;     // after a rejected step
constexpr int kStallWindow = 25;         // iterations over which the cost must drop ...
constexpr double kStallRatio = 0.999;    // ... below this fraction of its value at the window's start
constexpr double kNullSpaceRegularisation = 1e-9;
constexpr int kActiveSetPasses = 3;  // re-solves of a step after freezing joints at their limits

// One chain root -> tip: every joint on the path (fixed ones too), root first.
struct Chain {
  int tip_link = -1;
  std::vector<int> path;
};

enum class TaskKind { kAbsolute, kRelative };
struct Task {
  TaskKind kind = TaskKind::kAbsolute;
  int chain = -1;      // the moving tip
  int ref_chain = -1;  // kRelative: the tip the target is expressed in
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  // T_root_tip or T_ref_tip
  bool position_only = false;
  int rows() const { return position_only ? 3 : 6; }
};

struct Problem {
  std::vector<Chain> chains;
  std::vector<Task> tasks;
  std::vector<int> active_joints;  // indices into model.joints()
  std::vector<int> column_of_q;    // q_index -> column, -1 when not solved
  int rows = 0;
};

// Per-chain evaluation: tip pose and its 6 x n Jacobian over the active columns.
struct ChainState {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
};

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

void evaluateChain(const RobotModel& model, const Problem& p, const Chain& chain, const Eigen::VectorXd& q,
                   ChainState& out) {
  const int n = static_cast<int>(p.active_joints.size());
  out.J.setZero(6, n);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Axis and origin (root frame) of each active joint on the chain, filled on the way down.
  thread_local std::vector<std::pair<int, std::pair<Eigen::Vector3d, Eigen::Vector3d>>> axes;
  axes.clear();
  const auto& joints = model.joints();
  for (const int j : chain.path) {
    const Joint& joint = joints[j];
    T = T * joint.T_parent_joint;
    if (!joint.movable()) continue;
    const double v = q[joint.q_index];
    const int col = p.column_of_q[joint.q_index];
    if (col >= 0) axes.push_back({col, {T.linear() * joint.axis, T.translation()}});
    if (joint.type == JointType::kPrismatic) {
      T.translation() += T.linear() * (joint.axis * v);
      if (col >= 0) axes.back().second.second = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    } else {
      T.linear() = T.linear() * Eigen::AngleAxisd(v, joint.axis).toRotationMatrix();
    }
  }
  out.T = T;
  for (const auto& [col, ao] : axes) {
    const Eigen::Vector3d& a = ao.first;
    if (std::isnan(ao.second.x())) {  // prismatic
      out.J.block<3, 1>(0, col) += a;
    } else {
      out.J.block<3, 1>(0, col) += a.cross(T.translation() - ao.second);
      out.J.block<3, 1>(3, col) += a;
    }
  }
}

struct Evaluation {
  Eigen::VectorXd e;  // stacked residual (target - current), rows of all tasks
  Eigen::MatrixXd J;  // d(current - target)/dq, so that e(q + dq) ~ e - J dq
  double cost = 0.0;
  double position_error = 0.0, rotation_error = 0.0;
  std::vector<double> task_position, task_rotation;  // per task
};

void evaluate(const RobotModel& model, const Problem& p, const Eigen::VectorXd& q, std::vector<ChainState>& states,
              Evaluation& ev) {
  const int n = static_cast<int>(p.active_joints.size());
  states.resize(p.chains.size());
  for (size_t c = 0; c < p.chains.size(); ++c) evaluateChain(model, p, p.chains[c], q, states[c]);
  ev.e.resize(p.rows);
  ev.J.resize(p.rows, n);
  ev.position_error = ev.rotation_error = 0.0;
  ev.task_position.assign(p.tasks.size(), 0.0);
  ev.task_rotation.assign(p.tasks.size(), 0.0);
  int r = 0;
  int ti = 0;
  for (const Task& t : p.tasks) {
    const ChainState& tip = states[t.chain];
    Eigen::Isometry3d desired = t.target;
    Eigen::Matrix<double, 6, Eigen::Dynamic> Jt = tip.J;
    if (t.kind == TaskKind::kRelative) {
      const ChainState& ref = states[t.ref_chain];
      desired = ref.T * t.target;
      const Eigen::Vector3d rr = desired.translation() - ref.T.translation();
      Eigen::Matrix3d rx;
      rx << 0, -rr.z(), rr.y(), rr.z(), 0, -rr.x(), -rr.y(), rr.x(), 0;
      Jt.topRows<3>() += -ref.J.topRows<3>() + rx * ref.J.bottomRows<3>();
      Jt.bottomRows<3>() -= ref.J.bottomRows<3>();
    }
    const Eigen::Vector3d ep = desired.translation() - tip.T.translation();
    ev.e.segment<3>(r) = ep;
    ev.J.middleRows(r, 3) = Jt.topRows<3>();
    ev.position_error = std::max(ev.position_error, ep.norm());
    ev.task_position[ti] = ep.norm();
    if (!t.position_only) {
      const Eigen::Vector3d er = rotationLog(desired.linear() * tip.T.linear().transpose());
      ev.e.segment<3>(r + 3) = er;
      ev.J.middleRows(r + 3, 3) = Jt.bottomRows<3>();
      ev.rotation_error = std::max(ev.rotation_error, er.norm());
      ev.task_rotation[ti] = er.norm();
    }
    r += t.rows();
    ++ti;
  }
  ev.cost = 0.5 * ev.e.squaredNorm();
}

std::string validateOptions(const IkOptions& o) {
  auto bad = [](const char* field, double v, const char* want) {
    std::ostringstream s;
    s << "IkOptions::" << field << " = " << v << ": " << want;
    return s.str();
  };
  if (!(o.position_tolerance > 0.0) || !std::isfinite(o.position_tolerance))
    return bad("position_tolerance", o.position_tolerance, "must be finite and > 0");
  if (!(o.rotation_tolerance > 0.0) || !std::isfinite(o.rotation_tolerance))
    return bad("rotation_tolerance", o.rotation_tolerance, "must be finite and > 0");
  if (o.max_iterations < 1) return bad("max_iterations", o.max_iterations, "must be >= 1");
  if (o.restarts < 0) return bad("restarts", o.restarts, "must be >= 0");
  if (!(o.damping >= 0.0) || !std::isfinite(o.damping)) return bad("damping", o.damping, "must be finite and >= 0");
  if (!(o.limit_margin >= 0.0) || !std::isfinite(o.limit_margin))
    return bad("limit_margin", o.limit_margin, "must be finite and >= 0");
  if (!(o.posture_weight >= 0.0) || !(o.posture_weight <= 1.0))
    return bad("posture_weight", o.posture_weight, "must be in [0, 1]");
  return {};
}

std::string validatePose(const Eigen::Isometry3d& T, const char* name) {
  if (!T.matrix().allFinite()) return std::string(name) + " is not finite";
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > kRotationOrthonormalityTol ||
      R.determinant() < 0.0)
    return std::string(name) + " has a rotation part that is not a rotation matrix";
  return {};
}

IkResult invalid(std::string reason) {
  IkResult r;
  r.status = IkStatus::kInvalidInput;
  r.reason = std::move(reason);
  return r;
}

// Builds the chain of `tip` or returns a reason.
std::string makeChain(const RobotModel& model, const std::string& tip, Chain& chain) {
  if (!model.hasLink(tip)) return "tip link '" + tip + "' is not a link of robot '" + model.name() + "'";
  chain.tip_link = model.linkIndex(tip);
  chain.path.clear();
  for (int link = chain.tip_link; model.links()[link].parent_joint >= 0;
       link = model.joints()[model.links()[link].parent_joint].parent_link)
    chain.path.push_back(model.links()[link].parent_joint);
  std::reverse(chain.path.begin(), chain.path.end());
  return {};
}

// Resolves joint names to the problem's active set, checking each is on one of the chains.
std::string setJoints(const RobotModel& model, const std::vector<std::string>& names, Problem& p) {
  if (names.empty()) return "joints: the list of joints to solve is empty";
  p.column_of_q.assign(model.dof(), -1);
  p.active_joints.clear();
  for (const std::string& name : names) {
    if (!model.hasJoint(name)) return "joint '" + name + "' is not a joint of robot '" + model.name() + "'";
    const int j = model.jointIndex(name);
    const Joint& joint = model.joints()[j];
    if (!joint.movable()) return "joint '" + name + "' is fixed";
    if (joint.mimic) return "joint '" + name + "' is a mimic joint (not independently solvable)";
    if (joint.type == JointType::kPrismatic && !(joint.upper > joint.lower))
      return "joint '" + name + "' is prismatic without limits";
    bool on_chain = false;
    for (const Chain& c : p.chains) on_chain |= std::find(c.path.begin(), c.path.end(), j) != c.path.end();
    if (!on_chain) return "joint '" + name + "' is not on the chain to the tip link";
    if (p.column_of_q[joint.q_index] >= 0) return "joint '" + name + "' is listed twice";
    p.column_of_q[joint.q_index] = static_cast<int>(p.active_joints.size());
    p.active_joints.push_back(j);
  }
  return {};
}

struct Bounds {
  Eigen::VectorXd lo, hi;  // per active column; continuous: -inf / +inf
};

std::string makeBounds(const RobotModel& model, const Problem& p, double margin, Bounds& b) {
  const int n = static_cast<int>(p.active_joints.size());
  b.lo.resize(n);
  b.hi.resize(n);
  for (int c = 0; c < n; ++c) {
    const Joint& joint = model.joints()[p.active_joints[c]];
    if (joint.type == JointType::kContinuous) {
      b.lo[c] = -std::numeric_limits<double>::infinity();
      b.hi[c] = std::numeric_limits<double>::infinity();
      continue;
    }
    b.lo[c] = joint.lower + margin;
    b.hi[c] = joint.upper - margin;
    if (b.lo[c] > b.hi[c]) {
      std::ostringstream s;
      s << "IkOptions::limit_margin = " << margin << " leaves no range for joint '" << joint.name << "' ["
        << joint.lower << ", " << joint.upper << "]";
      return s.str();
    }
  }
  return {};
}

void clampActive(const Problem& p, const Bounds& b, const RobotModel& model, Eigen::VectorXd& q) {
  for (size_t c = 0; c < p.active_joints.size(); ++c) {
    const Joint& joint = model.joints()[p.active_joints[c]];
    double& v = q[joint.q_index];
    if (joint.type == JointType::kContinuous)
      v = wrapAngle(v);
    else
      v = std::clamp(v, b.lo[static_cast<Eigen::Index>(c)], b.hi[static_cast<Eigen::Index>(c)]);
  }
}

bool converged(const Evaluation& ev, const IkOptions& o) {
  return ev.position_error <= o.position_tolerance && ev.rotation_error <= o.rotation_tolerance;
}

IkResult solve(const RobotModel& model, Problem& p, const Eigen::VectorXd& q_seed, const IkOptions& o) {
  if (std::string why = validateOptions(o); !why.empty()) return invalid(why);
  if (q_seed.size() != model.dof())
    return invalid("q_seed has " + std::to_string(q_seed.size()) + " entries, robot '" + model.name() + "' has " +
                   std::to_string(model.dof()) + " coordinates");
  for (int k = 0; k < model.dof(); ++k)
    if (!std::isfinite(q_seed[k]))
      return invalid("q_seed[" + std::to_string(k) + "] (joint '" + model.joints()[model.movableJoints()[k]].name +
                     "') is not finite");
  Bounds bounds;
  if (std::string why = makeBounds(model, p, o.limit_margin, bounds); !why.empty()) return invalid(why);
  p.rows = 0;
  for (const Task& t : p.tasks) p.rows += t.rows();

  const int n = static_cast<int>(p.active_joints.size());
  std::mt19937 rng(o.seed);
  std::vector<ChainState> states;
  Evaluation ev, trial;
  Eigen::VectorXd q_clamped_seed = q_seed;
  clampActive(p, bounds, model, q_clamped_seed);

  IkResult best;
  best.status = IkStatus::kNoSolution;
  double best_cost = std::numeric_limits<double>::infinity();
  int total_iterations = 0;
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd dq(n), posture(n);
  Eigen::MatrixXd Jw;

  // Columns each task depends on (the joints on its chain or chains).
  std::vector<std::vector<bool>> task_columns(p.tasks.size(), std::vector<bool>(n, false));
  for (size_t t = 0; t < p.tasks.size(); ++t)
    for (const int ch : {p.tasks[t].chain, p.tasks[t].ref_chain}) {
      if (ch < 0) continue;
      for (const int j : p.chains[ch].path)
        if (model.joints()[j].movable() && p.column_of_q[model.joints()[j].q_index] >= 0)
          task_columns[t][p.column_of_q[model.joints()[j].q_index]] = true;
    }
  // A restart re-draws only the columns that serve unmet tasks and no met one (the met tasks
  // keep their joints, e.g. one hand of a two-hand problem); all columns when that set is empty.
  Eigen::VectorXd q_last = q_clamped_seed;
  std::vector<bool> redraw(n, true);

  for (int attempt = 0; attempt <= o.restarts; ++attempt) {
    Eigen::VectorXd q = attempt == 0 ? q_clamped_seed : q_last;
    if (attempt > 0) {
      for (int c = 0; c < n; ++c) {
        if (!redraw[c]) continue;
        const Joint& joint = model.joints()[p.active_joints[c]];
        const double lo = std::isfinite(bounds.lo[c]) ? bounds.lo[c] : -M_PI;
        const double hi = std::isfinite(bounds.hi[c]) ? bounds.hi[c] : M_PI;
        q[joint.q_index] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
    }
    evaluate(model, p, q, states, ev);
    double mu = kMuInitial;
    double window_cost = ev.cost;
    for (int it = 0;; ++it) {
      if (ev.cost < best_cost) {
        best_cost = ev.cost;
        best.q = q;
        best.position_error = ev.position_error;
        best.rotation_error = ev.rotation_error;
      }
      if (converged(ev, o)) {
        best.status = IkStatus::kSolved;
        best.reason.clear();
        best.q = q;
        best.position_error = ev.position_error;
        best.rotation_error = ev.rotation_error;
        best.iterations = total_iterations;
        best.attempts = attempt + 1;
        return best;
      }
      bool stalled = it >= o.max_iterations || mu > kMuMax;
      if (!stalled && it > 0 && it % kStallWindow == 0) {
        stalled = ev.cost > kStallRatio * window_cost;
        window_cost = ev.cost;
      }
      if (stalled) {
        q_last = q;
        std::vector<bool> met_cols(n, false), unmet_cols(n, false);
        for (size_t t = 0; t < p.tasks.size(); ++t) {
          const bool met = ev.task_position[t] <= o.position_tolerance && ev.task_rotation[t] <= o.rotation_tolerance;
          for (int c = 0; c < n; ++c)
            if (task_columns[t][c]) (met ? met_cols : unmet_cols)[c] = true;
        }
        bool any = false;
        for (int c = 0; c < n; ++c) any |= (redraw[c] = unmet_cols[c] && !met_cols[c]);
        if (!any) std::fill(redraw.begin(), redraw.end(), true);
        break;
      }
      ++total_iterations;
      const double lambda = mu * (ev.cost + o.damping);
      // Active set: a joint at a limit whose step points outwards is frozen (its column
      // dropped) and the step re-solved, so the others take the best step without it.
      Jw = ev.J;
      for (int pass = 0; pass < kActiveSetPasses; ++pass) {
        A.noalias() = Jw.transpose() * Jw;
        A.diagonal().array() += lambda;
        dq = A.ldlt().solve(Jw.transpose() * ev.e);
        bool froze = false;
        for (int c = 0; c < n; ++c) {
          const double v = q[model.joints()[p.active_joints[c]].q_index];
          if ((v <= bounds.lo[c] && dq[c] < 0.0) || (v >= bounds.hi[c] && dq[c] > 0.0)) {
            if (Jw.col(c).squaredNorm() > 0.0) froze = true;
            Jw.col(c).setZero();
            dq[c] = 0.0;
          }
        }
        if (!froze) break;
      }
      if (o.posture_weight > 0.0) {
        for (int c = 0; c < n; ++c) {
          const int qi = model.joints()[p.active_joints[c]].q_index;
          posture[c] = q_seed[qi] - q[qi];
        }
        // Null-space projector N = I - J^T (J J^T)^-1 J (regularised).
        Eigen::MatrixXd JJt = ev.J * ev.J.transpose();
        JJt.diagonal().array() += kNullSpaceRegularisation;
        const Eigen::VectorXd y = JJt.ldlt().solve(ev.J * posture);
        dq += o.posture_weight * (posture - ev.J.transpose() * y);
      }
      Eigen::VectorXd q_new = q;
      for (int c = 0; c < n; ++c) q_new[model.joints()[p.active_joints[c]].q_index] += dq[c];
      clampActive(p, bounds, model, q_new);
      evaluate(model, p, q_new, states, trial);
      if (trial.cost < ev.cost) {
        q = std::move(q_new);
        std::swap(ev, trial);
        mu = std::max(mu * kMuDecrease, kMuMin);
      } else {
        mu *= kMuIncrease;
      }
    }
  }
  best.iterations = total_iterations;
  best.attempts = o.restarts + 1;
  std::ostringstream s;
  s << "no configuration within the tolerances (" << o.position_tolerance << " m, " << o.rotation_tolerance
    << " rad) after " << best.attempts << " attempts; best: " << best.position_error << " m, " << best.rotation_error
    << " rad";
  best.reason = s.str();
  return best;
}

std::vector<std::string> chainJointNames(const RobotModel& model, const Chain& chain) {
  std::vector<std::string> names;
  for (const int j : chain.path) {
    const Joint& joint = model.joints()[j];
    if (joint.movable() && !joint.mimic && joint.name != "torso_yaw") names.push_back(joint.name);
  }
  return names;
}

}  // namespace

const char* toString(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved:
      return "solved";
    case IkStatus::kNoSolution:
      return "no solution";
    case IkStatus::kInvalidInput:
      return "invalid input";
  }
  return "?";
}

std::vector<std::string> defaultArmJoints(const RobotModel& model, const std::string& tip_link) {
  Chain chain;
  if (!makeChain(model, tip_link, chain).empty()) return {};
  return chainJointNames(model, chain);
}

IkResult solveArm(const RobotModel& model, const std::string& tip_link, const std::vector<std::string>& joints,
                  const Eigen::Isometry3d& T_root_target, const Eigen::VectorXd& q_seed, const IkOptions& options) {
  Problem p;
  p.chains.resize(1);
  if (std::string why = makeChain(model, tip_link, p.chains[0]); !why.empty()) return invalid(why);
  if (std::string why = validatePose(T_root_target, "T_root_target"); !why.empty()) return invalid(why);
  if (std::string why = setJoints(model, joints, p); !why.empty()) return invalid(why);
  Task t;
  t.chain = 0;
  t.target = T_root_target;
  p.tasks.push_back(t);
  return solve(model, p, q_seed, options);
}

IkResult solveArm(const RobotModel& model, const std::string& tip_link, const Eigen::Isometry3d& T_root_target,
                  const Eigen::VectorXd& q_seed, const IkOptions& options) {
  Chain chain;
  if (std::string why = makeChain(model, tip_link, chain); !why.empty()) return invalid(why);
  return solveArm(model, tip_link, chainJointNames(model, chain), T_root_target, q_seed, options);
}

namespace {
// Both hands' chains (0 = left, 1 = right) and the union of their default joints.
std::string makeBothArms(const RobotModel& model, Problem& p) {
  p.chains.resize(2);
  if (std::string why = makeChain(model, kLeftHandLink, p.chains[0]); !why.empty()) return why;
  if (std::string why = makeChain(model, kRightHandLink, p.chains[1]); !why.empty()) return why;
  std::vector<std::string> names = chainJointNames(model, p.chains[0]);
  for (const std::string& n : chainJointNames(model, p.chains[1]))
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  return setJoints(model, names, p);
}
}  // namespace

IkResult solveBothArms(const RobotModel& model, const Eigen::Isometry3d& T_root_left,
                       const Eigen::Isometry3d& T_root_right, const Eigen::VectorXd& q_seed,
                       const IkOptions& options) {
  if (std::string why = validatePose(T_root_left, "T_root_left"); !why.empty()) return invalid(why);
  if (std::string why = validatePose(T_root_right, "T_root_right"); !why.empty()) return invalid(why);
  Problem p;
  if (std::string why = makeBothArms(model, p); !why.empty()) return invalid(why);
  Task left, right;
  left.chain = 0;
  left.target = T_root_left;
  right.chain = 1;
  right.target = T_root_right;
  p.tasks = {left, right};
  return solve(model, p, q_seed, options);
}

IkResult solveBothArmsRelative(const RobotModel& model, const Eigen::Isometry3d& T_root_left,
                               const Eigen::Isometry3d& T_left_right, const Eigen::VectorXd& q_seed,
                               const IkOptions& options, LeftHandGoal left_goal) {
  if (!T_root_left.translation().allFinite() ||
      (left_goal == LeftHandGoal::kFullPose && !validatePose(T_root_left, "T_root_left").empty()))
    return invalid(T_root_left.matrix().allFinite() ? validatePose(T_root_left, "T_root_left")
                                                    : std::string("T_root_left is not finite"));
  if (std::string why = validatePose(T_left_right, "T_left_right"); !why.empty()) return invalid(why);
  Problem p;
  if (std::string why = makeBothArms(model, p); !why.empty()) return invalid(why);
  Task left, rel;
  left.chain = 0;
  left.target = Eigen::Isometry3d::Identity();
  left.target.translation() = T_root_left.translation();
  if (left_goal == LeftHandGoal::kFullPose) left.target = T_root_left;
  left.position_only = left_goal == LeftHandGoal::kPositionOnly;
  rel.kind = TaskKind::kRelative;
  rel.chain = 1;
  rel.ref_chain = 0;
  rel.target = T_left_right;
  p.tasks = {left, rel};
  return solve(model, p, q_seed, options);
}

}  // namespace dualpick::kinematics
