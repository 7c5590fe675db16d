# The watering-can protocol of watering_can_sim.yaml on the two real watering-can meshes of
# ../shared/assets/objects (never copied into the project; the scenario fails naming the file when
# they are absent). The files state no units: the scales are models/objects/README.md's. The
# oyonale can's up and forward axes are found against the shape space (auto_frame); the mandraker
# can fits no frame within the search's 12 mm (19 mm: its handles are not where the shape space
# puts them), so it is refused and its axes are given. Real meshes carry
# no ground-truth grasps or functional regions: the grasps are the transferred ones only and
# functional success equals success. Mass: an empty plastic can.
category: watering_can
meshes:
  - {file: ../../shared/assets/objects/watering_can/mandraker_watering_can.obj, scale: 0.02, up: y, forward: x, mass: 0.6}
  - {file: ../../shared/assets/objects/watering_can/oyonale_watering_can.obj, scale: 0.0075, auto_frame: true, mass: 0.6}
x: 0.95
y: 0.0
yaw_offset: 1.5708
yaws: [0.25, 0.0, -0.25]
yaw_noise: 0.2
protocol: attempts
max_attempts: 4
seed: 1
