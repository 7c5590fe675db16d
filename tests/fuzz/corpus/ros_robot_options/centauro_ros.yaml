# ROS 1 backend of Centauro (hardware::RosRobot, `dualpick demo --backend ros --ros-config FILE`).
# These are the built-in defaults, spelled out: edit a copy for another robot or launch setup.
# Unknown keys are errors. A list given here (groups, joints) replaces the default one whole.
urdf: centauro/centauro_upper_body.urdf   # joint limits; relative to the models directory
node_name: dualpick
joint_states_topic: /joint_states          # sensor_msgs/JointState, every joint below
# ros_control JointTrajectoryController command topics (trajectory_msgs/JointTrajectory), in
# the robot's joint order: torso, left arm, right arm.
groups:
  - name: torso
    topic: /torso_controller/command
    joints: [torso_yaw]
  - name: left_arm
    topic: /left_arm_controller/command
    joints: [j_arm1_1, j_arm1_2, j_arm1_3, j_arm1_4, j_arm1_5, j_arm1_6, j_arm1_7]
  - name: right_arm
    topic: /right_arm_controller/command
    joints: [j_arm2_1, j_arm2_2, j_arm2_3, j_arm2_4, j_arm2_5, j_arm2_6, j_arm2_7]
left_hand:   # HERI hand
  controller:
    name: left_hand
    topic: /left_hand_controller/command
    joints: [left_hand_motor_finger1, left_hand_motor_finger2, left_hand_motor_finger3, left_hand_motor_thumb]
  postures:  # fraction of each joint's range; joints not named go to 0
    open: {}
    power: {left_hand_motor_finger1: 0.9, left_hand_motor_finger2: 0.9, left_hand_motor_finger3: 0.9,
            left_hand_motor_thumb: 0.9}
    pinch: {left_hand_motor_finger1: 0.7, left_hand_motor_thumb: 0.7}
  close_time: 0.8
  settle_time: 0.4
  blocked_error: 0.05
  max_effort: 4.0
right_hand:  # SCHUNK SVH
  controller:
    name: right_hand
    topic: /right_hand_controller/command
    joints: [right_hand_Thumb_Opposition, right_hand_Thumb_Flexion, right_hand_Index_Finger_Proximal,
             right_hand_Index_Finger_Distal, right_hand_Middle_Finger_Proximal, right_hand_Middle_Finger_Distal,
             right_hand_Finger_Spread, right_hand_Pinky, right_hand_Ring_Finger]
  postures:
    open: {}
    power: {right_hand_Thumb_Flexion: 0.85, right_hand_Thumb_Opposition: 0.9, right_hand_Index_Finger_Proximal: 0.9,
            right_hand_Index_Finger_Distal: 0.9, right_hand_Middle_Finger_Proximal: 0.9,
            right_hand_Middle_Finger_Distal: 0.9, right_hand_Ring_Finger: 0.9, right_hand_Pinky: 0.9,
            right_hand_Finger_Spread: 0.4}
    # The SVH round a pistol grip, the index finger loose over the trigger (pulled by closing it).
    pistol: {right_hand_Thumb_Flexion: 0.85, right_hand_Thumb_Opposition: 0.9, right_hand_Index_Finger_Proximal: 0.45,
             right_hand_Index_Finger_Distal: 0.3, right_hand_Middle_Finger_Proximal: 0.9,
             right_hand_Middle_Finger_Distal: 0.9, right_hand_Ring_Finger: 0.9, right_hand_Pinky: 0.9,
             right_hand_Finger_Spread: 0.4}
    pinch: {right_hand_Thumb_Flexion: 0.6, right_hand_Thumb_Opposition: 1.0, right_hand_Index_Finger_Proximal: 0.6,
            right_hand_Index_Finger_Distal: 0.5}
  close_time: 0.8
  settle_time: 0.4
  blocked_error: 0.05
  max_effort: 4.0
camera:      # iai_kinect2 bridge, "sd" stream (512x424, colour registered to depth)
  color_topic: /kinect2/sd/image_color_rect
  depth_topic: /kinect2/sd/image_depth_rect
  info_topic: /kinect2/sd/camera_info
  base_frame: pelvis
  camera_frame: ""          # empty: the depth image's frame_id
  sync_tolerance: 0.02      # s
  timeout: 3.0              # s
  tf_timeout: 0.5           # s
  min_depth: 0.5            # m
  max_depth: 4.5            # m
safety:      # refuse, do not clip
  max_state_age: 0.1        # s
  start_tolerance: 0.05     # rad
  tracking_tolerance: 0.25  # rad
  connection_timeout: 0.2   # s without joint states while moving -> hold and report
  sample_dt: 0.002          # s, dense limit check
  velocity_margin: 1.0
  acceleration_limit: 50.0  # rad/s^2, every torso and arm joint
  acceleration_limits: {}   # per joint
  settle_time: 0.25         # s
  command_lead: 0.05        # s
  subscriber_timeout: 2.0   # s
  startup_timeout: 5.0      # s
  monitor_period: 0.002     # s
