// Small rigid-transform helpers shared by all stages. Pure functions; thread-safe.
#pragma once

#include <Eigen/Geometry>

namespace dualpick::geometry {

// Angle in [0, pi] of the rotation taking R_a to R_b.
double rotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

// URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z.
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);
Eigen::Isometry3d fromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

// Rotation of `angle` about the unit vector `axis`; exact at small angles.
Eigen::Matrix3d axisAngle(const Eigen::Vector3d& axis, double angle);

}  // namespace dualpick::geometry
