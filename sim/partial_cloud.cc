#include "dualpick/sim/partial_cloud.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dualpick/core/objects/ray_cast.h"
#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/object_mjcf.h"

namespace dualpick::sim {

const char* toString(PartialCloudStatus status) {
  switch (status) {
    case PartialCloudStatus::kOk: return "ok";
    case PartialCloudStatus::kCaptureFailed: return "capture_failed";
    case PartialCloudStatus::kObjectLost: return "object_lost";
  }
  return "unknown";
}

namespace {

constexpr const char* kBodyName = "partial_cloud_object";
constexpr double kLostDistance = 0.05;  // m: moved this far while settling -> not resting where placed

Eigen::Isometry3d bodyPose(const mjModel* m, const mjData* d, int body) {
  (void)m;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const mjtNum* p = d->xpos + 3 * body;
  const mjtNum* q = d->xquat + 4 * body;
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

PartialCloud partialCloud(const objects::ObjectInstance& instance, const PartialCloudOptions& options) {
  if (!(options.crop_margin >= 0.0) || !std::isfinite(options.crop_margin))
    throw std::invalid_argument("partialCloud: crop_margin must be >= 0, got " + num(options.crop_margin));
  if (!(options.settle_time >= 0.0) || !std::isfinite(options.settle_time))
    throw std::invalid_argument("partialCloud: settle_time must be >= 0, got " + num(options.settle_time));
  if (!std::isfinite(options.table_clearance))
    throw std::invalid_argument("partialCloud: table_clearance must be finite");
  if (!options.position_world.allFinite()) throw std::invalid_argument("partialCloud: position_world is not finite");
  if (!std::isfinite(options.yaw)) throw std::invalid_argument("partialCloud: yaw is not finite");
  if (instance.surface.empty())
    throw std::invalid_argument("partialCloud: instance '" + instance.name + "' has no surface");

  // Place the object so that its collision model's lowest point is at position_world.z.
  Eigen::Isometry3d T_world_placed = Eigen::Isometry3d::Identity();
  T_world_placed.linear() = Eigen::AngleAxisd(options.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_world_placed.translation() =
      options.position_world - lowestCollisionPoint(instance) * Eigen::Vector3d::UnitZ();
  const ObjectMjcf mjcf = objectMjcf(instance, kBodyName, T_world_placed);
  MujocoRobot robot(options.sim, mjcf.body, mjcf.assets);
  const int body = mj_name2id(robot.model(), mjOBJ_BODY, kBodyName);
  if (body < 0) throw std::logic_error("partialCloud: object body missing from the model");

  const int steps = static_cast<int>(std::lround(options.settle_time / robot.model()->opt.timestep));
  if (steps > 0) robot.step(steps);

  PartialCloud result;
  result.T_world_base = robot.T_world_base();
  const Eigen::Isometry3d T_world_object = bodyPose(robot.model(), robot.data(), body);
  result.T_base_object = result.T_world_base.inverse() * T_world_object;
  if ((T_world_object.translation() - T_world_placed.translation()).norm() > kLostDistance) {
    result.status = PartialCloudStatus::kObjectLost;
    result.reason = "object moved " + num((T_world_object.translation() - T_world_placed.translation()).norm()) +
                    " m while settling (not resting where placed)";
    return result;
  }

  robot::CaptureRequest depth_only;
  depth_only.colour = false;
  const robot::FrameResult frame = robot.captureRgbd(depth_only);
  if (!frame.ok) {
    result.status = PartialCloudStatus::kCaptureFailed;
    result.reason = frame.reason;
    return result;
  }
  result.frame = frame.frame;
  const robot::RgbdFrame& f = result.frame;
  result.T_base_camera = f.T_base_camera;

  Eigen::AlignedBox3d box = instance.surface.bounds();
  box.min().array() -= options.crop_margin;
  box.max().array() += options.crop_margin;
  const Eigen::Isometry3d T_object_camera = result.T_base_object.inverse() * f.T_base_camera;
  const Eigen::Isometry3d T_world_camera = result.T_world_base * f.T_base_camera;
  const double min_z_world = options.sim.table.height + options.table_clearance;
  for (int v = 0; v < f.intrinsics.height; ++v) {
    for (int u = 0; u < f.intrinsics.width; ++u) {
      const float z = f.depthAt(u, v);
      if (!(z > 0.0f)) continue;
      ++result.valid_pixels;
      const Eigen::Vector3d p_camera = f.intrinsics.backProject(u, v, z);
      const Eigen::Vector3d p_object = T_object_camera * p_camera;
      if (!box.contains(p_object)) continue;
      if (options.sim.table.enabled && (T_world_camera * p_camera).z() < min_z_world) continue;
      result.points_object.push_back(p_object);
      result.points_camera.push_back(p_camera);
    }
  }
  // The object's pixels without depth, inside the image box of its bounding box's corners.
  int u0 = f.intrinsics.width, v0 = f.intrinsics.height, u1 = -1, v1 = -1;
  const Eigen::Isometry3d T_camera_object = T_object_camera.inverse();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p = T_camera_object * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    if (!(p.z() > 1e-3)) {  // the box reaches behind the camera: search the whole image
      u0 = v0 = 0;
      u1 = f.intrinsics.width - 1;
      v1 = f.intrinsics.height - 1;
      break;
    }
    const Eigen::Vector2d uv = f.intrinsics.project(p);
    u0 = std::min(u0, static_cast<int>(std::floor(uv.x())));
    v0 = std::min(v0, static_cast<int>(std::floor(uv.y())));
    u1 = std::max(u1, static_cast<int>(std::ceil(uv.x())));
    v1 = std::max(v1, static_cast<int>(std::ceil(uv.y())));
  }
  u0 = std::max(u0, 0);
  v0 = std::max(v0, 0);
  u1 = std::min(u1, f.intrinsics.width - 1);
  v1 = std::min(v1, f.intrinsics.height - 1);
  const objects::MeshRayCaster caster(instance.surface);
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      if (f.depthAt(u, v) > 0.0f) continue;
      const Eigen::Vector3d direction = T_object_camera.linear() * f.intrinsics.backProject(u, v, 1.0);
      if (caster.intersect(T_object_camera.translation(), direction)) result.depthless_pixels.push_back(v * f.intrinsics.width + u);
    }
  }
  return result;
}

}  // namespace dualpick::sim
