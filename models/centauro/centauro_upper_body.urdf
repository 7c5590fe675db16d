<?xml version="1.0"?>
<!--
  centauro_upper_body.urdf - the project's OWN model of the CENTAURO upper body
  (torso yaw, two 7-DoF arms, fixed head, SCHUNK SVH right hand, articulated HERI II left hand,
  Kinect v2 on the upper chest).

  Kinematics (joint origins, axes), limits and inertials are numbers taken from the 2018 Centauro
  URDF (ADVRHumanoids/centauro-simulator, centauro_urdf/urdf/centauro.urdf, xacro 2018-11-15) and,
  for the left hand, from HERI II (ADVRHumanoids/ROSEndEffector, configs/urdf/heri_II.urdf).
  Link and joint names follow the 2018 Centauro URDF; HERI II names are prefixed "left_hand_".
  The geometry is the project's own: primitives only (box, cylinder, sphere, capsule), sized with
  tools/measure_hulls.py from the reference convex hulls / SVH / HERI II meshes.  No meshes are used.

  Conventions: SI units, radians.  A <collision> whose name ends in "_capsule" holding
  <cylinder radius="r" length="l"/> is a CAPSULE of radius r with a cylindrical part of length l
  along the local z axis (total length l + 2 r).  Every visual repeats its collision's geometry and
  origin (visuals named "*_deco*" are decoration only).  Mimic joints carry linear
  <mimic joint multiplier offset>; HERI II's nonlinear couplings are linearised (see README.md).
  Primitive sizes are reproducible with tools/measure_hulls.py; see models/centauro/README.md.
-->
<robot name="centauro_upper_body">

  <material name="light_grey"><color rgba="0.82 0.82 0.84 1"/></material>
  <material name="white"><color rgba="0.95 0.95 0.95 1"/></material>
  <material name="dark_grey"><color rgba="0.25 0.25 0.27 1"/></material>
  <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
  <material name="palm_grey"><color rgba="0.45 0.45 0.48 1"/></material>
  <material name="kinect_black"><color rgba="0.08 0.08 0.09 1"/></material>
  <material name="velodyne_grey"><color rgba="0.6 0.6 0.62 1"/></material>
  <material name="flange_grey"><color rgba="0.55 0.55 0.55 1"/></material>

  <!-- ============================== links ============================== -->
  <link name="world">
  </link>
  <link name="pelvis">
    <inertial>
      <origin xyz="0.0013890071 -0.0015989148 0.063101012" rpy="0 0 0"/>
      <mass value="16.097574"/>
      <inertia ixx="0.23912627" ixy="-0.0050541269" ixz="-0.019746055" iyy="0.71430078" iyz="0.0002131204" izz="0.81870448"/>
    </inertial>
    <visual name="pelvis_base_box">
      <origin xyz="0 0 0.0475" rpy="0 0 0"/>
      <geometry><box size="0.61 0.36 0.217"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="pelvis_base_box">
      <origin xyz="0 0 0.0475" rpy="0 0 0"/>
      <geometry><box size="0.61 0.36 0.217"/></geometry>
    </collision>
    <visual name="pelvis_top_box">
      <origin xyz="-0.001 0 0.192" rpy="0 0 0"/>
      <geometry><box size="0.512 0.25 0.072"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="pelvis_top_box">
      <origin xyz="-0.001 0 0.192" rpy="0 0 0"/>
      <geometry><box size="0.512 0.25 0.072"/></geometry>
    </collision>
  </link>
  <link name="imu_link">
  </link>
  <link name="torso_2">
    <inertial>
      <origin xyz="-0.019497794 0.0045317835 0.13768283" rpy="0 0 0"/>
      <mass value="11.492689"/>
      <inertia ixx="0.063643392" ixy="8.939e-05" ixz="-0.00086873" iyy="0.02680235" iyz="-4.657e-05" izz="0.04743015"/>
    </inertial>
    <visual name="torso_2_waist_cylinder">
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.054"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="torso_2_waist_cylinder">
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.054"/></geometry>
    </collision>
    <visual name="torso_2_chest_box">
      <origin xyz="0.0205 0 0.0855" rpy="0 0 0"/>
      <geometry><box size="0.201 0.37 0.215"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="torso_2_chest_box">
      <origin xyz="0.0205 0 0.0855" rpy="0 0 0"/>
      <geometry><box size="0.201 0.37 0.215"/></geometry>
    </collision>
    <visual name="torso_2_neck_box">
      <origin xyz="-0.008 0 0.259" rpy="0 0 0"/>
      <geometry><box size="0.134 0.148 0.126"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="torso_2_neck_box">
      <origin xyz="-0.008 0 0.259" rpy="0 0 0"/>
      <geometry><box size="0.134 0.148 0.126"/></geometry>
    </collision>
    <visual name="torso_2_headbase_box">
      <origin xyz="0.0365 0 0.384" rpy="0 0 0"/>
      <geometry><box size="0.241 0.176 0.124"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="torso_2_headbase_box">
      <origin xyz="0.0365 0 0.384" rpy="0 0 0"/>
      <geometry><box size="0.241 0.176 0.124"/></geometry>
    </collision>
    <visual name="kinect2_bracket_deco">
      <origin xyz="0.1285 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.015 0.06 0.05"/></geometry>
      <material name="flange_grey"/>
    </visual>
  </link>
  <link name="neck_1">
    <inertial>
      <origin xyz="0.040479674 0.021377573 -0.014595112" rpy="0 0 0"/>
      <mass value="0.33878686"/>
      <inertia ixx="0.0003718568" ixy="-9.42983e-05" ixz="-2.80644e-05" iyy="0.0001886879" iyz="-1.54534e-05" izz="0.0005023443"/>
    </inertial>
    <visual name="neck_1_bracket_box">
      <origin xyz="0.0433 -0.0023 -0.0125" rpy="0 0 0"/>
      <geometry><box size="0.0465 0.1255 0.025"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="neck_1_bracket_box">
      <origin xyz="0.0433 -0.0023 -0.0125" rpy="0 0 0"/>
      <geometry><box size="0.0465 0.1255 0.025"/></geometry>
    </collision>
  </link>
  <link name="neck_2">
    <inertial>
      <origin xyz="0.048466918 -0.059852318 -0.0085314894" rpy="0 0 0"/>
      <mass value="0.78526942"/>
      <inertia ixx="0.0004682345" ixy="-1.05438e-05" ixz="7.24398e-05" iyy="0.0002635246" iyz="1.6904e-06" izz="0.0003763351"/>
    </inertial>
    <visual name="neck_2_head_box">
      <origin xyz="0.0188 -0.0596 0.0167" rpy="0 0 0"/>
      <geometry><box size="0.0625 0.139 0.0724"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="neck_2_head_box">
      <origin xyz="0.0188 -0.0596 0.0167" rpy="0 0 0"/>
      <geometry><box size="0.0625 0.139 0.0724"/></geometry>
    </collision>
  </link>
  <link name="neck_3">
    <inertial>
      <origin xyz="0.048466918 -0.059852318 -0.0085314894" rpy="0 0 0"/>
      <mass value="0.78526942"/>
      <inertia ixx="0.0004682345" ixy="-1.05438e-05" ixz="7.24398e-05" iyy="0.0002635246" iyz="1.6904e-06" izz="0.0003763351"/>
    </inertial>
    <visual name="neck_3_0_capsule">
      <origin xyz="-0.1365 0 -0.033" rpy="0 0 0"/>
      <geometry><cylinder radius="0.028" length="0.0843"/></geometry>
      <material name="velodyne_grey"/>
    </visual>
    <collision name="neck_3_0_capsule">
      <origin xyz="-0.1365 0 -0.033" rpy="0 0 0"/>
      <geometry><cylinder radius="0.028" length="0.0843"/></geometry>
    </collision>
    <visual name="neck_3_1_capsule">
      <origin xyz="-0.0588 0 -0.0012" rpy="0 1.4145 3.1416"/>
      <geometry><cylinder radius="0.033" length="0.1254"/></geometry>
      <material name="velodyne_grey"/>
    </visual>
    <collision name="neck_3_1_capsule">
      <origin xyz="-0.0588 0 -0.0012" rpy="0 1.4145 3.1416"/>
      <geometry><cylinder radius="0.033" length="0.1254"/></geometry>
    </collision>
  </link>
  <!-- reference head Kinect frame (renamed from "kinect"), frame only -->
  <link name="kinect_head">
  </link>
  <link name="kinect_head_rgb_optical_frame">
  </link>
  <link name="velodyne_mount">
  </link>
  <!-- Kinect v2 on the upper chest (project choice, see README): x forward, y left, z up; box 0.067 (depth) x 0.249 (width) x 0.066 (height) -->
  <link name="kinect2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.4"/>
      <inertia ixx="0.00774165" ixy="0" ixz="0" iyy="0.00103192" iyz="0" izz="0.00775717"/>
    </inertial>
    <visual name="kinect2_body_box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.067 0.249 0.066"/></geometry>
      <material name="kinect_black"/>
    </visual>
    <collision name="kinect2_body_box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.067 0.249 0.066"/></geometry>
    </collision>
  </link>
  <link name="kinect2_depth_optical_frame">
  </link>
  <link name="arm1_1">
    <inertial>
      <origin xyz="-0.0031005886 0.040324584 0.007451937" rpy="0 0 0"/>
      <mass value="1.5583338"/>
      <inertia ixx="0.0032318636" ixy="4.24587e-05" ixz="4.91626e-05" iyy="0.00275718" iyz="-0.0002387056" izz="0.004275047"/>
    </inertial>
    <visual name="arm1_1_0_capsule">
      <origin xyz="0.0136 0.0532 0.0077" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0734" length="0.0272"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm1_1_0_capsule">
      <origin xyz="0.0136 0.0532 0.0077" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0734" length="0.0272"/></geometry>
    </collision>
  </link>
  <link name="arm1_2">
    <inertial>
      <origin xyz="0.05105435 0.00011109 -0.07643596" rpy="0 0 0"/>
      <mass value="1.515061"/>
      <inertia ixx="0.01029558" ixy="2.846e-05" ixz="0.0036567" iyy="0.01178018" iyz="2.088e-05" izz="0.00386123"/>
    </inertial>
    <visual name="arm1_2_0_capsule">
      <origin xyz="0.0954 0 -0.154" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0576" length="0.0873"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm1_2_0_capsule">
      <origin xyz="0.0954 0 -0.154" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0576" length="0.0873"/></geometry>
    </collision>
    <visual name="arm1_2_1_capsule">
      <origin xyz="0.0647 -0.0001 -0.0296" rpy="0 0.972 3.1333"/>
      <geometry><cylinder radius="0.069" length="0.0809"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm1_2_1_capsule">
      <origin xyz="0.0647 -0.0001 -0.0296" rpy="0 0.972 3.1333"/>
      <geometry><cylinder radius="0.069" length="0.0809"/></geometry>
    </collision>
  </link>
  <link name="arm1_3">
    <inertial>
      <origin xyz="0.01207624 0.00322013 -0.03427312" rpy="0 0 0"/>
      <mass value="1.5088101"/>
      <inertia ixx="0.00469819" ixy="-0.00026547" ixz="0.00077706" iyy="0.00501755" iyz="0.00029679" izz="0.00310954"/>
    </inertial>
    <visual name="arm1_3_0_box">
      <origin xyz="0.0118 -0.0002 -0.0319" rpy="0 0 0"/>
      <geometry><box size="0.1564 0.1197 0.1842"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm1_3_0_box">
      <origin xyz="0.0118 -0.0002 -0.0319" rpy="0 0 0"/>
      <geometry><box size="0.1564 0.1197 0.1842"/></geometry>
    </collision>
  </link>
  <link name="arm1_4">
    <inertial>
      <origin xyz="0.010147552 -0.029928537 -0.032528288" rpy="0 0 0"/>
      <mass value="0.96297329"/>
      <inertia ixx="0.0026493567" ixy="5.1632e-06" ixz="0.0001292309" iyy="0.0023470955" iyz="-0.0007895755" izz="0.0012213063"/>
    </inertial>
    <visual name="arm1_4_0_capsule">
      <origin xyz="-0.0038 -0.0355 -0.029" rpy="0 0.776 1.1875"/>
      <geometry><cylinder radius="0.0746" length="0.0603"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm1_4_0_capsule">
      <origin xyz="-0.0038 -0.0355 -0.029" rpy="0 0.776 1.1875"/>
      <geometry><cylinder radius="0.0746" length="0.0603"/></geometry>
    </collision>
  </link>
  <link name="arm1_5">
    <inertial>
      <origin xyz="-0.0001574443 0.0041320907 -0.10756614" rpy="0 0 0"/>
      <mass value="1.4703698"/>
      <inertia ixx="0.0064160453" ixy="1.96382e-05" ixz="2.49912e-05" iyy="0.0062016367" iyz="-0.0001987903" izz="0.0017091658"/>
    </inertial>
    <visual name="arm1_5_0_capsule">
      <origin xyz="-0.0004 0.0007 -0.1125" rpy="0 0.0622 1.4851"/>
      <geometry><cylinder radius="0.0681" length="0.1208"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm1_5_0_capsule">
      <origin xyz="-0.0004 0.0007 -0.1125" rpy="0 0.0622 1.4851"/>
      <geometry><cylinder radius="0.0681" length="0.1208"/></geometry>
    </collision>
  </link>
  <link name="arm1_6">
    <inertial>
      <origin xyz="3.23645e-05 -0.035947237 -0.080878061" rpy="0 0 0"/>
      <mass value="0.94693868"/>
      <inertia ixx="0.0036896582" ixy="2.63667e-05" ixz="1.4005e-06" iyy="0.0034146283" iyz="-0.0008268103" izz="0.0010790183"/>
    </inertial>
    <visual name="arm1_6_0_capsule">
      <origin xyz="-0.0001 -0.0188 -0.0622" rpy="0 0.4111 1.59"/>
      <geometry><cylinder radius="0.0558" length="0.1387"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm1_6_0_capsule">
      <origin xyz="-0.0001 -0.0188 -0.0622" rpy="0 0.4111 1.59"/>
      <geometry><cylinder radius="0.0558" length="0.1387"/></geometry>
    </collision>
  </link>
  <link name="arm1_7">
    <inertial>
      <origin xyz="2.46596e-05 -0.0001467705 -0.0052993013" rpy="0 0 0"/>
      <mass value="0.55981036"/>
      <inertia ixx="0.0004360175" ixy="1.397e-07" ixz="-1.382e-07" iyy="0.0004299166" iyz="-1.4752e-06" izz="0.0004522224"/>
    </inertial>
    <visual name="arm1_7_0_cylinder">
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0525" length="0.066"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm1_7_0_cylinder">
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0525" length="0.066"/></geometry>
    </collision>
  </link>
  <link name="ft_arm1">
    <inertial>
      <origin xyz="0.0 -0.0 0.0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1e-06" ixy="-0.0" ixz="0.0" iyy="1e-06" iyz="-0.0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="arm2_1">
    <inertial>
      <origin xyz="-0.0031005886 -0.040324584 0.007451937" rpy="0 0 0"/>
      <mass value="1.5583338"/>
      <inertia ixx="0.0032318636" ixy="-4.24587e-05" ixz="4.91626e-05" iyy="0.00275718" iyz="0.0002387056" izz="0.004275047"/>
    </inertial>
    <visual name="arm2_1_0_capsule">
      <origin xyz="0.0136 -0.0532 0.0077" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0734" length="0.0272"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm2_1_0_capsule">
      <origin xyz="0.0136 -0.0532 0.0077" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0734" length="0.0272"/></geometry>
    </collision>
  </link>
  <link name="arm2_2">
    <inertial>
      <origin xyz="0.05105435 -0.00011109 -0.07643596" rpy="0 0 0"/>
      <mass value="1.515061"/>
      <inertia ixx="0.01029558" ixy="-2.846e-05" ixz="0.0036567" iyy="0.01178018" iyz="-2.088e-05" izz="0.00386123"/>
    </inertial>
    <visual name="arm2_2_0_capsule">
      <origin xyz="0.0954 0 -0.154" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0576" length="0.0873"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm2_2_0_capsule">
      <origin xyz="0.0954 0 -0.154" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0576" length="0.0873"/></geometry>
    </collision>
    <visual name="arm2_2_1_capsule">
      <origin xyz="0.0647 0.0001 -0.0296" rpy="0 0.972 -3.1333"/>
      <geometry><cylinder radius="0.069" length="0.0809"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm2_2_1_capsule">
      <origin xyz="0.0647 0.0001 -0.0296" rpy="0 0.972 -3.1333"/>
      <geometry><cylinder radius="0.069" length="0.0809"/></geometry>
    </collision>
  </link>
  <link name="arm2_3">
    <inertial>
      <origin xyz="0.01207624 -0.00322013 -0.03427312" rpy="0 0 0"/>
      <mass value="1.5088101"/>
      <inertia ixx="0.00469819" ixy="0.00026547" ixz="0.00077706" iyy="0.00501755" iyz="-0.00029679" izz="0.00310954"/>
    </inertial>
    <visual name="arm2_3_0_box">
      <origin xyz="0.0118 0.0002 -0.0319" rpy="0 0 0"/>
      <geometry><box size="0.1564 0.1197 0.1842"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm2_3_0_box">
      <origin xyz="0.0118 0.0002 -0.0319" rpy="0 0 0"/>
      <geometry><box size="0.1564 0.1197 0.1842"/></geometry>
    </collision>
  </link>
  <link name="arm2_4">
    <inertial>
      <origin xyz="0.010147552 0.029928537 -0.032528288" rpy="0 0 0"/>
      <mass value="0.96297329"/>
      <inertia ixx="0.0026493567" ixy="-5.1632e-06" ixz="0.0001292309" iyy="0.0023470955" iyz="0.0007895755" izz="0.0012213063"/>
    </inertial>
    <visual name="arm2_4_0_capsule">
      <origin xyz="-0.0038 0.0355 -0.029" rpy="0 0.776 -1.1875"/>
      <geometry><cylinder radius="0.0746" length="0.0603"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm2_4_0_capsule">
      <origin xyz="-0.0038 0.0355 -0.029" rpy="0 0.776 -1.1875"/>
      <geometry><cylinder radius="0.0746" length="0.0603"/></geometry>
    </collision>
  </link>
  <link name="arm2_5">
    <inertial>
      <origin xyz="-0.0001574443 -0.0041320907 -0.10756614" rpy="0 0 0"/>
      <mass value="1.4703698"/>
      <inertia ixx="0.0064160453" ixy="-1.96382e-05" ixz="2.49912e-05" iyy="0.0062016367" iyz="0.0001987903" izz="0.0017091658"/>
    </inertial>
    <visual name="arm2_5_0_capsule">
      <origin xyz="-0.0004 -0.0007 -0.1125" rpy="0 0.0622 -1.4851"/>
      <geometry><cylinder radius="0.0681" length="0.1208"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm2_5_0_capsule">
      <origin xyz="-0.0004 -0.0007 -0.1125" rpy="0 0.0622 -1.4851"/>
      <geometry><cylinder radius="0.0681" length="0.1208"/></geometry>
    </collision>
  </link>
  <link name="arm2_6">
    <inertial>
      <origin xyz="3.23645e-05 0.035947237 -0.080878061" rpy="0 0 0"/>
      <mass value="0.94693868"/>
      <inertia ixx="0.0036896582" ixy="-2.63667e-05" ixz="1.4005e-06" iyy="0.0034146283" iyz="0.0008268103" izz="0.0010790183"/>
    </inertial>
    <visual name="arm2_6_0_capsule">
      <origin xyz="-0.0001 0.0188 -0.0622" rpy="0 0.4111 -1.59"/>
      <geometry><cylinder radius="0.0558" length="0.1387"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision name="arm2_6_0_capsule">
      <origin xyz="-0.0001 0.0188 -0.0622" rpy="0 0.4111 -1.59"/>
      <geometry><cylinder radius="0.0558" length="0.1387"/></geometry>
    </collision>
  </link>
  <link name="arm2_7">
    <inertial>
      <origin xyz="2.46596e-05 0.0001467705 -0.0052993013" rpy="0 0 0"/>
      <mass value="0.55981036"/>
      <inertia ixx="0.0004360175" ixy="-1.397e-07" ixz="-1.382e-07" iyy="0.0004299166" iyz="1.4752e-06" izz="0.0004522224"/>
    </inertial>
    <visual name="arm2_7_0_cylinder">
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0525" length="0.066"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision name="arm2_7_0_cylinder">
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0525" length="0.066"/></geometry>
    </collision>
  </link>
  <link name="ft_arm2">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1e-06" ixy="0.0" ixz="0.0" iyy="1e-06" iyz="0.0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="right_hand_camera_link">
    <inertial>
      <origin xyz="0 0 0.00875" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.31771e-05" ixy="0" ixz="0" iyy="5.31771e-05" iyz="0" izz="0.00010125"/>
    </inertial>
    <visual name="right_hand_camera_link_flange_cylinder">
      <origin xyz="0 0 0.00875" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0175"/></geometry>
      <material name="flange_grey"/>
    </visual>
    <collision name="right_hand_camera_link_flange_cylinder">
      <origin xyz="0 0 0.00875" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0175"/></geometry>
    </collision>
  </link>
  <link name="right_hand_base_link">
    <inertial>
      <origin xyz="0 0 -0.0092" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.000135754" ixy="0" ixz="0" iyy="0.000135754" iyz="0" izz="0.0002025"/>
    </inertial>
    <visual name="right_hand_base_link_wrist_cylinder">
      <origin xyz="0 0 -0.0092" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0455"/></geometry>
      <material name="palm_grey"/>
    </visual>
    <collision name="right_hand_base_link_wrist_cylinder">
      <origin xyz="0 0 -0.0092" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0455"/></geometry>
    </collision>
  </link>
  <link name="right_hand_d">
  </link>
  <link name="right_hand_h">
  </link>
  <link name="right_hand_d2">
  </link>
  <link name="right_hand_e1">
    <inertial>
      <origin xyz="-0.0026 0.0137 0.0608" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.000913344" ixy="0" ixz="0" iyy="0.000963233" iyz="0" izz="0.000400353"/>
    </inertial>
    <visual name="right_hand_e1_palm_box">
      <origin xyz="-0.0026 0.0137 0.0608" rpy="0 0 0"/>
      <geometry><box size="0.0671 0.0592 0.1215"/></geometry>
      <material name="palm_grey"/>
    </visual>
    <collision name="right_hand_e1_palm_box">
      <origin xyz="-0.0026 0.0137 0.0608" rpy="0 0 0"/>
      <geometry><box size="0.0671 0.0592 0.1215"/></geometry>
    </collision>
  </link>
  <link name="right_hand_e2">
    <inertial>
      <origin xyz="0.0129 0.0012 0.0335" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="4.81508e-05" ixy="0" ixz="0" iyy="4.9365e-05" iyz="0" izz="2.18258e-05"/>
    </inertial>
    <visual name="right_hand_e2_thumbbase_box">
      <origin xyz="0.0129 0.0012 0.0335" rpy="0 0 0"/>
      <geometry><box size="0.048 0.0454 0.087"/></geometry>
      <material name="palm_grey"/>
    </visual>
    <collision name="right_hand_e2_thumbbase_box">
      <origin xyz="0.0129 0.0012 0.0335" rpy="0 0 0"/>
      <geometry><box size="0.048 0.0454 0.087"/></geometry>
    </collision>
  </link>
  <link name="right_hand_e3">
  </link>
  <link name="right_hand_e">
  </link>
  <link name="right_hand_e4">
  </link>
  <link name="right_hand_e5">
  </link>
  <link name="right_hand_z">
    <inertial>
      <origin xyz="0 -0.0004 0.046" rpy="0 0.1992 -1.5708"/>
      <mass value="0.04"/>
      <inertia ixx="8.02659e-06" ixy="0" ixz="0" iyy="8.02659e-06" iyz="0" izz="6.0752e-06"/>
    </inertial>
    <visual name="right_hand_z_capsule">
      <origin xyz="0 -0.0004 0.046" rpy="0 0.1992 -1.5708"/>
      <geometry><cylinder radius="0.0188" length="0.0106"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_z_capsule">
      <origin xyz="0 -0.0004 0.046" rpy="0 0.1992 -1.5708"/>
      <geometry><cylinder radius="0.0188" length="0.0106"/></geometry>
    </collision>
  </link>
  <link name="right_hand_virtual_a">
  </link>
  <link name="right_hand_a">
    <inertial>
      <origin xyz="0.0235 0.0006 0" rpy="0 1.5708 3.1041"/>
      <mass value="0.035"/>
      <inertia ixx="1.70173e-05" ixy="0" ixz="0" iyy="1.70173e-05" iyz="0" izz="4.62173e-06"/>
    </inertial>
    <visual name="right_hand_a_capsule">
      <origin xyz="0.0235 0.0006 0" rpy="0 1.5708 3.1041"/>
      <geometry><cylinder radius="0.0168" length="0.0473"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_a_capsule">
      <origin xyz="0.0235 0.0006 0" rpy="0 1.5708 3.1041"/>
      <geometry><cylinder radius="0.0168" length="0.0473"/></geometry>
    </collision>
  </link>
  <link name="right_hand_b">
    <inertial>
      <origin xyz="0.0112 -0.0009 0" rpy="0 1.5708 3.1056"/>
      <mass value="0.02"/>
      <inertia ixx="4.76027e-06" ixy="0" ixz="0" iyy="4.76027e-06" iyz="0" izz="2.34239e-06"/>
    </inertial>
    <visual name="right_hand_b_capsule">
      <origin xyz="0.0112 -0.0009 0" rpy="0 1.5708 3.1056"/>
      <geometry><cylinder radius="0.0161" length="0.0231"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_b_capsule">
      <origin xyz="0.0112 -0.0009 0" rpy="0 1.5708 3.1056"/>
      <geometry><cylinder radius="0.0161" length="0.0231"/></geometry>
    </collision>
  </link>
  <link name="right_hand_c">
    <inertial>
      <origin xyz="0.0096 0.0007 0" rpy="0 1.5708 0"/>
      <mass value="0.012"/>
      <inertia ixx="1.25236e-06" ixy="0" ixz="0" iyy="1.25236e-06" iyz="0" izz="6.20422e-07"/>
    </inertial>
    <visual name="right_hand_c_capsule">
      <origin xyz="0.0096 0.0007 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0107" length="0.0152"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_c_capsule">
      <origin xyz="0.0096 0.0007 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0107" length="0.0152"/></geometry>
    </collision>
  </link>
  <link name="right_hand_thumb_tip_ee">
  </link>
  <link name="right_hand_virtual_l">
    <inertial>
      <origin xyz="0.0014 0 0.0004" rpy="0 0.0548 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.01626e-06" ixy="0" ixz="0" iyy="1.01626e-06" iyz="0" izz="6.93152e-07"/>
    </inertial>
    <visual name="right_hand_virtual_l_capsule">
      <origin xyz="0.0014 0 0.0004" rpy="0 0.0548 0"/>
      <geometry><cylinder radius="0.0126" length="0.0097"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_virtual_l_capsule">
      <origin xyz="0.0014 0 0.0004" rpy="0 0.0548 0"/>
      <geometry><cylinder radius="0.0126" length="0.0097"/></geometry>
    </collision>
  </link>
  <link name="right_hand_l">
    <inertial>
      <origin xyz="0.0239 0.0008 0" rpy="0 1.5708 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.01527e-05" ixy="0" ixz="0" iyy="1.01527e-05" iyz="0" izz="1.54823e-06"/>
    </inertial>
    <visual name="right_hand_l_capsule">
      <origin xyz="0.0239 0.0008 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0104" length="0.0468"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_l_capsule">
      <origin xyz="0.0239 0.0008 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0104" length="0.0468"/></geometry>
    </collision>
  </link>
  <link name="right_hand_p">
    <inertial>
      <origin xyz="0.0113 0.0005 0" rpy="0 1.5708 0"/>
      <mass value="0.018"/>
      <inertia ixx="2.94077e-06" ixy="0" ixz="0" iyy="2.94077e-06" iyz="0" izz="1.0428e-06"/>
    </inertial>
    <visual name="right_hand_p_capsule">
      <origin xyz="0.0113 0.0005 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0112" length="0.0242"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_p_capsule">
      <origin xyz="0.0113 0.0005 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0112" length="0.0242"/></geometry>
    </collision>
  </link>
  <link name="right_hand_t">
    <inertial>
      <origin xyz="0.0075 0.0003 0" rpy="0 1.5708 0"/>
      <mass value="0.01"/>
      <inertia ixx="6.97946e-07" ixy="0" ixz="0" iyy="6.97946e-07" iyz="0" izz="3.34852e-07"/>
    </inertial>
    <visual name="right_hand_t_capsule">
      <origin xyz="0.0075 0.0003 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_t_capsule">
      <origin xyz="0.0075 0.0003 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
    </collision>
  </link>
  <link name="right_hand_index_tip_ee">
  </link>
  <link name="right_hand_virtual_k">
    <inertial>
      <origin xyz="0.0014 0 0.0003" rpy="0 0.0602 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.01164e-06" ixy="0" ixz="0" iyy="1.01164e-06" iyz="0" izz="6.92771e-07"/>
    </inertial>
    <visual name="right_hand_virtual_k_capsule">
      <origin xyz="0.0014 0 0.0003" rpy="0 0.0602 0"/>
      <geometry><cylinder radius="0.0126" length="0.0096"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_virtual_k_capsule">
      <origin xyz="0.0014 0 0.0003" rpy="0 0.0602 0"/>
      <geometry><cylinder radius="0.0126" length="0.0096"/></geometry>
    </collision>
  </link>
  <link name="right_hand_k">
    <inertial>
      <origin xyz="0.0249 0.0009 0" rpy="0 1.5708 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.07707e-05" ixy="0" ixz="0" iyy="1.07707e-05" iyz="0" izz="1.5506e-06"/>
    </inertial>
    <visual name="right_hand_k_capsule">
      <origin xyz="0.0249 0.0009 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0104" length="0.0488"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_k_capsule">
      <origin xyz="0.0249 0.0009 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0104" length="0.0488"/></geometry>
    </collision>
  </link>
  <link name="right_hand_o">
    <inertial>
      <origin xyz="0.0141 0.0005 0" rpy="0 1.5708 0"/>
      <mass value="0.018"/>
      <inertia ixx="3.78763e-06" ixy="0" ixz="0" iyy="3.78763e-06" iyz="0" izz="1.05523e-06"/>
    </inertial>
    <visual name="right_hand_o_capsule">
      <origin xyz="0.0141 0.0005 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0112" length="0.0308"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_o_capsule">
      <origin xyz="0.0141 0.0005 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0112" length="0.0308"/></geometry>
    </collision>
  </link>
  <link name="right_hand_s">
    <inertial>
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <mass value="0.01"/>
      <inertia ixx="6.97946e-07" ixy="0" ixz="0" iyy="6.97946e-07" iyz="0" izz="3.34852e-07"/>
    </inertial>
    <visual name="right_hand_s_capsule">
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_s_capsule">
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
    </collision>
  </link>
  <link name="right_hand_middle_tip_ee">
  </link>
  <link name="right_hand_virtual_j">
    <inertial>
      <origin xyz="0.0014 0 -0.0002" rpy="0 0.0616 3.1416"/>
      <mass value="0.01"/>
      <inertia ixx="1.01164e-06" ixy="0" ixz="0" iyy="1.01164e-06" iyz="0" izz="6.92771e-07"/>
    </inertial>
    <visual name="right_hand_virtual_j_capsule">
      <origin xyz="0.0014 0 -0.0002" rpy="0 0.0616 3.1416"/>
      <geometry><cylinder radius="0.0126" length="0.0096"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_virtual_j_capsule">
      <origin xyz="0.0014 0 -0.0002" rpy="0 0.0616 3.1416"/>
      <geometry><cylinder radius="0.0126" length="0.0096"/></geometry>
    </collision>
  </link>
  <link name="right_hand_j">
    <inertial>
      <origin xyz="0.0242 0 0" rpy="0 1.5708 3.0852"/>
      <mass value="0.03"/>
      <inertia ixx="1.08908e-05" ixy="0" ixz="0" iyy="1.08908e-05" iyz="0" izz="1.6097e-06"/>
    </inertial>
    <visual name="right_hand_j_capsule">
      <origin xyz="0.0242 0 0" rpy="0 1.5708 3.0852"/>
      <geometry><cylinder radius="0.0106" length="0.0488"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_j_capsule">
      <origin xyz="0.0242 0 0" rpy="0 1.5708 3.0852"/>
      <geometry><cylinder radius="0.0106" length="0.0488"/></geometry>
    </collision>
  </link>
  <link name="right_hand_n">
    <inertial>
      <origin xyz="0.0141 0.0005 0" rpy="0 1.5708 0"/>
      <mass value="0.018"/>
      <inertia ixx="3.77384e-06" ixy="0" ixz="0" iyy="3.77384e-06" iyz="0" izz="1.05507e-06"/>
    </inertial>
    <visual name="right_hand_n_capsule">
      <origin xyz="0.0141 0.0005 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0112" length="0.0307"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_n_capsule">
      <origin xyz="0.0141 0.0005 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0112" length="0.0307"/></geometry>
    </collision>
  </link>
  <link name="right_hand_r">
    <inertial>
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <mass value="0.01"/>
      <inertia ixx="6.97946e-07" ixy="0" ixz="0" iyy="6.97946e-07" iyz="0" izz="3.34852e-07"/>
    </inertial>
    <visual name="right_hand_r_capsule">
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_r_capsule">
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
    </collision>
  </link>
  <link name="right_hand_ring_tip_ee">
  </link>
  <link name="right_hand_virtual_i">
    <inertial>
      <origin xyz="0.0014 0 -0.0003" rpy="0 0.0574 3.1416"/>
      <mass value="0.01"/>
      <inertia ixx="1.01164e-06" ixy="0" ixz="0" iyy="1.01164e-06" iyz="0" izz="6.92771e-07"/>
    </inertial>
    <visual name="right_hand_virtual_i_capsule">
      <origin xyz="0.0014 0 -0.0003" rpy="0 0.0574 3.1416"/>
      <geometry><cylinder radius="0.0126" length="0.0096"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_virtual_i_capsule">
      <origin xyz="0.0014 0 -0.0003" rpy="0 0.0574 3.1416"/>
      <geometry><cylinder radius="0.0126" length="0.0096"/></geometry>
    </collision>
  </link>
  <link name="right_hand_i">
    <inertial>
      <origin xyz="0.0214 0.0007 0" rpy="0 1.5708 -0.0304"/>
      <mass value="0.03"/>
      <inertia ixx="9.3185e-06" ixy="0" ixz="0" iyy="9.3185e-06" iyz="0" izz="1.60288e-06"/>
    </inertial>
    <visual name="right_hand_i_capsule">
      <origin xyz="0.0214 0.0007 0" rpy="0 1.5708 -0.0304"/>
      <geometry><cylinder radius="0.0106" length="0.0436"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_i_capsule">
      <origin xyz="0.0214 0.0007 0" rpy="0 1.5708 -0.0304"/>
      <geometry><cylinder radius="0.0106" length="0.0436"/></geometry>
    </collision>
  </link>
  <link name="right_hand_m">
    <inertial>
      <origin xyz="0.0096 -0.0009 0" rpy="0 1.5708 -0.0321"/>
      <mass value="0.018"/>
      <inertia ixx="2.50839e-06" ixy="0" ixz="0" iyy="2.50839e-06" iyz="0" izz="1.06834e-06"/>
    </inertial>
    <visual name="right_hand_m_capsule">
      <origin xyz="0.0096 -0.0009 0" rpy="0 1.5708 -0.0321"/>
      <geometry><cylinder radius="0.0114" length="0.0199"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_m_capsule">
      <origin xyz="0.0096 -0.0009 0" rpy="0 1.5708 -0.0321"/>
      <geometry><cylinder radius="0.0114" length="0.0199"/></geometry>
    </collision>
  </link>
  <link name="right_hand_q">
    <inertial>
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <mass value="0.01"/>
      <inertia ixx="6.97946e-07" ixy="0" ixz="0" iyy="6.97946e-07" iyz="0" izz="3.34852e-07"/>
    </inertial>
    <visual name="right_hand_q_capsule">
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="right_hand_q_capsule">
      <origin xyz="0.0075 0.0002 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0086" length="0.0128"/></geometry>
    </collision>
  </link>
  <link name="right_hand_pinky_tip_ee">
  </link>
  <!-- benchmark hand frame: right_hand_e1 + (0, 0.035, 0.07), rotated 90 deg about z (x = palm normal, z = finger direction) -->
  <link name="right_hand_palm">
  </link>
  <link name="left_hand_SFB1">
    <inertial>
      <origin xyz="3.9400487E-03 0 6.4488006E-03" rpy="0 0 0"/>
      <mass value="4.1065000E-03"/>
      <inertia ixx="4.3061452E-07" ixy="0" ixz="-1.2027573E-07" iyy="3.9605806E-07" iyz="0" izz="3.9738552E-07"/>
    </inertial>
    <visual name="left_hand_SFB1_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_SFB1_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
    </collision>
  </link>
  <link name="left_hand_SFB1_1">
    <inertial>
      <origin xyz="0.013537693 -0.00011389541 0.00014514898" rpy="0 0 0"/>
      <mass value="0.021630428"/>
      <inertia ixx="1.7547572E-06" ixy="1.2425281E-07" ixz="-5.2776703E-08" iyy="7.3422819E-06" iyz="-1.1395559E-09" izz="7.1587820E-06"/>
    </inertial>
    <visual name="left_hand_SFB1_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_SFB1_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
    </collision>
  </link>
  <link name="left_hand_SFP1_2">
    <inertial>
      <origin xyz="0.012398348 -0.00034958691 0.000050212619" rpy="0 0 0"/>
      <mass value="0.02226615"/>
      <inertia ixx="1.7400409E-06" ixy="4.4309075E-07" ixz="-1.3771833E-08" iyy="6.8917616E-06" iyz="6.4562527E-09" izz="6.4653229E-06"/>
    </inertial>
    <visual name="left_hand_SFP1_2_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_SFP1_2_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFB1">
    <inertial>
      <origin xyz="0.000045491656 -0.0037522651 0.0064111226" rpy="0 0 0"/>
      <mass value="0.0039598861"/>
      <inertia ixx="4.3061452E-07" ixy="0" ixz="-1.2027573E-07" iyy="3.9605806E-07" iyz="0" izz="3.9738552E-07"/>
    </inertial>
    <visual name="left_hand_LFB1_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFB1_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFB2">
    <inertial>
      <origin xyz="0.000045491656 -0.0037522651 0.0064111226" rpy="0 0 0"/>
      <mass value="0.0039598861"/>
      <inertia ixx="4.3061452E-07" ixy="0" ixz="-1.2027573E-07" iyy="3.9605806E-07" iyz="0" izz="3.9738552E-07"/>
    </inertial>
    <visual name="left_hand_LFB2_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFB2_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFB3">
    <inertial>
      <origin xyz="0.000045491656 -0.0037522651 0.0064111226" rpy="0 0 0"/>
      <mass value="0.0039598861"/>
      <inertia ixx="4.3061452E-07" ixy="0" ixz="-1.2027573E-07" iyy="3.9605806E-07" iyz="0" izz="3.9738552E-07"/>
    </inertial>
    <visual name="left_hand_LFB3_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFB3_box">
      <origin xyz="0.006 0 0.0068" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0215 0.0136"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP1_1">
    <inertial>
      <origin xyz="0.013537693 -0.00011389541 0.00014514898" rpy="0 0 0"/>
      <mass value="0.021630428"/>
      <inertia ixx="1.7547572E-06" ixy="1.2425281E-07" ixz="-5.2776703E-08" iyy="7.3422819E-06" iyz="-1.1395559E-09" izz="7.1587820E-06"/>
    </inertial>
    <visual name="left_hand_LFP1_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP1_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP1_2">
    <inertial>
      <origin xyz="0.012816858 0.00029615072 0.00012767631" rpy="0 0 0"/>
      <mass value="0.022869549"/>
      <inertia ixx="1.9943688E-06" ixy="1.3380251E-07" ixz="-5.3468405E-08" iyy="7.4922799E-06" iyz="-9.2812315E-10" izz="7.3102836E-06"/>
    </inertial>
    <visual name="left_hand_LFP1_2_capsule">
      <origin xyz="0.0125 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0241"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP1_2_capsule">
      <origin xyz="0.0125 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0241"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP1_3">
    <inertial>
      <origin xyz="0.012398348 -0.00034958691 0.000050212619" rpy="0 0 0"/>
      <mass value="0.02226615"/>
      <inertia ixx="1.7400409E-06" ixy="4.4309075E-07" ixz="-1.3771833E-08" iyy="6.8917616E-06" iyz="6.4562527E-09" izz="6.4653229E-06"/>
    </inertial>
    <visual name="left_hand_LFP1_3_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP1_3_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP2_1">
    <inertial>
      <origin xyz="0.013537693 -0.00011389541 0.00014514898" rpy="0 0 0"/>
      <mass value="0.021630428"/>
      <inertia ixx="1.7547572E-06" ixy="1.2425281E-07" ixz="-5.2776703E-08" iyy="7.3422819E-06" iyz="-1.1395559E-09" izz="7.1587820E-06"/>
    </inertial>
    <visual name="left_hand_LFP2_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP2_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP2_2">
    <inertial>
      <origin xyz="0.012816858 0.00029615072 0.00012767631" rpy="0 0 0"/>
      <mass value="0.022869549"/>
      <inertia ixx="1.9943688E-06" ixy="1.3380251E-07" ixz="-5.3468405E-08" iyy="7.4922799E-06" iyz="-9.2812315E-10" izz="7.3102836E-06"/>
    </inertial>
    <visual name="left_hand_LFP2_2_capsule">
      <origin xyz="0.0125 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0241"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP2_2_capsule">
      <origin xyz="0.0125 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0241"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP2_3">
    <inertial>
      <origin xyz="0.012398348 -0.00034958691 0.000050212619" rpy="0 0 0"/>
      <mass value="0.02226615"/>
      <inertia ixx="1.7400409E-06" ixy="4.4309075E-07" ixz="-1.3771833E-08" iyy="6.8917616E-06" iyz="6.4562527E-09" izz="6.4653229E-06"/>
    </inertial>
    <visual name="left_hand_LFP2_3_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP2_3_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP3_1">
    <inertial>
      <origin xyz="0.013537693 -0.00011389541 0.00014514898" rpy="0 0 0"/>
      <mass value="0.021630428"/>
      <inertia ixx="1.7547572E-06" ixy="1.2425281E-07" ixz="-5.2776703E-08" iyy="7.3422819E-06" iyz="-1.1395559E-09" izz="7.1587820E-06"/>
    </inertial>
    <visual name="left_hand_LFP3_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP3_1_capsule">
      <origin xyz="0.016 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0171"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP3_2">
    <inertial>
      <origin xyz="0.012816858 0.00029615072 0.00012767631" rpy="0 0 0"/>
      <mass value="0.022869549"/>
      <inertia ixx="1.9943688E-06" ixy="1.3380251E-07" ixz="-5.3468405E-08" iyy="7.4922799E-06" iyz="-9.2812315E-10" izz="7.3102836E-06"/>
    </inertial>
    <visual name="left_hand_LFP3_2_capsule">
      <origin xyz="0.0125 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0241"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP3_2_capsule">
      <origin xyz="0.0125 0.0015 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.017" length="0.0241"/></geometry>
    </collision>
  </link>
  <link name="left_hand_LFP3_3">
    <inertial>
      <origin xyz="0.012398348 -0.00034958691 0.000050212619" rpy="0 0 0"/>
      <mass value="0.02226615"/>
      <inertia ixx="1.7400409E-06" ixy="4.4309075E-07" ixz="-1.3771833E-08" iyy="6.8917616E-06" iyz="6.4562527E-09" izz="6.4653229E-06"/>
    </inertial>
    <visual name="left_hand_LFP3_3_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="left_hand_LFP3_3_capsule">
      <origin xyz="0.0114 0.0018 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.0175" length="0.0182"/></geometry>
    </collision>
  </link>
  <!-- motor finger1 state (HERI II "virtual link"), no geometry -->
  <link name="left_hand_motor_finger1_virtual_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <!-- motor finger2 state (HERI II "virtual link"), no geometry -->
  <link name="left_hand_motor_finger2_virtual_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <!-- motor finger3 state (HERI II "virtual link"), no geometry -->
  <link name="left_hand_motor_finger3_virtual_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <!-- motor thumb state (HERI II "virtual link"), no geometry -->
  <link name="left_hand_motor_thumb_virtual_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="left_hand_LFP1_3_tip">
  </link>
  <link name="left_hand_LFP2_3_tip">
  </link>
  <link name="left_hand_LFP3_3_tip">
  </link>
  <link name="left_hand_SFP1_2_tip">
  </link>
  <!-- HERI II palm (HERI II base_link at arm1_8 xyz (0 0 -0.0344) rpy (0 0 pi)); inertia = reference arm1_8 scaled by 0.8366 -->
  <link name="arm1_8">
    <inertial>
      <origin xyz="0.00270235 -0.01411486 0.05023455" rpy="0 0 0"/>
      <mass value="1.53651"/>
      <inertia ixx="0.00520787" ixy="0.000277106" ixz="4.32698e-05" iyy="0.00387384" iyz="0.000163151" izz="0.00315654"/>
    </inertial>
    <visual name="arm1_8_palm_box">
      <origin xyz="0.001 0 0.0281" rpy="0 0 0"/>
      <geometry><box size="0.108 0.132 0.125"/></geometry>
      <material name="palm_grey"/>
    </visual>
    <collision name="arm1_8_palm_box">
      <origin xyz="0.001 0 0.0281" rpy="0 0 0"/>
      <geometry><box size="0.108 0.132 0.125"/></geometry>
    </collision>
  </link>
  <!-- benchmark hand frame: arm1_8 + 0.13 m along z, rotated 90 deg about z (x = palm normal, z = finger direction) -->
  <link name="left_hand_palm">
  </link>

  <!-- ============================== joints ============================== -->
  <joint name="reference" type="fixed">
    <parent link="world"/>
    <child link="pelvis"/>
    <origin xyz="0 0 0.93445" rpy="0 0 0"/>
  </joint>
  <joint name="imu_joint" type="fixed">
    <parent link="pelvis"/>
    <child link="imu_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="torso_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="torso_2"/>
    <origin xyz="0.2 0.0 0.256" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="147" velocity="5.7"/>
  </joint>
  <joint name="neck_yaw" type="fixed">
    <parent link="torso_2"/>
    <child link="neck_1"/>
    <origin xyz="0.0 0.0 0.2795" rpy="0 0 0"/>
  </joint>
  <joint name="neck_pitch" type="fixed">
    <parent link="neck_1"/>
    <child link="neck_2"/>
    <origin xyz="0.054 0.0596 -0.0124975" rpy="0 0 0"/>
  </joint>
  <joint name="neck_velodyne" type="fixed">
    <parent link="torso_2"/>
    <child link="neck_3"/>
    <origin xyz="0.055 0.0 0.473262" rpy="0 0 0"/>
  </joint>
  <joint name="j_kinect_head" type="fixed">
    <parent link="neck_2"/>
    <child link="kinect_head"/>
    <origin xyz="0.03 -0.0596 0.045855" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="j_kinect_head_optical_frame" type="fixed">
    <parent link="kinect_head"/>
    <child link="kinect_head_rgb_optical_frame"/>
    <origin xyz="0.050 -0.110 -0.035" rpy=" -1.5707963268 0 -1.5707963268"/>
  </joint>
  <joint name="j_velodyne" type="fixed">
    <parent link="neck_3"/>
    <child link="velodyne_mount"/>
    <origin xyz="-0.138 0.0 -0.033" rpy="0.0 0.0 -3.14159265359"/>
  </joint>
  <joint name="j_kinect2" type="fixed">
    <parent link="torso_2"/>
    <child link="kinect2_link"/>
    <origin xyz="0.175 0 0.07" rpy="0 0.5934 0"/>
  </joint>
  <!-- optical convention: z along the view direction, x right, y down in the image -->
  <joint name="j_kinect2_optical" type="fixed">
    <parent link="kinect2_link"/>
    <child link="kinect2_depth_optical_frame"/>
    <origin xyz="0.035 0 0" rpy="-1.5708 0 -1.5708"/>
  </joint>
  <joint name="j_arm1_1" type="revolute">
    <parent link="torso_2"/>
    <child link="arm1_1"/>
    <origin xyz="0.04576 0.169137 0.116626" rpy="0.0 0.0 -0.523602668986"/>
    <axis xyz="0 0.984807753012 0.173648177667"/>
    <limit lower="-3.348" upper="1.578" effort="147" velocity="5.7"/>
  </joint>
  <joint name="j_arm1_2" type="revolute">
    <parent link="arm1_1"/>
    <child link="arm1_2"/>
    <origin xyz="-0.09115 0.06106 0.010766" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.42" upper="-0.056" effort="147" velocity="5.7"/>
  </joint>
  <joint name="j_arm1_3" type="revolute">
    <parent link="arm1_2"/>
    <child link="arm1_3"/>
    <origin xyz="0.09115 0.0 -0.21915" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5556" upper="2.5424" effort="147" velocity="8.2"/>
  </joint>
  <joint name="j_arm1_4" type="revolute">
    <parent link="arm1_3"/>
    <child link="arm1_4"/>
    <origin xyz="0.04 0.05615 -0.074" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4636" upper="0.2804" effort="147" velocity="8.2"/>
  </joint>
  <joint name="j_arm1_5" type="revolute">
    <parent link="arm1_4"/>
    <child link="arm1_5"/>
    <origin xyz="-0.015 -0.05615 -0.061" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5406" upper="2.5534" effort="55" velocity="11.6"/>
  </joint>
  <joint name="j_arm1_6" type="revolute">
    <parent link="arm1_5"/>
    <child link="arm1_6"/>
    <origin xyz="0.0 0.049 -0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5096" upper="1.5044" effort="55" velocity="11.6"/>
  </joint>
  <joint name="j_arm1_7" type="revolute">
    <parent link="arm1_6"/>
    <child link="arm1_7"/>
    <origin xyz="0.0 -0.049 -0.169" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5376" upper="2.5554" effort="27" velocity="20.3"/>
  </joint>
  <joint name="j_ft_1" type="fixed">
    <parent link="arm1_7"/>
    <child link="ft_arm1"/>
    <origin xyz="0.0 0.0 -0.0405" rpy="0.0 3.14159265359 -3.14159265359"/>
  </joint>
  <joint name="j_arm2_1" type="revolute">
    <parent link="torso_2"/>
    <child link="arm2_1"/>
    <origin xyz="0.04576 -0.169137 0.116626" rpy="0.0 0.0 0.523602668986"/>
    <axis xyz="0 -0.984807753012 0.173648177667"/>
    <limit lower="-1.6102" upper="3.3138" effort="147" velocity="5.7"/>
  </joint>
  <joint name="j_arm2_2" type="revolute">
    <parent link="arm2_1"/>
    <child link="arm2_2"/>
    <origin xyz="-0.09115 -0.06106 0.010766" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.0578" upper="3.4288" effort="147" velocity="5.7"/>
  </joint>
  <joint name="j_arm2_3" type="revolute">
    <parent link="arm2_2"/>
    <child link="arm2_3"/>
    <origin xyz="0.09115 0.0 -0.21915" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5426" upper="2.5524" effort="147" velocity="8.2"/>
  </joint>
  <joint name="j_arm2_4" type="revolute">
    <parent link="arm2_3"/>
    <child link="arm2_4"/>
    <origin xyz="0.04 -0.05615 -0.074" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.2796" upper="2.4564" effort="147" velocity="8.2"/>
  </joint>
  <joint name="j_arm2_5" type="revolute">
    <parent link="arm2_4"/>
    <child link="arm2_5"/>
    <origin xyz="-0.015 0.05615 -0.061" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5626" upper="2.5464" effort="55" velocity="11.6"/>
  </joint>
  <joint name="j_arm2_6" type="revolute">
    <parent link="arm2_5"/>
    <child link="arm2_6"/>
    <origin xyz="0.0 -0.049 -0.18" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.4726" upper="1.5364" effort="55" velocity="11.6"/>
  </joint>
  <joint name="j_arm2_7" type="revolute">
    <parent link="arm2_6"/>
    <child link="arm2_7"/>
    <origin xyz="0.0 0.049 -0.169" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.0908" upper="2.0114" effort="27" velocity="20.3"/>
  </joint>
  <joint name="j_ft_2" type="fixed">
    <parent link="arm2_7"/>
    <child link="ft_arm2"/>
    <origin xyz="0.0 0.0 -0.0405" rpy="0.0 3.14159265359 -3.14159265359"/>
  </joint>
  <joint name="right_hand_camera_joint" type="fixed">
    <parent link="arm2_7"/>
    <child link="right_hand_camera_link"/>
    <origin xyz="0 0 -0.04" rpy="3.14159265359 0 1.5707963268"/>
  </joint>
  <joint name="right_hand_base_joint" type="fixed">
    <parent link="right_hand_camera_link"/>
    <child link="right_hand_base_link"/>
    <origin xyz="0 0 0.0495" rpy="0 0 -1.5707963268"/>
  </joint>
  <joint name="right_hand_thumb_tip_joint" type="fixed">
    <parent link="right_hand_c"/>
    <child link="right_hand_thumb_tip_ee"/>
    <origin xyz="0.012 0.01 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_index_tip_joint" type="fixed">
    <parent link="right_hand_t"/>
    <child link="right_hand_index_tip_ee"/>
    <origin xyz="0.012 0.007 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_middle_tip_joint" type="fixed">
    <parent link="right_hand_s"/>
    <child link="right_hand_middle_tip_ee"/>
    <origin xyz="0.012 0.007 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_ring_tip_joint" type="fixed">
    <parent link="right_hand_r"/>
    <child link="right_hand_ring_tip_ee"/>
    <origin xyz="0.012 0.007 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_pinky_tip_joint" type="fixed">
    <parent link="right_hand_q"/>
    <child link="right_hand_pinky_tip_ee"/>
    <origin xyz="0.012 0.007 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_Thumb_Flexion" type="revolute">
    <parent link="right_hand_virtual_a"/>
    <child link="right_hand_a"/>
    <origin xyz="0 0 0" rpy="0 0 -0.9704"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.9704" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_Thumb_Helper" type="fixed">
    <parent link="right_hand_z"/>
    <child link="right_hand_virtual_a"/>
    <origin xyz="0 0 0.04596" rpy="0 -1.5707 3.1416"/>
  </joint>
  <joint name="right_hand_Thumb_Opposition" type="revolute">
    <parent link="right_hand_e1"/>
    <child link="right_hand_z"/>
    <origin xyz="-0.0169 0.02626 0" rpy="0 0.2618 1.571"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.9879" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_f1" type="fixed">
    <parent link="right_hand_e1"/>
    <child link="right_hand_d"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f2" type="fixed">
    <parent link="right_hand_d"/>
    <child link="right_hand_h"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f3" type="fixed">
    <parent link="right_hand_h"/>
    <child link="right_hand_d2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f4" type="fixed">
    <parent link="right_hand_base_link"/>
    <child link="right_hand_e1"/>
    <origin xyz="0 -0.01313 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_j5" type="revolute">
    <parent link="right_hand_e1"/>
    <child link="right_hand_e2"/>
    <origin xyz="0.0184 0.006 0.0375" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.9879" effort="1000.0" velocity="1"/>
    <mimic joint="right_hand_Thumb_Opposition" multiplier="1" offset="0"/>
  </joint>
  <joint name="right_hand_f5" type="fixed">
    <parent link="right_hand_e2"/>
    <child link="right_hand_e3"/>
    <origin xyz="0 -0.0060 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f6" type="fixed">
    <parent link="right_hand_e3"/>
    <child link="right_hand_e"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f7" type="fixed">
    <parent link="right_hand_e"/>
    <child link="right_hand_e4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f8" type="fixed">
    <parent link="right_hand_e"/>
    <child link="right_hand_e5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_j3" type="revolute">
    <parent link="right_hand_a"/>
    <child link="right_hand_b"/>
    <origin xyz="0.0485 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.9851" effort="1000.0" velocity="1.01511"/>
    <mimic joint="right_hand_Thumb_Flexion" multiplier="1.01511" offset="0"/>
  </joint>
  <joint name="right_hand_j4" type="revolute">
    <parent link="right_hand_b"/>
    <child link="right_hand_c"/>
    <origin xyz="0.030 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="1.4061" effort="1000.0" velocity="1.44889"/>
    <mimic joint="right_hand_Thumb_Flexion" multiplier="1.44889" offset="0"/>
  </joint>
  <joint name="right_hand_Index_Finger_Distal" type="revolute">
    <parent link="right_hand_l"/>
    <child link="right_hand_p"/>
    <origin xyz="0.04804 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.334" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_Index_Finger_Proximal" type="revolute">
    <parent link="right_hand_virtual_l"/>
    <child link="right_hand_l"/>
    <origin xyz="0 0 0" rpy="-1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.79849" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_j14" type="revolute">
    <parent link="right_hand_p"/>
    <child link="right_hand_t"/>
    <origin xyz="0.026 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.3941" effort="1000.0" velocity="1.045"/>
    <mimic joint="right_hand_Index_Finger_Distal" multiplier="1.0450" offset="0"/>
  </joint>
  <joint name="right_hand_Middle_Finger_Proximal" type="revolute">
    <parent link="right_hand_virtual_k"/>
    <child link="right_hand_k"/>
    <origin xyz="0 0 0" rpy="-1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.79849" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_Middle_Finger_Distal" type="revolute">
    <parent link="right_hand_k"/>
    <child link="right_hand_o"/>
    <origin xyz="0.05004 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.334" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_j15" type="revolute">
    <parent link="right_hand_o"/>
    <child link="right_hand_s"/>
    <origin xyz="0.032 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.3946" effort="1000.0" velocity="1.0454"/>
    <mimic joint="right_hand_Middle_Finger_Distal" multiplier="1.0454" offset="0"/>
  </joint>
  <joint name="right_hand_Ring_Finger" type="revolute">
    <parent link="right_hand_virtual_j"/>
    <child link="right_hand_j"/>
    <origin xyz="0 0 0" rpy="1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.98175" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_j12" type="revolute">
    <parent link="right_hand_j"/>
    <child link="right_hand_n"/>
    <origin xyz="0.05004 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.3341" effort="1000.0" velocity="1.3588"/>
    <mimic joint="right_hand_Ring_Finger" multiplier="1.3588" offset="0"/>
  </joint>
  <joint name="right_hand_j16" type="revolute">
    <parent link="right_hand_n"/>
    <child link="right_hand_r"/>
    <origin xyz="0.032 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.395" effort="1000.0" velocity="1.42093"/>
    <mimic joint="right_hand_Ring_Finger" multiplier="1.42093" offset="0"/>
  </joint>
  <joint name="right_hand_Pinky" type="revolute">
    <parent link="right_hand_virtual_i"/>
    <child link="right_hand_i"/>
    <origin xyz="0 0 0" rpy="1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.98175" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_j13" type="revolute">
    <parent link="right_hand_i"/>
    <child link="right_hand_m"/>
    <origin xyz="0.04454 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.3341" effort="1000.0" velocity="1.3588"/>
    <mimic joint="right_hand_Pinky" multiplier="1.35880" offset="0"/>
  </joint>
  <joint name="right_hand_j17" type="revolute">
    <parent link="right_hand_m"/>
    <child link="right_hand_q"/>
    <origin xyz="0.022 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.3971" effort="1000.0" velocity="1.42307"/>
    <mimic joint="right_hand_Pinky" multiplier="1.42307" offset="0"/>
  </joint>
  <joint name="right_hand_index_spread" type="revolute">
    <parent link="right_hand_d2"/>
    <child link="right_hand_virtual_l"/>
    <origin xyz="-0.025 0 0.110" rpy="0 -1.5707 1.5707"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.2915" effort="1000.0" velocity="1"/>
    <mimic joint="right_hand_Finger_Spread" multiplier="0.5" offset="0"/>
  </joint>
  <joint name="right_hand_middle_spread_dummy" type="fixed">
    <parent link="right_hand_d"/>
    <child link="right_hand_virtual_k"/>
    <origin xyz="0 0 0.110" rpy="0 -1.5707 1.5707"/>
  </joint>
  <joint name="right_hand_ring_spread" type="revolute">
    <parent link="right_hand_e5"/>
    <child link="right_hand_virtual_j"/>
    <origin xyz="0.003855 0 0.0655" rpy="-1.5707 -1.5707 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.2915" effort="1000.0" velocity="1"/>
    <mimic joint="right_hand_Finger_Spread" multiplier="0.5" offset="0"/>
  </joint>
  <joint name="right_hand_Finger_Spread" type="revolute">
    <parent link="right_hand_e4"/>
    <child link="right_hand_virtual_i"/>
    <origin xyz="0.025355 0 0.056" rpy="-1.5707 -1.5707 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.00" upper="0.5829" effort="1000.0" velocity="1"/>
  </joint>
  <joint name="right_hand_palm_joint" type="fixed">
    <parent link="right_hand_e1"/>
    <child link="right_hand_palm"/>
    <origin xyz="0 0.035 0.07" rpy="0 0 1.5708"/>
  </joint>
  <joint name="left_hand_motor_finger1" type="revolute">
    <parent link="arm1_8"/>
    <child link="left_hand_motor_finger1_virtual_link"/>
    <origin xyz="0 0 -0.0344" rpy="0 0 3.14159"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="left_hand_motor_finger2" type="revolute">
    <parent link="arm1_8"/>
    <child link="left_hand_motor_finger2_virtual_link"/>
    <origin xyz="0 0 -0.0344" rpy="0 0 3.14159"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="left_hand_motor_finger3" type="revolute">
    <parent link="arm1_8"/>
    <child link="left_hand_motor_finger3_virtual_link"/>
    <origin xyz="0 0 -0.0344" rpy="0 0 3.14159"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="left_hand_motor_thumb" type="revolute">
    <parent link="arm1_8"/>
    <child link="left_hand_motor_thumb_virtual_link"/>
    <origin xyz="-7.6e-05 0.031634 0.0869" rpy="-1.57079 -1.57079 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2" effort="10" velocity="1"/>
  </joint>
  <!-- HERI II passive +-0.1 rad finger-base joint: fixed at 0 here -->
  <joint name="left_hand_BASE__SFB1" type="fixed">
    <parent link="arm1_8"/>
    <child link="left_hand_SFB1"/>
    <origin xyz="-7.6e-05 0.031634 0.0869" rpy="-1.57079 -1.57079 0"/>
  </joint>
  <!-- HERI II passive +-0.1 rad finger-base joint: fixed at 0 here -->
  <joint name="left_hand_BASE__LFB1" type="fixed">
    <parent link="arm1_8"/>
    <child link="left_hand_LFB1"/>
    <origin xyz="0.031002 -0.025903 0.0869" rpy="-1.57079 -1.57079 -3.14159"/>
  </joint>
  <!-- HERI II passive +-0.1 rad finger-base joint: fixed at 0 here -->
  <joint name="left_hand_BASE__LFB2" type="fixed">
    <parent link="arm1_8"/>
    <child link="left_hand_LFB2"/>
    <origin xyz="0 -0.031903 0.0869" rpy="-1.57079 -1.57079 -3.14159"/>
  </joint>
  <!-- HERI II passive +-0.1 rad finger-base joint: fixed at 0 here -->
  <joint name="left_hand_BASE__LFB3" type="fixed">
    <parent link="arm1_8"/>
    <child link="left_hand_LFB3"/>
    <origin xyz="-0.030998 -0.025903 0.0869" rpy="-1.57079 -1.57079 -3.14159"/>
  </joint>
  <joint name="left_hand_SFB1__SFP1_1" type="revolute">
    <parent link="left_hand_SFB1"/>
    <child link="left_hand_SFB1_1"/>
    <origin xyz="0.0211 0 0.007" rpy="1.5708 -0.29671 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.6055" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_thumb" multiplier="0.8027" offset="0"/>
  </joint>
  <joint name="left_hand_SFP1_1__SFP1_2" type="revolute">
    <parent link="left_hand_SFB1_1"/>
    <child link="left_hand_SFP1_2"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.22" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_thumb" multiplier="0.4438" offset="0"/>
  </joint>
  <joint name="left_hand_LFB1__LFP1_1" type="revolute">
    <parent link="left_hand_LFB1"/>
    <child link="left_hand_LFP1_1"/>
    <origin xyz="0.011 0 0.007" rpy="1.5708 -0.29671 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="0.7897" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger1" multiplier="0.3158" offset="0"/>
  </joint>
  <joint name="left_hand_LFP1_1__LFP1_2" type="revolute">
    <parent link="left_hand_LFP1_1"/>
    <child link="left_hand_LFP1_2"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.4854" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger1" multiplier="0.5941" offset="0"/>
  </joint>
  <joint name="left_hand_LFP1_2__LFP1_3" type="revolute">
    <parent link="left_hand_LFP1_2"/>
    <child link="left_hand_LFP1_3"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.22" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger1" multiplier="0.3627" offset="0"/>
  </joint>
  <joint name="left_hand_LFB2__LFP2_1" type="revolute">
    <parent link="left_hand_LFB2"/>
    <child link="left_hand_LFP2_1"/>
    <origin xyz="0.011 0 0.007" rpy="1.5708 -0.29671 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="0.7897" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger2" multiplier="0.3158" offset="0"/>
  </joint>
  <joint name="left_hand_LFP2_1__LFP2_2" type="revolute">
    <parent link="left_hand_LFP2_1"/>
    <child link="left_hand_LFP2_2"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.4854" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger2" multiplier="0.5941" offset="0"/>
  </joint>
  <joint name="left_hand_LFP2_2__LFP2_3" type="revolute">
    <parent link="left_hand_LFP2_2"/>
    <child link="left_hand_LFP2_3"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.22" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger2" multiplier="0.3627" offset="0"/>
  </joint>
  <joint name="left_hand_LFB3__LFP3_1" type="revolute">
    <parent link="left_hand_LFB3"/>
    <child link="left_hand_LFP3_1"/>
    <origin xyz="0.011 0 0.007" rpy="1.5708 -0.29671 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="0.7897" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger3" multiplier="0.3158" offset="0"/>
  </joint>
  <joint name="left_hand_LFP3_1__LFP3_2" type="revolute">
    <parent link="left_hand_LFP3_1"/>
    <child link="left_hand_LFP3_2"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.4854" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger3" multiplier="0.5941" offset="0"/>
  </joint>
  <joint name="left_hand_LFP3_2__LFP3_3" type="revolute">
    <parent link="left_hand_LFP3_2"/>
    <child link="left_hand_LFP3_3"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="1.22" effort="10" velocity="1"/>
    <mimic joint="left_hand_motor_finger3" multiplier="0.3627" offset="0"/>
  </joint>
  <joint name="left_hand_LFP1_3__LFP1_3_tip" type="fixed">
    <parent link="left_hand_LFP1_3"/>
    <child link="left_hand_LFP1_3_tip"/>
    <origin xyz="0.0175 -0.0111 0" rpy="1.5708 0 -0.13"/>
  </joint>
  <joint name="left_hand_LFP2_3__LFP2_3_tip" type="fixed">
    <parent link="left_hand_LFP2_3"/>
    <child link="left_hand_LFP2_3_tip"/>
    <origin xyz="0.0175 -0.0111 0" rpy="1.5708 0 -0.13"/>
  </joint>
  <joint name="left_hand_LFP3_3__LFP3_3_tip" type="fixed">
    <parent link="left_hand_LFP3_3"/>
    <child link="left_hand_LFP3_3_tip"/>
    <origin xyz="0.0175 -0.0111 0" rpy="1.5708 0 -0.13"/>
  </joint>
  <joint name="left_hand_SFP1_2__SFP1_2_tip" type="fixed">
    <parent link="left_hand_SFP1_2"/>
    <child link="left_hand_SFP1_2_tip"/>
    <origin xyz="0.0175 -0.0111 0" rpy="1.5708 0 -0.13"/>
  </joint>
  <joint name="j_arm1_8" type="fixed">
    <parent link="ft_arm1"/>
    <child link="arm1_8"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="left_hand_palm_joint" type="fixed">
    <parent link="arm1_8"/>
    <child link="left_hand_palm"/>
    <origin xyz="0 0 0.13" rpy="0 0 1.5708"/>
  </joint>
</robot>
