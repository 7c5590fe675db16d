# A desk-height table (0.72 m; the default world's is 0.80). The chest Kinect v2 sees nothing
# nearer than 0.5 m: on the 0.80 m table a drill's motor body, 0.2 m up at x 0.9, is at
# 0.45-0.5 m depth and comes back as holes, so registration would see only grip and battery.
table:
  height: 0.72
