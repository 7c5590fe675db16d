#include "dualpick/core/kinematics/dynamics.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/forward_kinematics.h"

namespace dualpick::kinematics {
namespace {

// Subtree mass and first moment (sum of m_i * com_i, root frame) per link.
struct MassMoment {
  double mass = 0.0;
  Eigen::Vector3d moment_root = Eigen::Vector3d::Zero();
};

// Per-thread scratch so that hot loops do not allocate on every call.
struct Scratch {
  std::vector<Eigen::Isometry3d> T_root_links;
  std::vector<MassMoment> subtree;
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Fills s.T_root_links and each link's own mass/first moment into s.subtree (not yet summed).
void ownMassMoments(const RobotModel& model, const Eigen::VectorXd& q, Scratch& s) {
  linkPoses(model, q, s.T_root_links);
  const auto& links = model.links();
  s.subtree.assign(links.size(), MassMoment{});
  for (size_t i = 0; i < links.size(); ++i) {
    if (!links[i].inertial) continue;
    s.subtree[i].mass = links[i].inertial->mass;
    s.subtree[i].moment_root = links[i].inertial->mass * (s.T_root_links[i] * links[i].inertial->com_link);
  }
}

}  // namespace

Eigen::VectorXd gravityTorques(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::Vector3d& gravity_root) {
  if (q.size() != model.dof())
    throw std::invalid_argument("gravityTorques: q has " + std::to_string(q.size()) + " entries, robot '" +
                                model.name() + "' has " + std::to_string(model.dof()) + " coordinates");
  Scratch& s = scratch();
  ownMassMoments(model, q, s);
  const auto& joints = model.joints();
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.dof());
  // Reverse pre-order visits every child before its parent: the backward pass of static RNEA.
  for (int j = static_cast<int>(joints.size()) - 1; j >= 0; --j) {
    const Joint& joint = joints[j];
    const MassMoment& sub = s.subtree[joint.child_link];
    if (joint.movable()) {
      const Eigen::Isometry3d& T_root_child = s.T_root_links[joint.child_link];
      const Eigen::Vector3d axis_root = T_root_child.linear() * joint.axis;
      const Eigen::Vector3d force_root = sub.mass * gravity_root;  // gravity on the subtree
      // Generalised gravity force Q = axis . (force or moment about the joint origin); the
      // actuator holds the robot with tau = -Q.
      if (joint.type == JointType::kPrismatic) {
        tau[joint.q_index] = -axis_root.dot(force_root);
      } else {
        const Eigen::Vector3d moment_root =
            (sub.moment_root - sub.mass * T_root_child.translation()).cross(gravity_root);
        tau[joint.q_index] = -axis_root.dot(moment_root);
      }
    }
    MassMoment& parent = s.subtree[joint.parent_link];
    parent.mass += sub.mass;
    parent.moment_root += sub.moment_root;
  }
  return tau;
}

double totalMass(const RobotModel& model) {
  double mass = 0.0;
  for (const auto& link : model.links())
    if (link.inertial) mass += link.inertial->mass;
  return mass;
}

Eigen::Vector3d centreOfMass(const RobotModel& model, const Eigen::VectorXd& q) {
  if (q.size() != model.dof())
    throw std::invalid_argument("centreOfMass: q has " + std::to_string(q.size()) + " entries, robot '" +
                                model.name() + "' has " + std::to_string(model.dof()) + " coordinates");
  Scratch& s = scratch();
  ownMassMoments(model, q, s);
  double mass = 0.0;
  Eigen::Vector3d moment_root = Eigen::Vector3d::Zero();
  for (const auto& m : s.subtree) {
    mass += m.mass;
    moment_root += m.moment_root;
  }
  if (!(mass > 0.0)) throw std::runtime_error("centreOfMass: robot '" + model.name() + "' has no mass");
  return moment_root / mass;
}

}  // namespace dualpick::kinematics
