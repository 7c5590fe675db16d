# The watering-can protocol of watering_can_sim.yaml on the two real watering-can meshes of
# ../shared/assets/objects (imported with the settings of models/objects/README.md; never copied
# into the project; the scenario fails naming the file when they are absent). Real meshes carry
# no ground-truth grasps or functional regions: the grasps are the transferred ones only and
# functional success equals success. Mass: an empty plastic can.
category: watering_can
meshes:
  - {file: ../../shared/assets/objects/watering_can/mandraker_watering_can.obj, scale: 0.02, up: y, forward: x, mass: 0.6}
  - {file: ../../shared/assets/objects/watering_can/oyonale_watering_can.obj, scale: 0.0075, up: y, forward: z, mass: 0.6}
x: 0.95
y: 0.0
yaw_offset: 1.5708
yaws: [0.25, 0.0, -0.25]
yaw_noise: 0.2
protocol: attempts
max_attempts: 4
seed: 1
