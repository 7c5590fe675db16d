# The short scenario CI runs against its committed baseline (results/picks/ci_cans/summary.json,
# `dualpick regress`): 24 trials cycling through two test cans of watering_can_sim.yaml at its
# three yaws (each trial its own seed). Enough that a collapse is a significant drop.
category: watering_can
split: test
instances: [watering_can_test_02, watering_can_test_05]
x: 0.95
y: 0.0
yaw_offset: 1.5708
yaws: [0.25, 0.0, -0.25]
yaw_noise: 0.2
protocol: trials
trials: 24
seed: 1
