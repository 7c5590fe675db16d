# The two-handed drills of the test split (the side handle for the left hand), chuck away from
# the robot, at yaw +0.25, 0 and -0.25 rad, yaw noise +-0.2 rad on the pose given to
# registration; attempts until each orientation succeeds once (at most 4). On a desk-height
# table, so that the Kinect sees the whole drill (worlds/desk_table.yaml).
category: drill
sim_options: worlds/desk_table.yaml
split: test
instances: [drill_test_00, drill_test_01, drill_test_03]
x: 0.90
y: 0.0
yaw_offset: 0.0
yaws: [0.25, 0.0, -0.25]
yaw_noise: 0.2
protocol: attempts
max_attempts: 4
seed: 1
# The grip is hidden under the motor body in most views, which leaves the battery more than the
# default 4 cm from the rest of the drill's points: 8 cm keeps it in the detection, which brings
# the transferred grip grasp closer to the true one.
pick:
  cluster_gap: 0.08
