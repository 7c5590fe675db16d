# D6.4 §4.2: each test can at yaw +0.25, 0 and -0.25 rad (spout to the robot's left), yaw noise
# uniform +-0.2 rad on the pose given to registration, the arms starting below the table;
# attempts repeated until each orientation succeeds once (at most 4).
category: watering_can
split: test
x: 0.95
y: 0.0
yaw_offset: 1.5708
yaws: [0.25, 0.0, -0.25]
yaw_noise: 0.2
protocol: attempts
max_attempts: 4
seed: 1
