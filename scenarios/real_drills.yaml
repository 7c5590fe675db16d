# The drill protocol of drill_sim.yaml on the three real drill meshes of ../shared/assets/objects
# (never copied into the project; the scenario fails naming the file when they are absent). The
# files are in metres; their up and forward axes are found against the drill shape space
# (auto_frame), except the costar drill's: it fits its own frame within 9.3 mm and a frame turned
# 90 degrees within 10.9 mm, confidence 0.149 below the search's 0.15, so it is refused and its
# axes are given. All three are pistol
# drills: the registration chooses the grasp variant from the shape. Real meshes carry no
# ground-truth grasps or functional regions, so the grasps are the transferred ones only and
# functional success equals success.
category: drill
sim_options: worlds/desk_table.yaml
meshes:
  - {file: ../../shared/assets/objects/drill/costar_drill.stl, up: z, forward: x, mass: 1.6}
  - {file: ../../shared/assets/objects/drill/gazebo_cordless_drill.stl, auto_frame: true, mass: 1.6}
  - {file: ../../shared/assets/objects/drill/ycb_035_power_drill.obj, auto_frame: true, mass: 1.6}
x: 0.90
y: 0.0
yaws: [0.25, 0.0, -0.25]
yaw_noise: 0.2
protocol: attempts
max_attempts: 4
seed: 1
# The grip is hidden under the motor body in most views, which leaves the battery more than the
# default 4 cm from the rest of the drill's points: 8 cm keeps it in the detection, which brings
# the transferred grip grasp closer to the true one.
pick:
  cluster_gap: 0.08
