// freeSpaceViolations (free_space.h): each surface point projected into the depth image.
#include "dualpick/core/perception/free_space.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dualpick::perception {

FreeSpaceResult freeSpaceViolations(const Eigen::MatrixXd& surface_base, const robot::RgbdFrame& frame,
                                    const FreeSpaceOptions& options) {
  const robot::CameraIntrinsics& k = frame.intrinsics;
  if (k.width <= 0 || k.height <= 0 || frame.depth.size() != static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height))
    throw std::invalid_argument("freeSpaceViolations: the frame has " + std::to_string(frame.depth.size()) +
                                " depth pixels for a " + std::to_string(k.width) + " x " + std::to_string(k.height) + " image");
  FreeSpaceResult r;
  if (surface_base.cols() != 3) return r;
  const Eigen::Isometry3d T_camera_base = frame.T_base_camera.inverse();
  for (Eigen::Index i = 0; i < surface_base.rows(); ++i) {
    const Eigen::Vector3d p = T_camera_base * Eigen::Vector3d(surface_base.row(i).transpose());
    if (!(p.z() > 0.0)) continue;
    const Eigen::Vector2d uv = k.project(p);
    // Pixel (u, v) is the ray through (u, v) itself (CameraIntrinsics::backProject).
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
    const float d = frame.depthAt(u, v);
    if (!(d > 0.0f)) continue;
    ++r.points;
    if (d > p.z() + options.margin) ++r.violations;
  }
  return r;
}

}  // namespace dualpick::perception
