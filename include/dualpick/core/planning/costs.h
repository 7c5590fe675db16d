// STOMP-New cost terms (Pavlichenko et al., Humanoids 2018, Eq. 1-4) and their evaluation on a
// DualArmProblem. The term functions are pure and thread-safe; a DualArmCosts keeps scratch
// buffers (poses, distances) and is NOT thread-safe: one per thread. It only points at the
// problem's model and obstacle source (not owned).
//
// Every term is in [0, 1] when its constraint holds and >= C >> 1 when it is violated (Eq. 3/4
// pattern: C + C * excess, excess in the term's SI unit). A configuration / transition is valid
// when no term exceeds 1.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "dualpick/core/planning/problem.h"

namespace dualpick::planning {

struct CostWeights {
  double obstacle = 1.0, joint_limits = 1.0, orientation = 1.0, duration = 1.0, torque = 1.0, closure = 1.0;
};

struct CostOptions {
  CostWeights weights;
  // q_o: distances below d_safe cost (d_safe - d) / d_safe; penetration (d < 0) C + C |d|.
  double d_safe = 0.05;  // m
  // q_l: within `joint_limit_margin` of a limit costs (margin - s) / margin (s: distance to the
  // nearer limit); beyond the limit C + C * excess.
  double joint_limit_margin = 0.1;  // rad (m for prismatic joints)
  // C of q_o, q_l, q_c and q_t.
  double penalty = 1000.0;
  // q_cc (Eq. 2-4). The paper names t_max, o_max, C_ct, C_co but gives no values; ours:
  // 5 mm / 0.01 rad (tight enough for a rigid object held in two hands), C = 1000 (>> 1).
  double closure_t_max = 0.005;  // m, largest |x|, |y| or |z| deviation of the relative translation
  double closure_o_max = 0.01;   // rad, largest roll, pitch or yaw deviation of the relative orientation
  double closure_c_ct = 1000.0;
  double closure_c_co = 1000.0;
  // q_d normalisation: the straight start->goal motion's time at the velocity limits, at least this.
  double min_reference_duration = 0.1;  // s
  Eigen::Vector3d gravity_root = Eigen::Vector3d(0.0, 0.0, -9.81);
};

// ---- single terms (hand-checkable) ----
// q_o for one signed distance d [m].
double obstacleTermCost(double d, double d_safe, double penalty);
// q_l for one joint value.
double jointLimitTermCost(double q, double lower, double upper, double margin, double penalty);
// q_c for one constrained axis `angle` [rad] away from its desired direction.
double orientationTermCost(double angle, double max_angle, double penalty);
// q_d for a transition needing `transition_time` [s] at the velocity limits: T / (T + T_ref), in
// [0, 1) always (duration is a soft objective, never a violation).
double durationTermCost(double transition_time, double reference_time);
// q_t for |tau| / effort limit = `ratio`: ratio when <= 1, C + C (ratio - 1) above.
double torqueTermCost(double ratio, double penalty);
// Eq. 3: q_ct = C_ct + C_ct t_dev if t_dev >= t_max, else t_dev / t_max.
double closureTranslationCost(double t_dev, double t_max, double c_ct);
// Eq. 4: q_co = C_co + C_co o_dev if o_dev >= o_max, else o_dev / o_max.
double closureOrientationCost(double o_dev, double o_max, double c_co);
// Eq. 2: 1/2 max_j q_ct(theta_j) + 1/2 max_j q_co(theta_j) over the configurations of a transition.
double closureTransitionCost(const std::vector<double>& q_ct, const std::vector<double>& q_co);

// Relative pose of the hands as the paper measures it: t = translation of ee_2 in ee_1's frame,
// o = its roll, pitch, yaw (URDF convention R = Rz(y) Ry(p) Rx(r)).
struct RelativePose {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_ee1_ee2 = Eigen::Isometry3d::Identity();
};
RelativePose relativePose(const Eigen::Isometry3d& T_root_ee1, const Eigen::Isometry3d& T_root_ee2);
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R);
struct ClosureDeviation {
  double t_dev = 0.0;  // m, max over x, y, z of |t_desired - t_j|
  double o_dev = 0.0;  // rad, max over r, p, y of |o_desired - o_j| (each difference wrapped to [-pi, pi])
  double angle = 0.0;  // rad, geodesic angle between the relative orientations (for reports)
};
ClosureDeviation closureDeviation(const RelativePose& desired, const RelativePose& actual);

// Bit flags of violated terms.
enum Violation : unsigned {
  kViolationNone = 0,
  kViolationObstacle = 1u << 0,
  kViolationJointLimits = 1u << 1,
  kViolationOrientation = 1u << 2,
  kViolationTorque = 1u << 3,
  kViolationClosureTranslation = 1u << 4,
  kViolationClosureOrientation = 1u << 5,
};
std::string describeViolations(unsigned mask);

// Terms of one configuration (all but duration).
struct ConfigurationCost {
  double obstacle = 0.0, joint_limits = 0.0, orientation = 0.0, torque = 0.0;
  double closure_translation = 0.0, closure_orientation = 0.0;  // q_ct, q_co
  ClosureDeviation deviation;
  unsigned violations = kViolationNone;
};

// Terms of one transition theta_i -> theta_{i+1}: each the max over its configurations (Eq. 2
// style), duration from the endpoints; total = weighted sum (Eq. 1).
struct TransitionCost {
  double obstacle = 0.0, joint_limits = 0.0, orientation = 0.0, duration = 0.0, torque = 0.0, closure = 0.0;
  double max_t_dev = 0.0, max_o_dev = 0.0, max_angle = 0.0;
  double total = 0.0;
  unsigned violations = kViolationNone;
  bool valid() const { return violations == kViolationNone; }
};

class DualArmCosts {
 public:
  // Expects validateProblem(problem).ok(); throws std::invalid_argument otherwise. The closure
  // reference (t_desired, o_desired) is the relative hand pose at problem.start (theta_0).
  DualArmCosts(const DualArmProblem& problem, const CostOptions& options = {});

  int size() const { return static_cast<int>(q_index_.size()); }
  const CostOptions& options() const { return options_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& velocityLimits() const { return velocity_; }
  const RelativePose& closureReference() const { return closure_reference_; }
  double referenceDuration() const { return reference_time_; }

  ConfigurationCost configuration(const Eigen::VectorXd& theta);
  // `dense`: configurations evaluated strictly between the two keyframes (linear interpolation).
  TransitionCost transition(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int dense);
  // All N-1 transitions of `keyframes` (each keyframe evaluated once); returns the total cost.
  // With max_step > 0 a transition gets at least ceil(max |dq| / max_step) - 1 dense checks, so
  // no joint moves more than max_step between two checked configurations.
  double trajectory(const std::vector<Eigen::VectorXd>& keyframes, int dense, std::vector<TransitionCost>& out,
                    double max_step = 0.0);

  // Gravity torques of the planned joints at theta (static; same sign convention as
  // kinematics::gravityTorques), from the arm chains only.
  Eigen::VectorXd plannedGravityTorques(const Eigen::VectorXd& theta);
  // Relative hand pose at theta.
  RelativePose handRelativePose(const Eigen::VectorXd& theta);
  // Closure error (6: translation of ee_2 from where the reference puts it given ee_1, then its
  // rotation vector; root frame) and its Jacobian w.r.t. theta (6 x size()).
  void closureError(const Eigen::VectorXd& theta, Eigen::Matrix<double, 6, 1>& e,
                    Eigen::Matrix<double, 6, Eigen::Dynamic>& J);
  // Damped Gauss-Newton onto the closure manifold, clamped to the limits; returns the final |e|.
  double projectClosure(Eigen::VectorXd& theta, int max_iterations = 8, double tolerance = 1e-7);
  // Null-space projector of the closure Jacobian at theta (size() x size()).
  void closureNullSpace(const Eigen::VectorXd& theta, Eigen::MatrixXd& N);

 private:
  void chainPoses(const Eigen::VectorXd& theta);  // fills T_ for the chain links (all links with obstacles)

  const DualArmProblem* problem_;
  CostOptions options_;
  std::vector<int> q_index_;      // per planned joint, its coordinate
  std::vector<int> joint_index_;  // per planned joint, index into model.joints()
  std::vector<double> effort_;
  Eigen::VectorXd lower_, upper_, velocity_;
  std::vector<bool> continuous_;
  Eigen::VectorXd q_full_;
  std::vector<int> chain_joints_;  // joints (tree order) whose child link is on a chain
  std::vector<Eigen::Isometry3d> T_;
  // Torque: mass and first moment (in the link frame) lumped onto each chain link.
  std::vector<double> lump_mass_;
  std::vector<Eigen::Vector3d> lump_moment_;
  std::vector<std::vector<int>> subtree_links_;  // per planned joint, chain links below it
  std::vector<bool> moves_ee1_, moves_ee2_;
  int ee1_ = -1, ee2_ = -1;
  std::vector<int> orientation_links_;
  RelativePose closure_reference_;
  double reference_time_ = 1.0;
  std::vector<ConfigurationCost> scratch_configs_;
  Eigen::VectorXd theta_scratch_;
};

}  // namespace dualpick::planning
