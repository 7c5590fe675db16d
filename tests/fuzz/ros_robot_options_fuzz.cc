// The ROS backend's configuration YAML (hardware/config/centauro_ros.yaml and the users' own).
#include "dualpick/hardware/ros_robot_options.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".yaml");
  dualpick::fuzz::expectNamedError(path, [&] { (void)dualpick::hardware::loadRosRobotOptions(path); });
  return 0;
}
