// CollisionChecker: distances between the robot's primitives (from the URDF), between robot
// links (self-collision) and between the robot and its environment (boxes, convex parts,
// a voxelised point cloud), with FCL. Geometry is built once; queries move FCL objects, so a
// checker is not thread-safe: one per thread (copies are cheap to make from the same inputs).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"

namespace fcl {
template <typename S>
class CollisionGeometry;
}  // namespace fcl

namespace dualpick::collision {

// The FCL geometry of a URDF primitive, as the checker builds it (a "_capsule" cylinder as
// fcl::Capsule).
std::shared_ptr<fcl::CollisionGeometry<double>> fclGeometry(const kinematics::Shape& shape);

struct CollisionOptions {
  // Link pairs with this many movable joints or fewer between them along the tree are never
  // checked against each other (they touch by construction, e.g. a shoulder and the torso);
  // links welded together (0 joints) never are.
  int exclude_within_joints = 2;
  // Links whose subtree is left out of self-collision pairs among themselves (fingers of one
  // hand); their pairs with everything else stay.
  std::vector<std::string> rigid_groups = {"arm1_8", "right_hand_camera_link"};
  // Distances beyond this are reported as this (FCL can stop early): m.
  double max_distance = 0.5;
  // Extra link pairs never checked (names), e.g. from a calibration of the real robot.
  std::vector<std::pair<std::string, std::string>> excluded_pairs;
};

// Static obstacles in the robot's root frame.
class Environment {
 public:
  void addBox(const std::string& name, const Eigen::Isometry3d& T_root_box, const Eigen::Vector3d& size);
  void addSphere(const std::string& name, const Eigen::Vector3d& centre, double radius);
  // The convex hull of `points` (e.g. an object's convex collision part) placed at T_root_object.
  void addConvex(const std::string& name, const std::vector<Eigen::Vector3d>& points,
                 const Eigen::Isometry3d& T_root_object = Eigen::Isometry3d::Identity());
  // Points seen by the Kinect, as occupied voxels of edge `voxel` (an octree in FCL).
  void addPointCloud(const std::string& name, const std::vector<Eigen::Vector3d>& points_root, double voxel);
  size_t size() const;

  struct Impl;
  std::shared_ptr<Impl> impl;  // shared, immutable once a checker is built from it
  Environment();
};

struct DistanceResult {
  double distance = 0.0;  // m; negative when penetrating (a penetration depth estimate)
  std::string first, second;  // link or obstacle names
  Eigen::Vector3d point_first = Eigen::Vector3d::Zero(), point_second = Eigen::Vector3d::Zero();  // root frame
};

class CollisionChecker {
 public:
  // Throws std::invalid_argument naming an unknown link in the options.
  CollisionChecker(const kinematics::RobotModel& model, const Environment& environment,
                   const CollisionOptions& options = {});
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;

  // Link poses in the root frame, from kinematics::linkPoses.
  void setLinkPoses(const std::vector<Eigen::Isometry3d>& T_root_links);
  // Smallest signed distance over all checked pairs (self and environment) at the set poses.
  DistanceResult minDistance() const;
  // Per link, the smallest signed distance of its geometry to anything it is checked against
  // (max_distance when nothing is near); links without geometry get max_distance.
  void linkDistances(std::vector<double>& per_link) const;
  bool inCollision() const;

  // Pairs actually checked (for tests and reports).
  size_t selfPairCount() const;
  size_t environmentPairCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dualpick::collision
