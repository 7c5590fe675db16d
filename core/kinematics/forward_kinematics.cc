#include "dualpick/core/kinematics/forward_kinematics.h"

#include <stdexcept>
#include <string>

namespace dualpick::kinematics {
namespace {

void checkConfiguration(const RobotModel& model, const Eigen::VectorXd& q, const char* caller) {
  if (q.size() != model.dof())
    throw std::invalid_argument(std::string(caller) + ": q has " + std::to_string(q.size()) + " entries, robot '" +
                                model.name() + "' has " + std::to_string(model.dof()) + " coordinates");
}

void checkLink(const RobotModel& model, int link, const char* caller) {
  if (link < 0 || link >= static_cast<int>(model.links().size()))
    throw std::out_of_range(std::string(caller) + ": link index " + std::to_string(link) + " outside [0, " +
                            std::to_string(model.links().size()) + ") of robot '" + model.name() + "'");
}

// T_parent_child(q) = T_parent_joint * Motion(axis, q), written out to avoid a general 4x4 product.
Eigen::Isometry3d jointTransform(const Joint& joint, const Eigen::VectorXd& q) {
  Eigen::Isometry3d T = joint.T_parent_joint;
  switch (joint.type) {
    case JointType::kFixed:
      break;
    case JointType::kRevolute:
    case JointType::kContinuous:
      T.linear() = joint.T_parent_joint.linear() * Eigen::AngleAxisd(q[joint.q_index], joint.axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      T.translation() += joint.T_parent_joint.linear() * (joint.axis * q[joint.q_index]);
      break;
  }
  return T;
}

}  // namespace

void linkPoses(const RobotModel& model, const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& T_root_links) {
  checkConfiguration(model, q, "linkPoses");
  const auto& joints = model.joints();
  T_root_links.resize(model.links().size());
  T_root_links[0].setIdentity();
  // Pre-order: a joint's parent link is always computed before its child (child_link == i + 1).
  for (size_t i = 0; i < joints.size(); ++i)
    T_root_links[joints[i].child_link] = T_root_links[joints[i].parent_link] * jointTransform(joints[i], q);
}

std::vector<Eigen::Isometry3d> linkPoses(const RobotModel& model, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> T_root_links;
  linkPoses(model, q, T_root_links);
  return T_root_links;
}

Eigen::Isometry3d linkPose(const RobotModel& model, const Eigen::VectorXd& q, int link) {
  checkConfiguration(model, q, "linkPose");
  checkLink(model, link, "linkPose");
  const auto& links = model.links();
  const auto& joints = model.joints();
  Eigen::Isometry3d T_root_link = Eigen::Isometry3d::Identity();
  for (int j = links[link].parent_joint; j >= 0; j = links[joints[j].parent_link].parent_joint)
    T_root_link = jointTransform(joints[j], q) * T_root_link;
  return T_root_link;
}

void jacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& T_root_links, int link,
              const Eigen::Vector3d& point_link, Jacobian6& J) {
  checkLink(model, link, "jacobian");
  if (T_root_links.size() != model.links().size())
    throw std::invalid_argument("jacobian: " + std::to_string(T_root_links.size()) + " link poses given, robot '" +
                                model.name() + "' has " + std::to_string(model.links().size()) + " links");
  const auto& links = model.links();
  const auto& joints = model.joints();
  J.setZero(6, model.dof());
  const Eigen::Vector3d p_root = T_root_links[link] * point_link;
  for (int j = links[link].parent_joint; j >= 0; j = links[joints[j].parent_link].parent_joint) {
    const Joint& joint = joints[j];
    if (!joint.movable()) continue;
    // The child link frame is the joint frame moved along/about the axis, so the axis has the
    // same coordinates in both and a revolute axis passes through the child frame's origin.
    const Eigen::Isometry3d& T_root_child = T_root_links[joint.child_link];
    const Eigen::Vector3d axis_root = T_root_child.linear() * joint.axis;
    if (joint.type == JointType::kPrismatic) {
      J.col(joint.q_index).head<3>() = axis_root;
    } else {
      J.col(joint.q_index).head<3>() = axis_root.cross(p_root - T_root_child.translation());
      J.col(joint.q_index).tail<3>() = axis_root;
    }
  }
}

Jacobian6 jacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& T_root_links, int link,
                   const Eigen::Vector3d& point_link) {
  Jacobian6 J(6, model.dof());
  jacobian(model, T_root_links, link, point_link, J);
  return J;
}

Jacobian6 jacobian(const RobotModel& model, const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point_link) {
  checkLink(model, link, "jacobian");
  return jacobian(model, linkPoses(model, q), link, point_link);
}

}  // namespace dualpick::kinematics
