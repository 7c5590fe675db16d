// RobotModel: the kinematic tree, inertias, limits and primitive geometry of a robot,
// read from the project's URDF. Immutable after construction; safe to share between threads.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace dualpick::kinematics {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };
enum class ShapeType { kBox, kCylinder, kSphere, kCapsule };

// A primitive in its link's frame. The URDF has no capsule: a <collision> or <visual> whose
// name ends in "_capsule" and holds a <cylinder> is a capsule with that radius whose
// cylindrical part has that length along the shape's local z.
struct Shape {
  ShapeType type = ShapeType::kBox;
  std::string name;
  Eigen::Isometry3d T_link_shape = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // full extents, kBox only
  double radius = 0.0;                                 // kCylinder, kSphere, kCapsule
  double length = 0.0;                                 // kCylinder, kCapsule (cylindrical part)
  Eigen::Vector4d rgba{0.6, 0.6, 0.6, 1.0};
};

struct Inertial {
  double mass = 0.0;
  Eigen::Vector3d com_link = Eigen::Vector3d::Zero();       // centre of mass in the link frame
  Eigen::Matrix3d inertia_link = Eigen::Matrix3d::Zero();  // about the com, in link-frame axes
};

struct Mimic {
  int master_joint = -1;  // index into RobotModel::joints()
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Link {
  std::string name;
  int parent_joint = -1;  // -1 for the root
  std::vector<int> child_joints;
  std::optional<Inertial> inertial;
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d T_parent_joint = Eigen::Isometry3d::Identity();  // joint frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                   // unit, in the joint frame
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
  std::optional<Mimic> mimic;
  int q_index = -1;  // position in the generalised-coordinate vector; -1 for fixed joints
  bool movable() const { return type != JointType::kFixed; }
};

class RobotModel {
 public:
  // Throws std::runtime_error naming the file and the problem (missing, unparsable, invalid).
  static RobotModel fromUrdfFile(const std::string& path);
  static RobotModel fromUrdfString(const std::string& xml, const std::string& source_name);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  // Links in depth-first pre-order from the root (parents before children); link 0 is the root.
  const std::vector<Link>& links() const { return links_; }
  // Joints in the same order as their child links (joints()[i].child_link == i + 1).
  const std::vector<Joint>& joints() const { return joints_; }
  // Movable joints (revolute, continuous, prismatic, mimic ones included) in tree order:
  // q[k] belongs to joints()[movableJoints()[k]]. MuJoCo's qpos uses the same order.
  const std::vector<int>& movableJoints() const { return movable_; }
  int dof() const { return static_cast<int>(movable_.size()); }

  // Throw std::out_of_range naming the missing link or joint.
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;
  bool hasLink(const std::string& name) const;
  bool hasJoint(const std::string& name) const;

  // Joints (indices into joints()) from the root down to `link`, movable ones only.
  std::vector<int> movableChainTo(const std::string& link) const;
  // Overwrites the mimic entries of q from their masters.
  void applyMimic(Eigen::VectorXd& q) const;
  Eigen::VectorXd zeroConfiguration() const { return Eigen::VectorXd::Zero(dof()); }
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;

 private:
  std::string name_, source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> movable_;
};

}  // namespace dualpick::kinematics
