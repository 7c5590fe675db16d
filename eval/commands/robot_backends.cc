#include "commands/robot_backends.h"

#include <stdexcept>

#include "commands/common.h"
#include "dualpick/sim/mujoco_robot.h"
#ifdef DUALPICK_WITH_ROS
#include "dualpick/hardware/ros_robot.h"
#endif

namespace dualpick::eval {
namespace {

std::unique_ptr<robot::RobotInterface> makeSim(const RobotBackendOptions& o) {
  return std::make_unique<sim::MujocoRobot>(simOptionsFrom(o.sim_options), o.extra_worldbody, o.extra_assets);
}

std::unique_ptr<robot::RobotInterface> makeRos(const RobotBackendOptions& o) {
#ifdef DUALPICK_WITH_ROS
  const hardware::RosRobotOptions options =
      o.ros_config.empty() ? hardware::RosRobotOptions{} : hardware::loadRosRobotOptions(o.ros_config);
  return std::make_unique<hardware::RosRobot>(
      options, kinematics::RobotModel::fromUrdfFile(sim::resolveModelPath(options.urdf)));
#else
  (void)o;
  throw std::runtime_error("backend 'ros': this dualpick was built without ROS (DUALPICK_WITH_ROS=OFF)");
#endif
}

#ifdef DUALPICK_WITH_ROS
constexpr bool kWithRos = true;
#else
constexpr bool kWithRos = false;
#endif

}  // namespace

const std::vector<RobotBackend>& robotBackends() {
  static const std::vector<RobotBackend> list = {
      {"sim", "MuJoCo simulation of Centauro's upper body with its Kinect v2", true, &makeSim},
      {"ros", "the real robot over ROS 1 (ROS_MASTER_URI; topics from --ros-config)", kWithRos, &makeRos},
  };
  return list;
}

std::vector<std::string> robotBackendNames() {
  std::vector<std::string> names;
  for (const auto& b : robotBackends()) names.push_back(b.name);
  return names;
}

std::unique_ptr<robot::RobotInterface> makeRobot(const RobotBackendOptions& options) {
  for (const auto& b : robotBackends())
    if (options.backend == b.name) return b.make(options);
  std::string known;
  for (const auto& name : robotBackendNames()) known += (known.empty() ? "" : ", ") + name;
  throw std::runtime_error("unknown backend '" + options.backend + "' (known: " + known + ")");
}

}  // namespace dualpick::eval
