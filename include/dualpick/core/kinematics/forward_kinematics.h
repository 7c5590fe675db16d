// Forward kinematics and geometric Jacobians of a RobotModel. Pure functions of their arguments
// (the model is only read); thread-safe. Poses are in the model's root-link frame.
//
// q holds one entry per coordinate (RobotModel::dof()), mimic coordinates included; these
// functions use q as given, so call RobotModel::applyMimic first when mimic joints must follow
// their masters. In Jacobians a mimic coordinate is an independent column.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"

namespace dualpick::kinematics {

using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// T_root_link of every link, indexed like RobotModel::links() (element 0 is the identity).
// Throws std::invalid_argument if q.size() != model.dof().
std::vector<Eigen::Isometry3d> linkPoses(const RobotModel& model, const Eigen::VectorXd& q);
// Same, into `T_root_links` (resized to the link count; no allocation when it already fits).
void linkPoses(const RobotModel& model, const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& T_root_links);

// T_root_link of one link, composing only the joints on the chain root -> link.
// Throws std::invalid_argument for a wrong q size, std::out_of_range for a bad link index.
Eigen::Isometry3d linkPose(const RobotModel& model, const Eigen::VectorXd& q, int link);

// Geometric Jacobian of the point `point_link` (link coordinates) fixed in `link`: 6 x dof,
// rows 0-2 its linear velocity, rows 3-5 the link's angular velocity, both in the root frame.
// Columns of coordinates not on the chain root -> link are zero.
Jacobian6 jacobian(const RobotModel& model, const Eigen::VectorXd& q, int link,
                   const Eigen::Vector3d& point_link = Eigen::Vector3d::Zero());
// Same from precomputed poses (linkPoses of the same q); throws std::invalid_argument when
// T_root_links does not hold one pose per link.
Jacobian6 jacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& T_root_links, int link,
                   const Eigen::Vector3d& point_link = Eigen::Vector3d::Zero());
// Same into `J` (resized to 6 x dof; no allocation when it already has that size), for hot loops.
void jacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& T_root_links, int link,
              const Eigen::Vector3d& point_link, Jacobian6& J);

}  // namespace dualpick::kinematics
