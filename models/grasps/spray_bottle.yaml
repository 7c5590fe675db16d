# Canonical grasping motions of the spray_bottle category: palm frames (x palm normal, z fingers) in the
# canonical instance's frame, written by `dualpick train grasps --init` from the family's design
# of the instance named per variant. Every instance's grasp is learned from these.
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
      pregrasp: {position: [-0.1367817177, 0.125, 0.2193126281], quaternion: [0.7071067812, 0.7071067812, -1.001432263e-18, 4.906538933e-18]}
      grasp: {position: [-0.03678171775, 0.125, 0.2193126281], quaternion: [0.7071067812, 0.7071067812, -1.001432263e-18, 4.906538933e-18]}
      anchor: [-0.01978171775, 0, 0.2193126281]
