# Canonical grasping motions of the spray_bottle category: palm frames (x palm normal, z fingers) in the
# canonical instance's frame, written by `dualpick train grasps --init` from the family's design
# of the instance named per variant. Every instance's grasp is learned from these.
# The SVH's (right) motion was then redesigned by hand: the neck at the palm seat where the SVH
# holds a post of its radius (x = r, z = 0.07 m along the fingers; docs/experiments/grasp-learning.md),
# the palm 3 cm above the neck's middle, behind it, fingers round its right side.
format_version: 1
category: spray_bottle
canonical_instance: spray_bottle_train_09
variants:
  - name: body+neck
    designed_on: spray_bottle_train_09
    left:
      region: body
      posture: power
      function: hold
      pregrasp: {position: [-0.004706080893, 0.1469820216, 0.100156315], quaternion: [0.7071067812, 0.7071067812, 9.1997605e-19, -3.066586833e-19]}
      grasp: {position: [-0.004706080893, 0.04698202157, 0.100156315], quaternion: [0.7071067812, 0.7071067812, 9.1997605e-19, -3.066586833e-19]}
      anchor: [-0.02470608089, 0.01198202157, 0.100156315]
    right:
      region: neck
      posture: pistol
      function: trigger
      pregrasp: {position: [-0.1189359594, 0.07, 0.2493126281], quaternion: [0.7071067812, 0.7071067812, 0, 0]}
      grasp: {position: [-0.0189359594, 0.07, 0.2493126281], quaternion: [0.7071067812, 0.7071067812, 0, 0]}
      anchor: [-0.0189359594, 0, 0.2193126281]
