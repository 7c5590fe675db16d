// sensor_msgs/JointState as RosRobot receives it: checked and applied to the measured state.
// A message that is accepted must leave every exposed joint's value finite.
#include <cstdlib>

#include "dualpick/hardware/ros_messages.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> names = {"torso_yaw", "j_arm1_1", "j_arm2_1", "left_hand_index"};
  std::map<std::string, size_t> index_of;
  for (size_t k = 0; k < names.size(); ++k) index_of[names[k]] = k;
  dualpick::fuzz::ByteReader in(data, size);
  sensor_msgs::JointState msg;
  const uint32_t count = in.below(8);
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t pick = in.below(6);  // a known name, a mimic joint or any text
    msg.name.push_back(pick < names.size() ? names[pick] : pick == 4 ? "left_hand_index_mimic" : in.text(12));
  }
  for (auto* values : {&msg.position, &msg.velocity, &msg.effort}) {
    const uint32_t n = in.below(10);
    for (uint32_t i = 0; i < n; ++i) values->push_back(in.take<double>());
  }
  dualpick::hardware::MeasuredJoints joints;
  const auto result = dualpick::hardware::applyJointState(msg, names, index_of, joints);
  if (result.ok()) {
    if (joints.q.size() != static_cast<Eigen::Index>(names.size()) || !joints.q.allFinite() ||
        !joints.qd.allFinite() || !joints.effort.allFinite())
      std::abort();
  } else if (joints.q.size() != 0 || result.reason.empty()) {
    std::abort();  // a rejected message touches nothing, and says why
  }
  return 0;
}
