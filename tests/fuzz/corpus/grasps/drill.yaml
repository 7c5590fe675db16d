# Canonical grasping motions of the drill category: palm frames (x palm normal, z fingers) in the
# canonical instance's frame, written by `dualpick train grasps --init` from the family's design
# of the instance named per variant. Every instance's grasp is learned from these.
format_version: 1
category: drill
canonical_instance: drill_train_02
variants:
  - name: body+grip
    designed_on: drill_train_00
    left:
      region: body
      posture: power
      function: hold
      pregrasp: {position: [-0.05927391838, -0.1339729905, 0.1815050061], quaternion: [0.5082193958, -0.505137058, 0.4948461642, 0.4916064199]}
      grasp: {position: [-0.05864155879, -0.03397499019, 0.1814977714], quaternion: [0.5082193958, -0.505137058, 0.4948461642, 0.4916064199]}
      anchor: [-0.058958249, 0.001029158642, 0.2014880008]
    right:
      region: grip
      posture: pistol
      function: trigger
      pregrasp: {position: [-0.1399071058, -0.1359457125, 0.1521433759], quaternion: [0.4146976453, 0.5691536099, 0.5755258185, 0.4157644327]}
      grasp: {position: [-0.140725112, -0.03594988681, 0.1517363011], quaternion: [0.4146976453, 0.5691536099, 0.5755258185, 0.4157644327]}
      anchor: [-0.02203841571, -0.01813647055, 0.1128756485]
  - name: side_handle+grip
    designed_on: drill_train_02
    left:
      region: side_handle
      posture: power
      function: region
      pregrasp: {position: [-0.07713416341, 0.111553357, 0.1682192407], quaternion: [0.7071067812, 1.034014748e-17, 0.7071067812, 2.865342072e-18]}
      grasp: {position: [0.02286583659, 0.111553357, 0.1682192407], quaternion: [0.7071067812, 1.034014748e-17, 0.7071067812, 2.865342072e-18]}
      anchor: [0.05786583659, 0.111553357, 0.1882192407]
    right:
      region: grip
      posture: pistol
      function: trigger
      pregrasp: {position: [-0.1368703689, -0.1358637168, 0.1597379489], quaternion: [0.3979035028, 0.5845278457, 0.5845278457, 0.3979035028]}
      grasp: {position: [-0.1368703689, -0.03586371682, 0.1597379489], quaternion: [0.3979035028, 0.5845278457, 0.5845278457, 0.3979035028]}
      anchor: [-0.02057753022, -0.01886371682, 0.1139015477]
