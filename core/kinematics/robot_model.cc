#include "dualpick/core/kinematics/robot_model.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace dualpick::kinematics {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error("URDF '" + source + "': " + what);
}

Shape toShape(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin, const std::string& name,
              const std::string& source, const std::string& link) {
  Shape shape;
  shape.name = name;
  shape.T_link_shape = toIsometry(origin);
  if (!geometry) fail(source, "link '" + link + "' has a geometry-less element '" + name + "'");
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      shape.type = ShapeType::kBox;
      shape.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
      shape.type = endsWith(name, "_capsule") ? ShapeType::kCapsule : ShapeType::kCylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      break;
    }
    case urdf::Geometry::SPHERE:
      shape.type = ShapeType::kSphere;
      shape.radius = static_cast<const urdf::Sphere&>(*geometry).radius;
      break;
    case urdf::Geometry::MESH:
      fail(source, "link '" + link + "' uses a mesh; the project's models use primitives only");
  }
  const bool positive = shape.type == ShapeType::kBox ? (shape.box_size.array() > 0).all()
                                                      : shape.radius > 0 && shape.length >= 0;
  if (!positive) fail(source, "link '" + link + "' has a non-positive size in '" + name + "'");
  return shape;
}

}  // namespace

RobotModel RobotModel::fromUrdfFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("URDF '" + path + "': cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromUrdfString(buffer.str(), path);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& source_name) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) fail(source_name, "not a valid URDF (see the parser's message above)");
  if (!urdf->getRoot()) fail(source_name, "has no root link");

  RobotModel model;
  model.name_ = urdf->getName();
  model.source_ = source_name;

  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit = [&](const urdf::LinkConstSharedPtr& ulink,
                                                                       int parent_joint) {
    const int link_index = static_cast<int>(model.links_.size());
    Link link;
    link.name = ulink->name;
    link.parent_joint = parent_joint;
    if (ulink->inertial) {
      const auto& ui = *ulink->inertial;
      if (ui.mass < 0) fail(source_name, "link '" + link.name + "' has negative mass");
      Inertial inertial;
      inertial.mass = ui.mass;
      const Eigen::Isometry3d T_link_inertial = toIsometry(ui.origin);
      inertial.com_link = T_link_inertial.translation();
      Eigen::Matrix3d I;
      I << ui.ixx, ui.ixy, ui.ixz, ui.ixy, ui.iyy, ui.iyz, ui.ixz, ui.iyz, ui.izz;
      inertial.inertia_link = T_link_inertial.linear() * I * T_link_inertial.linear().transpose();
      link.inertial = inertial;
    }
    for (const auto& c : ulink->collision_array)
      link.collisions.push_back(toShape(c->geometry, c->origin, c->name, source_name, link.name));
    for (const auto& v : ulink->visual_array) {
      Shape shape = toShape(v->geometry, v->origin, v->name, source_name, link.name);
      if (v->material) {
        const auto& c = v->material->color;
        shape.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
      }
      link.visuals.push_back(shape);
    }
    model.links_.push_back(std::move(link));

    for (const auto& ujoint : ulink->child_joints) {
      const int joint_index = static_cast<int>(model.joints_.size());
      Joint joint;
      joint.name = ujoint->name;
      joint.parent_link = link_index;
      joint.T_parent_joint = toIsometry(ujoint->parent_to_joint_origin_transform);
      switch (ujoint->type) {
        case urdf::Joint::FIXED: joint.type = JointType::kFixed; break;
        case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
        default: fail(source_name, "joint '" + joint.name + "' has an unsupported type (floating/planar)");
      }
      if (joint.movable()) {
        const Eigen::Vector3d axis(ujoint->axis.x, ujoint->axis.y, ujoint->axis.z);
        if (axis.norm() < 1e-9) fail(source_name, "joint '" + joint.name + "' has a zero axis");
        joint.axis = axis.normalized();
        if (joint.type != JointType::kContinuous) {
          if (!ujoint->limits) fail(source_name, "joint '" + joint.name + "' has no <limit>");
          joint.lower = ujoint->limits->lower;
          joint.upper = ujoint->limits->upper;
          if (joint.lower > joint.upper)
            fail(source_name, "joint '" + joint.name + "' has lower limit > upper limit");
        }
        if (ujoint->limits) {
          joint.velocity = ujoint->limits->velocity;
          joint.effort = ujoint->limits->effort;
        }
        joint.q_index = static_cast<int>(model.movable_.size());
        model.movable_.push_back(joint_index);
      }
      model.joints_.push_back(joint);
      const auto child = urdf->getLink(ujoint->child_link_name);
      if (!child) fail(source_name, "joint '" + joint.name + "' names a missing child link");
      model.joints_[joint_index].child_link = static_cast<int>(model.links_.size());
      model.links_[link_index].child_joints.push_back(joint_index);
      visit(child, joint_index);
    }
  };
  visit(urdf->getRoot(), -1);

  // Mimic masters are resolved once the whole tree is known.
  for (auto& joint : model.joints_) {
    const auto ujoint = urdf->getJoint(joint.name);
    if (!ujoint->mimic) continue;
    if (!joint.movable()) fail(source_name, "fixed joint '" + joint.name + "' cannot mimic");
    if (!model.hasJoint(ujoint->mimic->joint_name))
      fail(source_name, "joint '" + joint.name + "' mimics missing joint '" + ujoint->mimic->joint_name + "'");
    Mimic mimic;
    mimic.master_joint = model.jointIndex(ujoint->mimic->joint_name);
    mimic.multiplier = ujoint->mimic->multiplier;
    mimic.offset = ujoint->mimic->offset;
    if (!model.joints_[mimic.master_joint].movable() || model.joints_[mimic.master_joint].mimic)
      fail(source_name, "joint '" + joint.name + "' mimics '" + ujoint->mimic->joint_name +
                            "', which is fixed or itself a mimic");
    joint.mimic = mimic;
  }
  return model;
}

int RobotModel::linkIndex(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  throw std::out_of_range("robot '" + name_ + "' has no link '" + name + "'");
}

int RobotModel::jointIndex(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  throw std::out_of_range("robot '" + name_ + "' has no joint '" + name + "'");
}

bool RobotModel::hasLink(const std::string& name) const {
  for (const auto& l : links_)
    if (l.name == name) return true;
  return false;
}

bool RobotModel::hasJoint(const std::string& name) const {
  for (const auto& j : joints_)
    if (j.name == name) return true;
  return false;
}

std::vector<int> RobotModel::movableChainTo(const std::string& link) const {
  std::vector<int> chain;
  for (int j = links_[linkIndex(link)].parent_joint; j >= 0; j = links_[joints_[j].parent_link].parent_joint)
    if (joints_[j].movable()) chain.insert(chain.begin(), j);
  return chain;
}

void RobotModel::applyMimic(Eigen::VectorXd& q) const {
  if (q.size() != dof())
    throw std::invalid_argument("applyMimic: q has " + std::to_string(q.size()) + " entries, robot has " +
                                std::to_string(dof()));
  for (const int j : movable_) {
    const auto& joint = joints_[j];
    if (joint.mimic)
      q[joint.q_index] = joint.mimic->multiplier * q[joints_[joint.mimic->master_joint].q_index] + joint.mimic->offset;
  }
}

Eigen::VectorXd RobotModel::lowerLimits() const {
  Eigen::VectorXd lo(dof());
  for (int k = 0; k < dof(); ++k) {
    const auto& j = joints_[movable_[k]];
    lo[k] = j.type == JointType::kContinuous ? -M_PI : j.lower;
  }
  return lo;
}

Eigen::VectorXd RobotModel::upperLimits() const {
  Eigen::VectorXd hi(dof());
  for (int k = 0; k < dof(); ++k) {
    const auto& j = joints_[movable_[k]];
    hi[k] = j.type == JointType::kContinuous ? M_PI : j.upper;
  }
  return hi;
}

}  // namespace dualpick::kinematics
