// Robots and sampling shared by the kinematics tests (and the simulation's comparison tests).
#pragma once

#include <Eigen/Core>
#include <random>

#include "dualpick/core/kinematics/robot_model.h"

namespace dualpick::kinematics {

// Branching tree with rpy origins, off-axis axes, prismatic, fixed, continuous and mimic joints,
// and inertials whose origins are rotated and offset from the link frames.
inline const char* const kTreeUrdf = R"(
<robot name="tree">
  <link name="base">
    <inertial><origin xyz="0.1 0 0"/><mass value="7"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="a">
    <inertial><origin xyz="0.05 -0.1 0.2" rpy="0.3 0.2 0.1"/><mass value="2.5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial>
  </link>
  <link name="b">
    <inertial><origin xyz="0.1 0.1 -0.05"/><mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="c"/>
  <link name="d">
    <inertial><origin xyz="0 0.2 0.1"/><mass value="0.8"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="e">
    <inertial><origin xyz="0.15 0 0.02"/><mass value="1.7"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="f">
    <inertial><origin xyz="0.1 0.05 -0.1"/><mass value="0.6"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="a"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/><axis xyz="0.3 0.5 0.8"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0.1 0.4" rpy="-0.4 0.1 0.2"/><axis xyz="1 -1 0.5"/>
    <limit lower="-0.2" upper="0.4" effort="10" velocity="1"/>
  </joint>
  <joint name="j3" type="fixed">
    <parent link="b"/><child link="c"/>
    <origin xyz="0.2 0 0" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="c"/><child link="d"/>
    <origin xyz="0 0 0.3" rpy="0.7 0 -0.3"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="a"/><child link="e"/>
    <origin xyz="-0.2 0.1 0" rpy="0 1.0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="e"/><child link="f"/>
    <origin xyz="0.3 0 0" rpy="0.2 0.3 0.4"/><axis xyz="1 0.2 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
    <mimic joint="j5" multiplier="-0.5" offset="0.1"/>
  </joint>
</robot>)";

// Uniform in the joint limits (continuous joints in [-pi, pi]).
inline Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng) {
  const Eigen::VectorXd lo = model.lowerLimits(), hi = model.upperLimits();
  Eigen::VectorXd q(model.dof());
  for (int k = 0; k < model.dof(); ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
  return q;
}

}  // namespace dualpick::kinematics
