// DualArmProblem: what STOMP-New is asked to solve (joints, start, goal, constraints, obstacles),
// kept apart from the algorithm (stomp_new.h) and its termination. A plain value that only
// points at the model and the obstacle source (neither owned; both must outlive every use).
// validateProblem is a pure function; thread-safe as long as the pointees are not modified.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"

namespace dualpick::planning {

// Signed distances of the robot's links to obstacles (and/or itself), the input of the obstacle
// cost q_o. Implementations may keep scratch state: one instance per thread.
class ObstacleDistance {
 public:
  virtual ~ObstacleDistance();
  // T_root_links: kinematics::linkPoses of the full configuration (indexed like
  // RobotModel::links()). The smallest signed distance [m] between the robot's links and
  // anything they are checked against (negative when penetrating; a large value when nothing is
  // near). The cost q_o only needs this one (it is monotone in the distance), so an
  // implementation may stop short of the others.
  virtual double minDistance(const std::vector<Eigen::Isometry3d>& T_root_links) = 0;
};

// Keep the unit vector `axis_link` (in `link`'s frame) within `max_angle` [rad] of
// `direction_root` (unit, root frame), e.g. a palm normal that must stay horizontal.
struct OrientationConstraint {
  std::string link;
  Eigen::Vector3d axis_link = Eigen::Vector3d::UnitX();
  Eigen::Vector3d direction_root = Eigen::Vector3d::UnitX();
  double max_angle = 0.1;
};

struct DualArmProblem {
  const kinematics::RobotModel* model = nullptr;  // not owned
  // Planned joints, in the order of start/goal/keyframes.
  std::vector<std::string> joints = {"j_arm1_1", "j_arm1_2", "j_arm1_3", "j_arm1_4", "j_arm1_5",
                                     "j_arm1_6", "j_arm1_7", "j_arm2_1", "j_arm2_2", "j_arm2_3",
                                     "j_arm2_4", "j_arm2_5", "j_arm2_6", "j_arm2_7"};
  Eigen::VectorXd start, goal;  // over `joints`
  // Full coordinate vector (RobotModel::dof()) giving the joints that are not planned (torso,
  // fingers); its entries for planned joints are ignored. Empty: all zero.
  Eigen::VectorXd fixed_q;
  // End effectors for the closure constraint (ee_1, ee_2 of Humanoids 2018 Eq. 2-4).
  std::string left_hand = "left_hand_palm", right_hand = "right_hand_palm";
  // Keep the relative pose of the two hands as it is at the start (a two-handed grasp).
  bool closure = false;
  std::vector<OrientationConstraint> orientation;
  ObstacleDistance* obstacles = nullptr;  // not owned; nullptr: obstacle-free (q_o = 0)
  // Optional configurations (over `joints`) between start and goal, in order: a path known to
  // be near valid (e.g. followed IK steps). STOMP-New starts from it, resampled to its keyframes,
  // instead of the straight line; plain STOMP (the paper's initialisation) and the sampling
  // planners ignore it.
  std::vector<Eigen::VectorXd> initial_path;
};

// Structural checks only (model set, names known, sizes, finite values, start/goal inside the
// joint limits); constraint checks of start and goal need the costs (see stomp_new.h).
enum class ProblemIssue { kNone, kInvalidProblem, kInvalidStart, kInvalidGoal };
struct ProblemCheck {
  ProblemIssue issue = ProblemIssue::kNone;
  std::string reason;
  bool ok() const { return issue == ProblemIssue::kNone; }
};
ProblemCheck validateProblem(const DualArmProblem& problem);

}  // namespace dualpick::planning
