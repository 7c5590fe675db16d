#include "dualpick/core/planning/costs.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "dualpick/core/geometry/transforms.h"
#include "dualpick/core/kinematics/forward_kinematics.h"

namespace dualpick::planning {

// ---------------------------------------------------------------- single terms

double obstacleTermCost(double d, double d_safe, double penalty) {
  if (std::isnan(d)) return 2.0 * penalty;
  if (d < 0.0) return penalty + penalty * (-d);
  if (d >= d_safe) return 0.0;
  return (d_safe - d) / d_safe;
}

double jointLimitTermCost(double q, double lower, double upper, double margin, double penalty) {
  if (q < lower) return penalty + penalty * (lower - q);
  if (q > upper) return penalty + penalty * (q - upper);
  const double s = std::min(q - lower, upper - q);
  if (s >= margin) return 0.0;
  return (margin - s) / margin;
}

double orientationTermCost(double angle, double max_angle, double penalty) {
  if (angle > max_angle) return penalty + penalty * angle;
  return angle / max_angle;
}

double durationTermCost(double transition_time, double reference_time) {
  return transition_time / (transition_time + reference_time);
}

double torqueTermCost(double ratio, double penalty) {
  if (ratio > 1.0) return penalty + penalty * (ratio - 1.0);
  return ratio;
}

double closureTranslationCost(double t_dev, double t_max, double c_ct) {
  if (t_dev >= t_max) return c_ct + c_ct * t_dev;
  return t_dev / t_max;
}

double closureOrientationCost(double o_dev, double o_max, double c_co) {
  if (o_dev >= o_max) return c_co + c_co * o_dev;
  return o_dev / o_max;
}

double closureTransitionCost(const std::vector<double>& q_ct, const std::vector<double>& q_co) {
  const double ct = q_ct.empty() ? 0.0 : *std::max_element(q_ct.begin(), q_ct.end());
  const double co = q_co.empty() ? 0.0 : *std::max_element(q_co.begin(), q_co.end());
  return 0.5 * ct + 0.5 * co;
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

RelativePose relativePose(const Eigen::Isometry3d& T_root_ee1, const Eigen::Isometry3d& T_root_ee2) {
  RelativePose r;
  r.T_ee1_ee2 = T_root_ee1.inverse() * T_root_ee2;
  r.t = r.T_ee1_ee2.translation();
  r.rpy = rpyFromRotation(r.T_ee1_ee2.linear());
  return r;
}

ClosureDeviation closureDeviation(const RelativePose& desired, const RelativePose& actual) {
  ClosureDeviation d;
  d.t_dev = (desired.t - actual.t).cwiseAbs().maxCoeff();
  for (int k = 0; k < 3; ++k) {
    const double diff = std::remainder(desired.rpy[k] - actual.rpy[k], 2.0 * M_PI);
    d.o_dev = std::max(d.o_dev, std::abs(diff));
  }
  d.angle = geometry::rotationDistance(desired.T_ee1_ee2.linear(), actual.T_ee1_ee2.linear());
  return d;
}

std::string describeViolations(unsigned mask) {
  static const std::pair<unsigned, const char*> names[] = {
      {kViolationObstacle, "obstacle (penetration)"},
      {kViolationJointLimits, "joint limits"},
      {kViolationOrientation, "end-effector orientation constraint"},
      {kViolationTorque, "joint torque limits"},
      {kViolationClosureTranslation, "closure translation (t_dev >= t_max)"},
      {kViolationClosureOrientation, "closure orientation (o_dev >= o_max)"},
  };
  std::string out;
  for (const auto& [bit, name] : names)
    if (mask & bit) out += (out.empty() ? "" : ", ") + std::string(name);
  return out.empty() ? "none" : out;
}

// ---------------------------------------------------------------- DualArmCosts

namespace {

Eigen::Isometry3d jointMotion(const kinematics::Joint& joint, double q) {
  Eigen::Isometry3d T = joint.T_parent_joint;
  switch (joint.type) {
    case kinematics::JointType::kFixed:
      break;
    case kinematics::JointType::kRevolute:
    case kinematics::JointType::kContinuous:
      T.linear() = joint.T_parent_joint.linear() * Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
      break;
    case kinematics::JointType::kPrismatic:
      T.translation() += joint.T_parent_joint.linear() * (joint.axis * q);
      break;
  }
  return T;
}

}  // namespace

DualArmCosts::DualArmCosts(const DualArmProblem& problem, const CostOptions& options)
    : problem_(&problem), options_(options) {
  const auto check = validateProblem(problem);
  if (!check.ok()) throw std::invalid_argument("DualArmCosts: " + check.reason);
  if (!(options.d_safe > 0.0) || !(options.joint_limit_margin > 0.0) || !(options.closure_t_max > 0.0) ||
      !(options.closure_o_max > 0.0) || !(options.penalty > 1.0) || !(options.closure_c_ct > 1.0) ||
      !(options.closure_c_co > 1.0))
    throw std::invalid_argument("DualArmCosts: d_safe, margins, t_max, o_max must be > 0 and every C > 1");
  const auto& model = *problem.model;
  const auto& joints = model.joints();
  const auto& links = model.links();
  const int n = static_cast<int>(problem.joints.size());
  lower_.resize(n);
  upper_.resize(n);
  velocity_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int j = model.jointIndex(problem.joints[i]);
    joint_index_.push_back(j);
    q_index_.push_back(joints[j].q_index);
    effort_.push_back(joints[j].effort);
    continuous_.push_back(joints[j].type == kinematics::JointType::kContinuous);
    lower_[i] = continuous_.back() ? -1e9 : joints[j].lower;
    upper_[i] = continuous_.back() ? 1e9 : joints[j].upper;
    velocity_[i] = joints[j].velocity;
  }
  q_full_ = problem.fixed_q.size() ? problem.fixed_q : model.zeroConfiguration();
  model.applyMimic(q_full_);

  // Chain links: ancestors of the hands, of the orientation-constrained links and of every
  // planned joint's child link.
  std::vector<bool> on_chain(links.size(), false);
  auto mark = [&](int link) {
    for (int l = link; l >= 0 && !on_chain[l]; l = links[l].parent_joint < 0 ? -1 : joints[links[l].parent_joint].parent_link)
      on_chain[l] = true;
  };
  ee1_ = model.linkIndex(problem.left_hand);
  ee2_ = model.linkIndex(problem.right_hand);
  mark(ee1_);
  mark(ee2_);
  for (const auto& c : problem.orientation) {
    orientation_links_.push_back(model.linkIndex(c.link));
    mark(orientation_links_.back());
  }
  for (int j : joint_index_) mark(joints[j].child_link);
  for (size_t j = 0; j < joints.size(); ++j)
    if (on_chain[joints[j].child_link]) chain_joints_.push_back(static_cast<int>(j));

  // Lump every off-chain link's mass onto its nearest chain ancestor (rigid w.r.t. it: no
  // planned joint lies off the chains).
  Eigen::VectorXd q0 = q_full_;
  for (int i = 0; i < n; ++i) q0[q_index_[i]] = problem.start[i];
  const auto T0 = kinematics::linkPoses(model, q0);
  lump_mass_.assign(links.size(), 0.0);
  lump_moment_.assign(links.size(), Eigen::Vector3d::Zero());
  for (size_t l = 0; l < links.size(); ++l) {
    if (!links[l].inertial || links[l].inertial->mass <= 0.0) continue;
    int a = static_cast<int>(l);
    while (!on_chain[a]) a = joints[links[a].parent_joint].parent_link;
    const double m = links[l].inertial->mass;
    const Eigen::Vector3d com_root = T0[l] * links[l].inertial->com_link;
    lump_mass_[a] += m;
    lump_moment_[a] += m * (T0[a].inverse() * com_root);
  }
  // Per planned joint, the chain links in its subtree (pre-order: a contiguous range).
  for (int j : joint_index_) {
    std::vector<int> sub;
    std::set<int> inside{joints[j].child_link};
    sub.push_back(joints[j].child_link);
    for (int cj : chain_joints_)
      if (inside.count(joints[cj].parent_link)) {
        inside.insert(joints[cj].child_link);
        sub.push_back(joints[cj].child_link);
      }
    subtree_links_.push_back(sub);
  }
  const auto chain1 = model.movableChainTo(problem.left_hand), chain2 = model.movableChainTo(problem.right_hand);
  for (int j : joint_index_) {
    moves_ee1_.push_back(std::find(chain1.begin(), chain1.end(), j) != chain1.end());
    moves_ee2_.push_back(std::find(chain2.begin(), chain2.end(), j) != chain2.end());
  }
  T_.assign(links.size(), Eigen::Isometry3d::Identity());
  const Eigen::ArrayXd straight = (problem.goal - problem.start).array().abs() / velocity_.array();
  reference_time_ = std::max(options.min_reference_duration, straight.maxCoeff());
  closure_reference_ = handRelativePose(problem.start);
}

void DualArmCosts::chainPoses(const Eigen::VectorXd& theta) {
  for (int i = 0; i < size(); ++i) q_full_[q_index_[i]] = theta[i];
  if (problem_->obstacles != nullptr) {
    kinematics::linkPoses(*problem_->model, q_full_, T_);
    return;
  }
  const auto& joints = problem_->model->joints();
  for (int j : chain_joints_) {
    const auto& joint = joints[j];
    T_[joint.child_link] = T_[joint.parent_link] * jointMotion(joint, joint.q_index >= 0 ? q_full_[joint.q_index] : 0.0);
  }
}

RelativePose DualArmCosts::handRelativePose(const Eigen::VectorXd& theta) {
  chainPoses(theta);
  return relativePose(T_[ee1_], T_[ee2_]);
}

Eigen::VectorXd DualArmCosts::plannedGravityTorques(const Eigen::VectorXd& theta) {
  chainPoses(theta);
  const auto& joints = problem_->model->joints();
  const Eigen::Vector3d& g = options_.gravity_root;
  Eigen::VectorXd tau(size());
  for (int i = 0; i < size(); ++i) {
    const auto& joint = joints[joint_index_[i]];
    const Eigen::Isometry3d& Tc = T_[joint.child_link];
    double M = 0.0;
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (int l : subtree_links_[i]) {
      M += lump_mass_[l];
      F += T_[l].linear() * lump_moment_[l] + lump_mass_[l] * T_[l].translation();
    }
    const Eigen::Vector3d a = Tc.linear() * joint.axis;
    if (joint.type == kinematics::JointType::kPrismatic)
      tau[i] = -M * a.dot(g);
    else
      tau[i] = -a.dot((F - M * Tc.translation()).cross(g));
  }
  return tau;
}

ConfigurationCost DualArmCosts::configuration(const Eigen::VectorXd& theta) {
  ConfigurationCost c;
  const double C = options_.penalty;
  for (int i = 0; i < size(); ++i)
    if (!continuous_[i])
      c.joint_limits =
          std::max(c.joint_limits, jointLimitTermCost(theta[i], lower_[i], upper_[i], options_.joint_limit_margin, C));
  // Torques (also fills the chain poses).
  if (options_.weights.torque > 0.0) {
    const Eigen::VectorXd tau = plannedGravityTorques(theta);
    for (int i = 0; i < size(); ++i)
      if (effort_[i] > 0.0) c.torque = std::max(c.torque, torqueTermCost(std::abs(tau[i]) / effort_[i], C));
  } else {
    chainPoses(theta);
  }
  for (size_t k = 0; k < orientation_links_.size(); ++k) {
    const auto& oc = problem_->orientation[k];
    const Eigen::Vector3d axis = T_[orientation_links_[k]].linear() * oc.axis_link.normalized();
    const double angle = std::acos(std::clamp(axis.dot(oc.direction_root.normalized()), -1.0, 1.0));
    c.orientation = std::max(c.orientation, orientationTermCost(angle, oc.max_angle, C));
  }
  if (problem_->closure) {
    c.deviation = closureDeviation(closure_reference_, relativePose(T_[ee1_], T_[ee2_]));
    c.closure_translation = closureTranslationCost(c.deviation.t_dev, options_.closure_t_max, options_.closure_c_ct);
    c.closure_orientation = closureOrientationCost(c.deviation.o_dev, options_.closure_o_max, options_.closure_c_co);
  }
  if (problem_->obstacles != nullptr) {
    c.obstacle = obstacleTermCost(problem_->obstacles->minDistance(T_), options_.d_safe, C);
  }
  if (c.obstacle > 1.0) c.violations |= kViolationObstacle;
  if (c.joint_limits > 1.0) c.violations |= kViolationJointLimits;
  if (c.orientation > 1.0) c.violations |= kViolationOrientation;
  if (c.torque > 1.0) c.violations |= kViolationTorque;
  if (c.closure_translation > 1.0) c.violations |= kViolationClosureTranslation;
  if (c.closure_orientation > 1.0) c.violations |= kViolationClosureOrientation;
  return c;
}

namespace {

void accumulate(TransitionCost& t, const ConfigurationCost& c, double& ct, double& co) {
  t.obstacle = std::max(t.obstacle, c.obstacle);
  t.joint_limits = std::max(t.joint_limits, c.joint_limits);
  t.orientation = std::max(t.orientation, c.orientation);
  t.torque = std::max(t.torque, c.torque);
  ct = std::max(ct, c.closure_translation);
  co = std::max(co, c.closure_orientation);
  t.max_t_dev = std::max(t.max_t_dev, c.deviation.t_dev);
  t.max_o_dev = std::max(t.max_o_dev, c.deviation.o_dev);
  t.max_angle = std::max(t.max_angle, c.deviation.angle);
  t.violations |= c.violations;
}

}  // namespace

TransitionCost DualArmCosts::transition(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int dense) {
  std::vector<Eigen::VectorXd> two{a, b};
  std::vector<TransitionCost> out;
  trajectory(two, dense, out, 0.0);
  return out.front();
}

double DualArmCosts::trajectory(const std::vector<Eigen::VectorXd>& keyframes, int dense,
                                std::vector<TransitionCost>& out, double max_step) {
  const size_t N = keyframes.size();
  out.assign(N > 0 ? N - 1 : 0, TransitionCost{});
  scratch_configs_.resize(N);
  for (size_t i = 0; i < N; ++i) scratch_configs_[i] = configuration(keyframes[i]);
  const CostWeights& w = options_.weights;
  double total = 0.0;
  for (size_t i = 0; i + 1 < N; ++i) {
    TransitionCost& t = out[i];
    double ct = 0.0, co = 0.0;
    accumulate(t, scratch_configs_[i], ct, co);
    accumulate(t, scratch_configs_[i + 1], ct, co);
    int checks = dense;
    if (max_step > 0.0)
      checks = std::max(checks, static_cast<int>(std::ceil((keyframes[i + 1] - keyframes[i]).cwiseAbs().maxCoeff() / max_step)) - 1);
    for (int k = 1; k <= checks; ++k) {
      const double s = static_cast<double>(k) / (checks + 1);
      theta_scratch_ = keyframes[i] + s * (keyframes[i + 1] - keyframes[i]);
      accumulate(t, configuration(theta_scratch_), ct, co);
    }
    t.closure = problem_->closure ? 0.5 * ct + 0.5 * co : 0.0;  // Eq. 2
    const double T = ((keyframes[i + 1] - keyframes[i]).array().abs() / velocity_.array()).maxCoeff();
    t.duration = durationTermCost(T, reference_time_);
    t.total = w.obstacle * t.obstacle + w.joint_limits * t.joint_limits + w.orientation * t.orientation +
              w.duration * t.duration + w.torque * t.torque + w.closure * t.closure;  // Eq. 1
    total += t.total;
  }
  return total;
}

void DualArmCosts::closureError(const Eigen::VectorXd& theta, Eigen::Matrix<double, 6, 1>& e,
                                Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
  chainPoses(theta);
  const Eigen::Isometry3d& T1 = T_[ee1_];
  const Eigen::Isometry3d& T2 = T_[ee2_];
  const Eigen::Isometry3d T2_desired = T1 * closure_reference_.T_ee1_ee2;
  e.head<3>() = T2_desired.translation() - T2.translation();
  const Eigen::AngleAxisd aa(T2_desired.linear() * T2.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  const Eigen::Vector3d r = T2_desired.translation() - T1.translation();
  const auto& joints = problem_->model->joints();
  J.setZero(6, size());
  for (int i = 0; i < size(); ++i) {
    const auto& joint = joints[joint_index_[i]];
    const Eigen::Isometry3d& Tc = T_[joint.child_link];
    const Eigen::Vector3d a = Tc.linear() * joint.axis;
    const bool prismatic = joint.type == kinematics::JointType::kPrismatic;
    const Eigen::Vector3d w = prismatic ? Eigen::Vector3d::Zero() : a;
    if (moves_ee2_[i]) {
      J.col(i).head<3>() += prismatic ? a : Eigen::Vector3d(a.cross(T2.translation() - Tc.translation()));
      J.col(i).tail<3>() += w;
    }
    if (moves_ee1_[i]) {
      const Eigen::Vector3d v1 = prismatic ? a : Eigen::Vector3d(a.cross(T1.translation() - Tc.translation()));
      J.col(i).head<3>() -= v1 - r.cross(w);
      J.col(i).tail<3>() -= w;
    }
  }
}

double DualArmCosts::projectClosure(Eigen::VectorXd& theta, int max_iterations, double tolerance) {
  Eigen::Matrix<double, 6, 1> e;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, size());
  constexpr double kDamping = 1e-6;
  for (int it = 0; it < max_iterations; ++it) {
    closureError(theta, e, J);
    if (e.norm() < tolerance) return e.norm();
    Eigen::Matrix<double, 6, 6> A = J * J.transpose();
    A.diagonal().array() += kDamping;
    theta += J.transpose() * A.ldlt().solve(e);
    theta = theta.cwiseMax(lower_).cwiseMin(upper_);
  }
  closureError(theta, e, J);
  return e.norm();
}

void DualArmCosts::closureNullSpace(const Eigen::VectorXd& theta, Eigen::MatrixXd& N) {
  Eigen::Matrix<double, 6, 1> e;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, size());
  closureError(theta, e, J);
  Eigen::Matrix<double, 6, 6> A = J * J.transpose();
  A.diagonal().array() += 1e-9;
  N = Eigen::MatrixXd::Identity(size(), size()) - J.transpose() * A.ldlt().solve(J);
}

}  // namespace dualpick::planning
