#include "dualpick/sim/robot_layout.h"

#include <stdexcept>

namespace dualpick::sim {
namespace {

// Marks the subtree of `root` (inclusive) in `mask`.
void markSubtree(const kinematics::RobotModel& model, int root, std::vector<bool>& mask) {
  mask[root] = true;
  for (const int j : model.links()[root].child_joints) markSubtree(model, model.joints()[j].child_link, mask);
}

int linkOption(const kinematics::RobotModel& model, const std::string& name, const char* option) {
  if (!model.hasLink(name))
    throw std::runtime_error("option '" + std::string(option) + "': robot '" + model.name() + "' has no link '" +
                             name + "'");
  return model.linkIndex(name);
}

}  // namespace

RobotLayout RobotLayout::make(const kinematics::RobotModel& model, const SimOptions& options) {
  const size_t n = model.links().size();
  std::vector<bool> left(n, false), right(n, false), left_hand(n, false), right_hand(n, false);
  markSubtree(model, linkOption(model, options.left_arm_root, "left_arm_root"), left);
  markSubtree(model, linkOption(model, options.right_arm_root, "right_arm_root"), right);
  markSubtree(model, linkOption(model, options.left_hand_root, "left_hand_root"), left_hand);
  markSubtree(model, linkOption(model, options.right_hand_root, "right_hand_root"), right_hand);

  RobotLayout layout;
  layout.link_group.assign(n, LinkGroup::kBody);
  layout.link_in_hand.assign(n, false);
  for (size_t l = 0; l < n; ++l) {
    if (left[l]) layout.link_group[l] = LinkGroup::kLeftArm;
    if (right[l]) layout.link_group[l] = LinkGroup::kRightArm;
    layout.link_in_hand[l] = left_hand[l] || right_hand[l];
  }
  if (!model.hasJoint(options.torso_joint))
    throw std::runtime_error("option 'torso_joint': robot '" + model.name() + "' has no joint '" +
                             options.torso_joint + "'");
  for (const int j : model.movableJoints()) {
    const auto& joint = model.joints()[j];
    if (joint.mimic) continue;
    const int child = joint.child_link;
    if (joint.name == options.torso_joint) layout.torso.push_back(j);
    else if (left_hand[child]) layout.left_hand.push_back(j);
    else if (right_hand[child]) layout.right_hand.push_back(j);
    else if (left[child]) layout.left_arm.push_back(j);
    else if (right[child]) layout.right_arm.push_back(j);
    // Other movable joints (none on Centauro's upper body) stay passive.
  }
  if (left_hand[linkOption(model, options.left_arm_root, "left_arm_root")] ||
      !left[linkOption(model, options.left_hand_root, "left_hand_root")])
    throw std::runtime_error("option 'left_hand_root' must lie inside the left arm's subtree");
  if (!right[linkOption(model, options.right_hand_root, "right_hand_root")])
    throw std::runtime_error("option 'right_hand_root' must lie inside the right arm's subtree");
  return layout;
}

std::vector<int> RobotLayout::bodyJoints() const {
  std::vector<int> joints = torso;
  joints.insert(joints.end(), left_arm.begin(), left_arm.end());
  joints.insert(joints.end(), right_arm.begin(), right_arm.end());
  return joints;
}

}  // namespace dualpick::sim
