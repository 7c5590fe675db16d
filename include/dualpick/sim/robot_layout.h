// RobotLayout: which joints and links of a RobotModel form the torso, each arm and each hand.
// Derived once from the model and the options' root links; a value, thread-safe to share.
#pragma once

#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::sim {

enum class LinkGroup { kBody = 0, kLeftArm = 1, kRightArm = 2 };

struct RobotLayout {
  // Joint indices (into RobotModel::joints()) of the actuated, non-mimic joints.
  std::vector<int> torso, left_arm, right_arm, left_hand, right_hand;
  std::vector<LinkGroup> link_group;  // per link
  std::vector<bool> link_in_hand;     // per link: part of either hand (fingers, palm)

  // Throws std::runtime_error naming the option whose link or joint is missing from the model.
  static RobotLayout make(const kinematics::RobotModel& model, const SimOptions& options);
  // Torso, left arm, right arm: the joints a trajectory may command.
  std::vector<int> bodyJoints() const;
};

}  // namespace dualpick::sim
