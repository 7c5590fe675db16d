// How far each hand can get at most, from the kinematic chain alone: a necessary condition a
// placement must meet before any IK is worth trying. Each arm's reach is bounded by the sum of
// the distances between its successive joint origins from the shoulder to the hand link (a
// revolute joint keeps them; a prismatic one adds its travel); the shoulder itself turns with
// the torso joint within its limits.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"

namespace dualpick::kinematics {

struct ArmReach {
  std::string tip_link;
  // Where the arm's first joint (below the torso joint) has its origin, root frame, for each
  // sampled torso angle (one entry when the chain has no torso joint).
  std::vector<Eigen::Vector3d> shoulders;
  double length = 0.0;  // m: no configuration puts the tip link's origin farther from the shoulder
};

struct ReachBoundOptions {
  std::string torso_joint = "torso_yaw";  // absent from a chain: the shoulders stand still
  int torso_samples = 181;                // over the joint's limits
};

// Throws std::invalid_argument naming the link when a tip is not a link of `model` or has no
// movable joint below the torso on its chain.
std::vector<ArmReach> reachBounds(const RobotModel& model, const std::vector<std::string>& tip_links,
                                  const ReachBoundOptions& options = {});

// m: how much farther than its reach `arm` is from `point` (root frame) at the best torso
// angle; <= 0 when the point may be reachable.
double reachShortfall(const ArmReach& arm, const Eigen::Vector3d& point);

}  // namespace dualpick::kinematics
