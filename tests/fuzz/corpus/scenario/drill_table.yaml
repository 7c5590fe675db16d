# The two-handed test drills of drill_sim.yaml anywhere in the region where both arms reach their
# true grasps (results/reach/drill.json, `bench reach --scenario drill_sim.yaml`, and the same on
# training drills, docs/experiments/placements.md: chuck away from
# the robot within +-0.3 rad, x 0.82-0.97 m, y -0.08-0.18 m) on the desk-height table, a
# placement drawn per trial, and no ground truth in the loop: the network detector finds the
# drill and registration starts from its pose. 24 trials, each its own placement. Where the arms
# alone do not reach the grasps, the torso turns (by up to 0.4 rad, as in watering_can_table.yaml).
category: drill
sim_options: worlds/desk_table.yaml
split: test
instances: [drill_test_00, drill_test_01, drill_test_03]
placement: {x: [0.82, 0.97], y: [-0.08, 0.18], yaw: [-0.3, 0.3]}
yaw_noise: -1
protocol: trials
trials: 24
seed: 1
pick:
  detector: network
  torso_yaws: [0.2, -0.2, 0.4, -0.4]
  cluster_gap: 0.08
