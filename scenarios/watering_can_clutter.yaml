# watering_can_table.yaml with clutter: the same test cans at the same placements (the same seed
# draws them), one to three other objects standing round each (boxes, cylinders, test drills),
# 6-25 cm from the can, 6 cm from each other at least. The network detector must find the can among
# them; what else it segments on the table becomes the arms' obstacles. Each record lists its
# distractors and how far the trial moved them.
category: watering_can
split: test
placement: {x: [0.78, 0.95], y: [-0.08, 0.20], yaw: [1.17, 1.97]}
distractors: {count: [1, 3], kinds: [box, cylinder, drill], clearance: 0.06, max_gap: 0.25}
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
