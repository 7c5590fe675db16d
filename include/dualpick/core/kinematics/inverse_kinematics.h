// Inverse kinematics of a RobotModel: damped least squares (Levenberg-Marquardt with adaptive
// damping) on a set of joints, joint limits enforced by clamping, seeded random restarts when
// an attempt stalls. Pure functions of their arguments; thread-safe (the random generator is
// local to each call and seeded from IkOptions::seed, so results are reproducible).
//
// Poses are in the model's root-link frame. q vectors are full RobotModel coordinate vectors
// (RobotModel::dof() entries); only the solved joints change, every other entry keeps its
// seed value (the torso_yaw stays where the seed has it unless it is named in `joints`).
//
// Errors: input of the caller (wrong q size, unknown link or joint, non-finite target or seed,
// nonsensical options) is not thrown: it comes back as IkStatus::kInvalidInput with a reason
// naming the input, since an IK query is routinely fed with data (poses from perception) that a
// caller wants to test rather than guard. kNoSolution means the input was fine but no attempt
// met both tolerances; its q is then the best configuration found (smallest error), its errors
// are that configuration's.
//
// Which solution: attempts run in a fixed order — first from the seed (clamped into the
// limits), then `restarts` uniformly random configurations within the limits (seeded). The first
// attempt that converges is returned; later attempts are not run. Because the seed attempt goes
// first and is local, a reachable target near the seed gives the solution near the seed;
// IkOptions::posture_weight additionally pulls the redundant (null-space) motion towards the seed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"

namespace dualpick::kinematics {

struct IkOptions {
  double position_tolerance = 1e-4;  // [m] per hand (or per relative pose)
  double rotation_tolerance = 1e-3;  // [rad] angle of the residual rotation
  int max_iterations = 200;          // per attempt
  int restarts = 20;                 // random attempts after the one from the seed
  unsigned seed = 1;                 // of the restarts' random configurations
  double damping = 1e-3;             // base of the adaptive damping lambda = mu * (cost + damping)
  double limit_margin = 0.0;         // [rad or m] solutions stay this far inside the limits
  double posture_weight = 0.0;       // null-space pull towards q_seed per iteration (0 = off, <= 1)
};

enum class IkStatus { kSolved, kNoSolution, kInvalidInput };
const char* toString(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::kInvalidInput;
  std::string reason;  // empty when solved
  Eigen::VectorXd q;   // full coordinate vector (empty for kInvalidInput)
  double position_error = 0.0;  // [m] max over the tasks
  double rotation_error = 0.0;  // [rad] max over the tasks
  int iterations = 0;           // over all attempts
  int attempts = 0;             // attempts run (1 = the seed attempt succeeded)
  bool ok() const { return status == IkStatus::kSolved; }
};

// The default joints for a hand: the movable chain root -> tip_link without "torso_yaw".
// Unknown link: empty vector.
std::vector<std::string> defaultArmJoints(const RobotModel& model, const std::string& tip_link);

// One hand to a full pose, on the default joints of its chain.
IkResult solveArm(const RobotModel& model, const std::string& tip_link, const Eigen::Isometry3d& T_root_target,
                  const Eigen::VectorXd& q_seed, const IkOptions& options = {});
// Same on explicit joints (names; each must be movable, non-mimic, on the chain root -> tip_link;
// joints of the chain not named stay at their seed values).
IkResult solveArm(const RobotModel& model, const std::string& tip_link, const std::vector<std::string>& joints,
                  const Eigen::Isometry3d& T_root_target, const Eigen::VectorXd& q_seed,
                  const IkOptions& options = {});

inline constexpr const char* kLeftHandLink = "left_hand_palm";
inline constexpr const char* kRightHandLink = "right_hand_palm";

// Both hands (left_hand_palm, right_hand_palm) to full poses at once (12-row task) on the
// default joints of both chains (the arms; torso_yaw fixed at its seed value).
IkResult solveBothArms(const RobotModel& model, const Eigen::Isometry3d& T_root_left,
                       const Eigen::Isometry3d& T_root_right, const Eigen::VectorXd& q_seed,
                       const IkOptions& options = {});

// What of the left hand is fixed in solveBothArmsRelative.
enum class LeftHandGoal {
  kFullPose,      // left hand at T_root_left exactly (12 rows: left pose + relative pose)
  kPositionOnly,  // left hand origin at T_root_left.translation(), its rotation free (9 rows)
};

// Both hands holding a fixed relative pose T_left_right = T_root_left^-1 * T_root_right (a
// closure goal: an object held with two hands). Stacked task: the left hand's goal (see
// LeftHandGoal) + the right hand's pose expressed relative to the left hand, so the closure is
// met exactly (within the tolerances) wherever the left hand ends up. With kFullPose the
// result equals solveBothArms(T_root_left, T_root_left * T_left_right); kPositionOnly lets the
// pair rotate about the left hand's origin. position_error / rotation_error are the max over
// the left goal and the relative pose.
IkResult solveBothArmsRelative(const RobotModel& model, const Eigen::Isometry3d& T_root_left,
                               const Eigen::Isometry3d& T_left_right, const Eigen::VectorXd& q_seed,
                               const IkOptions& options = {}, LeftHandGoal left_goal = LeftHandGoal::kFullPose);

}  // namespace dualpick::kinematics
