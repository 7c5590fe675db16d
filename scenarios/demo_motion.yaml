# The foundation demo's dual-arm motion, fixed so that the demo runs without the trajectory
# optimiser: joint waypoints of torso-less arms, left j_arm1_1..7 then right j_arm2_1..7.
#
# reach: from the default home pose (hands under the table top) to DESIGN.md's table1 start
#   (hands at (0.95, +-0.20, 0.20) m in the pelvis frame). The middle waypoints were found once,
#   offline, by a throwaway RRT-Connect over this model with every robot/table contact counted
#   inside a 2.5 cm margin, then shortcut; the straight joint-space line collides (the hands
#   cross, or a forearm meets the pelvis), which is the point of the seed's experiment.
# lift: table1's goal, both hands 0.30 m higher with their relative pose kept.
joints: [j_arm1_1, j_arm1_2, j_arm1_3, j_arm1_4, j_arm1_5, j_arm1_6, j_arm1_7,
         j_arm2_1, j_arm2_2, j_arm2_3, j_arm2_4, j_arm2_5, j_arm2_6, j_arm2_7]
reach:
  - [0.35, -0.43, 1.29, -0.77, -1.68, -1.13, -0.04, -0.35, 0.43, -1.29, 0.77, 1.68, 1.13, 0.04]
  - [0.348, -1.362, 1.268, -1.098, 0.3327, -0.2477, 0.9162, -0.5934, 1.313, -0.9409, 0.8052, 1.028, -0.1838, -1.157]
  - [0.273, -1.595, 1.288, -1.271, -0.006698, -0.4655, 1.014, 0.1501, 1.768, 0.1341, 0.6514, 0.5105, -0.2528, -0.9544]
  - [0.4167, -2.008, 1.297, -1.194, 0.4168, -0.505, 0.9833, 0.7225, 1.702, 0.3178, 0.872, -0.3681, -0.04932, -0.4839]
  - [0.3115, -2.107, 0.9905, -1.286, 0.2031, -0.0009298, 1.222, 0.2454, 1.791, 1.159, 0.9933, -1.558, 0.3193, -0.5895]
  - [-0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485, 0.0841, 0.6598, 0.0445, 1.7198, -0.5771, -0.6331, 1.1797]
lift:
  - [-0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485, 0.0841, 0.6598, 0.0445, 1.7198, -0.5771, -0.6331, 1.1797]
  - [-0.9931, -1.3829, 0.5018, -1.9095, -0.3108, 1.2286, -1.0901, -0.7034, 1.9506, 0.8905, 1.8602, 0.3885, -0.9870, 1.5166]
