// The robot backends the dualpick program can run on (a registry: names come from here):
// "sim" (sim::MujocoRobot) and "ros" (hardware::RosRobot, when built with DUALPICK_WITH_ROS).
// Commands take --backend NAME and get a RobotInterface from makeRobot; nothing else in them
// needs to know which one runs. Stateless; thread-safe.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dualpick/robot/robot_interface.h"

namespace dualpick::eval {

struct RobotBackendOptions {
  std::string backend = "sim";
  std::string sim_options;  // sim: SimOptions YAML (defaults when empty)
  std::string extra_worldbody, extra_assets;  // sim: MJCF of the objects
  std::string ros_config;   // ros: RosRobotOptions YAML (Centauro defaults when empty)
};

struct RobotBackend {
  const char* name;
  const char* help;
  bool available;  // false: known, but this build lacks it (makeRobot says why)
  std::unique_ptr<robot::RobotInterface> (*make)(const RobotBackendOptions& options);
};

const std::vector<RobotBackend>& robotBackends();
std::vector<std::string> robotBackendNames();
// Throws std::runtime_error naming an unknown or unavailable backend, or what the backend
// could not load or connect to.
std::unique_ptr<robot::RobotInterface> makeRobot(const RobotBackendOptions& options);

}  // namespace dualpick::eval
