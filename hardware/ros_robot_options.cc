#include "dualpick/hardware/ros_robot_options.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <stdexcept>

#include "dualpick/util/yaml_fields.h"

namespace dualpick::hardware {
namespace {

using Fields = util::YamlFields;

void readGroup(Fields& f, ControllerGroup& g) {
  f.read("name", g.name);
  f.read("topic", g.topic);
  f.read("joints", g.joints);
}

void readHand(Fields& f, RosHandOptions& h) {
  f.section("controller", [&](Fields& c) { readGroup(c, h.controller); });
  f.read("postures", h.postures);
  f.read("close_time", h.close_time);
  f.read("settle_time", h.settle_time);
  f.read("blocked_error", h.blocked_error);
  f.read("max_effort", h.max_effort);
}

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("'" + field + "' " + what);
}

void validateGroup(const ControllerGroup& g, const std::string& field, std::set<std::string>& seen) {
  require(!g.name.empty(), field + ".name", "must not be empty");
  require(!g.topic.empty(), field + ".topic", "must not be empty");
  require(!g.joints.empty(), field + ".joints", "must not be empty");
  for (const auto& j : g.joints) require(seen.insert(j).second, field + ".joints", "names joint '" + j + "' twice");
}

void validateHand(const RosHandOptions& h, const std::string& field, std::set<std::string>& seen) {
  validateGroup(h.controller, field + ".controller", seen);
  require(h.postures.count("open") == 1, field + ".postures", "must have an 'open' posture");
  for (const auto& [name, fractions] : h.postures)
    for (const auto& [joint, fraction] : fractions) {
      const auto& js = h.controller.joints;
      require(std::find(js.begin(), js.end(), joint) != js.end(), field + ".postures." + name,
              "names joint '" + joint + "', which is not a joint of this hand");
      require(fraction >= 0 && fraction <= 1, field + ".postures." + name + "." + joint, "must be in [0, 1]");
    }
  require(h.close_time > 0, field + ".close_time", "must be > 0");
  require(h.settle_time >= 0, field + ".settle_time", "must be >= 0");
  require(h.blocked_error > 0, field + ".blocked_error", "must be > 0");
  require(h.max_effort > 0, field + ".max_effort", "must be > 0");
}

}  // namespace

std::vector<std::string> RosRobotOptions::bodyJoints() const {
  std::vector<std::string> joints;
  for (const auto& g : groups) joints.insert(joints.end(), g.joints.begin(), g.joints.end());
  return joints;
}

void RosRobotOptions::validate() const {
  require(!urdf.empty(), "urdf", "must not be empty");
  require(!node_name.empty(), "node_name", "must not be empty");
  require(!joint_states_topic.empty(), "joint_states_topic", "must not be empty");
  require(!groups.empty(), "groups", "must not be empty");
  std::set<std::string> seen;
  for (size_t i = 0; i < groups.size(); ++i) validateGroup(groups[i], "groups[" + std::to_string(i) + "]", seen);
  validateHand(left_hand, "left_hand", seen);
  validateHand(right_hand, "right_hand", seen);
  for (const auto* topic : {&camera.color_topic, &camera.depth_topic, &camera.info_topic, &camera.base_frame})
    require(!topic->empty(), "camera", "topics and base_frame must not be empty");
  require(camera.sync_tolerance >= 0, "camera.sync_tolerance", "must be >= 0");
  require(camera.timeout > 0, "camera.timeout", "must be > 0");
  require(camera.tf_timeout >= 0, "camera.tf_timeout", "must be >= 0");
  require(camera.min_depth >= 0 && camera.max_depth > camera.min_depth, "camera.max_depth",
          "must exceed camera.min_depth >= 0");
  const auto& s = safety;
  require(s.max_state_age > 0, "safety.max_state_age", "must be > 0");
  require(s.start_tolerance > 0, "safety.start_tolerance", "must be > 0");
  require(s.tracking_tolerance > 0, "safety.tracking_tolerance", "must be > 0");
  require(s.connection_timeout > 0, "safety.connection_timeout", "must be > 0");
  require(s.sample_dt > 0, "safety.sample_dt", "must be > 0");
  require(s.velocity_margin > 0, "safety.velocity_margin", "must be > 0");
  require(s.acceleration_limit > 0, "safety.acceleration_limit", "must be > 0");
  for (const auto& [joint, limit] : s.acceleration_limits) {
    require(seen.count(joint) == 1, "safety.acceleration_limits." + joint, "names a joint of no group");
    require(limit > 0, "safety.acceleration_limits." + joint, "must be > 0");
  }
  require(s.settle_time >= 0, "safety.settle_time", "must be >= 0");
  require(s.command_lead >= 0, "safety.command_lead", "must be >= 0");
  require(s.subscriber_timeout > 0, "safety.subscriber_timeout", "must be > 0");
  require(s.startup_timeout > 0, "safety.startup_timeout", "must be > 0");
  require(s.monitor_period > 0, "safety.monitor_period", "must be > 0");
}

RosRobotOptions loadRosRobotOptions(const std::string& path) {
  if (!std::ifstream(path)) throw std::runtime_error("ROS options '" + path + "': cannot open file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("ROS options '" + path + "': not valid YAML: " + e.what());
  }
  RosRobotOptions o;
  Fields f(root, "", path, "ROS options");
  f.read("urdf", o.urdf);
  f.read("node_name", o.node_name);
  f.read("joint_states_topic", o.joint_states_topic);
  if (f.has("groups")) o.groups.clear();
  f.list("groups", [&](Fields& g) {
    o.groups.emplace_back();
    readGroup(g, o.groups.back());
  });
  f.section("left_hand", [&](Fields& h) { readHand(h, o.left_hand); });
  f.section("right_hand", [&](Fields& h) { readHand(h, o.right_hand); });
  f.section("camera", [&](Fields& c) {
    c.read("color_topic", o.camera.color_topic);
    c.read("depth_topic", o.camera.depth_topic);
    c.read("info_topic", o.camera.info_topic);
    c.read("base_frame", o.camera.base_frame);
    c.read("camera_frame", o.camera.camera_frame);
    c.read("sync_tolerance", o.camera.sync_tolerance);
    c.read("timeout", o.camera.timeout);
    c.read("tf_timeout", o.camera.tf_timeout);
    c.read("min_depth", o.camera.min_depth);
    c.read("max_depth", o.camera.max_depth);
  });
  f.section("safety", [&](Fields& s) {
    auto& v = o.safety;
    s.read("max_state_age", v.max_state_age);
    s.read("start_tolerance", v.start_tolerance);
    s.read("tracking_tolerance", v.tracking_tolerance);
    s.read("connection_timeout", v.connection_timeout);
    s.read("sample_dt", v.sample_dt);
    s.read("velocity_margin", v.velocity_margin);
    s.read("acceleration_limit", v.acceleration_limit);
    s.read("acceleration_limits", v.acceleration_limits);
    s.read("settle_time", v.settle_time);
    s.read("command_lead", v.command_lead);
    s.read("subscriber_timeout", v.subscriber_timeout);
    s.read("startup_timeout", v.startup_timeout);
    s.read("monitor_period", v.monitor_period);
  });
  f.finish();
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("ROS options '" + path + "': " + e.what());
  }
  return o;
}

}  // namespace dualpick::hardware
