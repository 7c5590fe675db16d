# Canonical grasping motions of the watering_can category: palm frames (x palm normal, z fingers) in the
# canonical instance's frame, written by `dualpick train grasps --init` from the family's design
# of the instance named per variant. Every instance's grasp is learned from these.
format_version: 1
category: watering_can
canonical_instance: watering_can_train_09
variants:
  - name: top_handle+rear_handle
    designed_on: watering_can_train_09
    left:
      region: top_handle
      posture: power
      function: region
      pregrasp: {position: [6.821260166e-18, 0.0913805009, 0.3880330123], quaternion: [0.2327407841, 0.6677063182, 0.6677063182, -0.2327407841]}
      grasp: {position: [1.448516977e-18, 0.02921950407, 0.3097003213], quaternion: [0.2327407841, 0.6677063182, 0.6677063182, -0.2327407841]}
      anchor: [0, -0.008203383008, 0.2947160788]
    right:
      region: rear_handle
      posture: power
      function: region
      pregrasp: {position: [-0.2496562411, 0.08, 0.1366265285], quaternion: [0.7071067812, 0.7071067812, 4.086623755e-18, -4.093893423e-17]}
      grasp: {position: [-0.1496562411, 0.08, 0.1366265285], quaternion: [0.7071067812, 0.7071067812, 4.086623755e-18, -4.093893423e-17]}
      anchor: [-0.1496562411, 0, 0.1366265285]
