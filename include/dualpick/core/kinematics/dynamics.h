// Static dynamics of a RobotModel: gravity torques, total mass, centre of mass. Pure functions
// of their arguments (the model is only read); thread-safe. Vectors are in the root-link frame.
//
// Links without an <inertial> count as massless. q is used as given (see forward_kinematics.h).
#pragma once

#include <Eigen/Core>

#include "dualpick/core/kinematics/robot_model.h"

namespace dualpick::kinematics {

// Generalised force each coordinate's actuator must exert to hold the robot still at q under
// `gravity_root`: tau = dV/dq with V(q) = -sum_i m_i gravity_root . com_i(q), the same as
// MuJoCo's qfrc_bias at zero velocity. One entry per coordinate (mimic ones independent):
// torque [N m] for revolute/continuous joints, force [N] for prismatic ones.
// Computed by a backward pass accumulating subtree mass and first moment (static RNEA).
// Throws std::invalid_argument if q.size() != model.dof().
Eigen::VectorXd gravityTorques(const RobotModel& model, const Eigen::VectorXd& q,
                               const Eigen::Vector3d& gravity_root = Eigen::Vector3d(0.0, 0.0, -9.81));

// Sum of the link masses [kg].
double totalMass(const RobotModel& model);

// Centre of mass of the whole robot at q, in the root frame. Throws std::invalid_argument for
// a wrong q size and std::runtime_error when the robot has no mass.
Eigen::Vector3d centreOfMass(const RobotModel& model, const Eigen::VectorXd& q);

}  // namespace dualpick::kinematics
