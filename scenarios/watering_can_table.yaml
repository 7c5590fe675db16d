# The six test cans anywhere in the region where both arms reach their true grasps
# (results/reach/watering_can.json, `bench reach --scenario watering_can_sim.yaml`, and the same
# on training cans, docs/experiments/placements.md: the can turned
# to the robot within +-0.4 rad, x 0.78-0.95 m, y -0.08-0.20 m), a placement drawn per trial, and
# no ground truth in the loop: the network detector finds the can and registration starts from its
# pose. 24 trials, each its own placement. Where the arms alone do not reach the grasps, the
# torso turns (by up to 0.4 rad: on the training cans it lifts the reach of bench reach's
# 3 x 3 x 3 grid from 19/54 to 26/54 placements).
category: watering_can
split: test
placement: {x: [0.78, 0.95], y: [-0.08, 0.20], yaw: [1.17, 1.97]}
yaw_noise: -1
protocol: trials
trials: 24
seed: 1
pick:
  detector: network
  torso_yaws: [0.2, -0.2, 0.4, -0.4]
  # The Kinect sees nothing nearer than 0.5 m, so over most of the region the top handle has no
  # depth: registration puts the shape on the sight lines of the can's pixels without depth and
  # keeps it out of the space the camera saw empty (training cans, seeds 2-4: 52 -> 59 of 72;
  # docs/experiments/placements.md).
  unseen_weight: 1
  free_space_weight: 1
