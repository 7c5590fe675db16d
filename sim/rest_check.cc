#include "dualpick/sim/rest_check.h"

#include <cmath>
#include <stdexcept>

#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/object_mjcf.h"

namespace dualpick::sim {
namespace {

struct Pose {
  Eigen::Vector3d com;
  Eigen::Quaterniond q;
  Eigen::Vector3d origin;
};

Pose bodyPose(const mjModel* m, const mjData* d, int body) {
  Pose p;
  p.com = Eigen::Vector3d(d->xipos[3 * body], d->xipos[3 * body + 1], d->xipos[3 * body + 2]);
  p.origin = Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  p.q = Eigen::Quaterniond(d->xquat[4 * body], d->xquat[4 * body + 1], d->xquat[4 * body + 2], d->xquat[4 * body + 3]);
  (void)m;
  return p;
}

}  // namespace

RestResult checkRestsOnTable(const objects::ObjectInstance& instance, const SimOptions& sim,
                             const RestCheckOptions& options) {
  if (!(options.settle >= 0.0) || !(options.hold > 0.0)) {
    throw std::invalid_argument("rest check: settle must be >= 0 and hold > 0");
  }
  const double top = sim.table.height;
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
  T_world_object.linear() = Eigen::AngleAxisd(options.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_world_object.translation() =
      Eigen::Vector3d(options.x, options.y, top + options.clearance - lowestCollisionPoint(instance));
  const std::string name = "rest_object";
  const ObjectMjcf mjcf = objectMjcf(instance, name, T_world_object);
  std::unique_ptr<MujocoRobot> robot;
  try {
    robot = std::make_unique<MujocoRobot>(sim, mjcf.body, mjcf.assets);
  } catch (const std::exception& e) {
    throw std::runtime_error("rest check of object '" + instance.name + "': " + e.what());
  }
  const mjModel* m = robot->model();
  const int body = requireId(m, mjOBJ_BODY, name);
  const double dt = m->opt.timestep;

  const Pose start = bodyPose(m, robot->data(), body);
  robot->step(static_cast<int>(std::lround(options.settle / dt)));
  const Pose settled = bodyPose(m, robot->data(), body);
  robot->step(static_cast<int>(std::lround(options.hold / dt)));
  const Pose end = bodyPose(m, robot->data(), body);

  RestResult r;
  r.drift = (end.com - settled.com).norm();
  r.tilt = end.q.angularDistance(settled.q);
  r.drop = start.com.z() - settled.com.z();
  r.height = end.origin.z() - top;
  const bool on_table = end.com.z() > top && end.com.x() > sim.table.front_x &&
                        end.com.x() < sim.table.front_x + sim.table.depth && std::abs(end.com.y()) < 0.5 * sim.table.width;
  if (!end.com.allFinite()) {
    r.reason = "the simulation diverged";
  } else if (!on_table) {
    r.reason = "the object left the table";
  } else if (r.drift >= options.max_drift) {
    r.reason = "drift " + std::to_string(r.drift) + " m over " + std::to_string(options.hold) + " s exceeds " +
               std::to_string(options.max_drift) + " m";
  } else if (r.tilt >= options.max_tilt) {
    r.reason = "tilt " + std::to_string(r.tilt) + " rad exceeds " + std::to_string(options.max_tilt) + " rad";
  }
  r.ok = r.reason.empty();
  return r;
}

RestResult checkRestsOnTable(const objects::ObjectInstance& instance, const SimOptions& sim, double settle,
                             double hold) {
  RestCheckOptions options;
  options.settle = settle;
  options.hold = hold;
  return checkRestsOnTable(instance, sim, options);
}

}  // namespace dualpick::sim
