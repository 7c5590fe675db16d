// RgbdFrame: one time-stamped, registered colour + depth image with its intrinsics and the
// camera pose in the robot base frame. A plain value; copy freely.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace dualpick::robot {

// Pinhole intrinsics of the depth camera (colour is registered to it: same size and model).
struct CameraIntrinsics {
  int width = 512;
  int height = 424;
  double fx = 365.456;
  double fy = 365.456;
  double cx = 254.878;
  double cy = 205.395;
  double min_depth = 0.5;  // m; closer returns are invalid
  double max_depth = 4.5;  // m; farther returns are invalid

  // Pixel (u right, v down) of a point in the optical frame (z forward); z must be > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_camera) const {
    return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
  }
  // Point in the optical frame seen at pixel centre (u, v) with depth z (along the optical axis).
  Eigen::Vector3d backProject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
};

struct RgbdFrame {
  double stamp = 0.0;  // s, robot time
  CameraIntrinsics intrinsics;
  // Optical frame: z along the view direction, x right, y down in the image.
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes a pixel, row 0 at the top
  std::vector<float> depth;       // row-major metres along the optical axis; 0 = invalid

  float depthAt(int u, int v) const { return depth[static_cast<size_t>(v) * intrinsics.width + u]; }
};

}  // namespace dualpick::robot
