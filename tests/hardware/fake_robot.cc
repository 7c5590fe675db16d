// fake_robot: a stand-in for Centauro's ROS 1 drivers, for the RosRobot tests. It subscribes
// the controller command topics of a RosRobotOptions file, integrates the commanded
// trajectories into joint states (200 Hz, optionally through a first-order lag), and publishes
// Kinect frames rendered from the MuJoCo simulation in the commanded configuration with their
// camera_info and the base -> camera TF. Faults on request: --fault silent|stale|wrong_count|nan|die|frame_size,
// from the start (--fault-after -1) or S seconds after the first torso/arm command.
// With --object NAME (a generated instance) the object stands on the table at --x/--y/--yaw and
// the node runs the MuJoCo physics instead: the commands become the servos' references, the
// fingers stop on what they close on, and the joint states are the simulated ones (kept in
// step with the wall clock); --object-report FILE gets the object's rest and highest height
// (the truth a pick trial over ROS cannot see) when the node stops.
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_broadcaster.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <fstream>
#include <memory>
#include <thread>

#include <mujoco/mujoco.h>

#include "dualpick/core/objects/categories.h"
#include "dualpick/hardware/ros_robot_options.h"
#include "dualpick/robot/joint_trajectory.h"
#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/pick_check.h"

namespace {

using dualpick::robot::JointTrajectory;

struct Motion {
  JointTrajectory trajectory;
  std::vector<size_t> index;  // into the state vector
  double start = 0.0;         // ROS time of t = 0
};

struct State {
  std::mutex mutex;
  std::vector<std::string> names;
  std::map<std::string, size_t> index_of;
  Eigen::VectorXd q, target;
  std::map<std::string, Motion> motions;  // per controller topic
  double first_arm_command = -1.0;        // ROS time, -1 before any
};

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

// JointTrajectoryController semantics: an empty trajectory holds; a first point after t = 0
// starts from the current position; stamp 0 means now.
void onCommand(State& s, const std::string& topic, bool arm, const trajectory_msgs::JointTrajectoryConstPtr& msg) {
  std::lock_guard<std::mutex> lock(s.mutex);
  const double now = ros::Time::now().toSec();
  if (arm && s.first_arm_command < 0) s.first_arm_command = now;
  if (msg->points.empty()) {
    s.motions.erase(topic);
    for (const auto& name : msg->joint_names)
      if (s.index_of.count(name)) s.target[static_cast<Eigen::Index>(s.index_of[name])] = s.q[static_cast<Eigen::Index>(s.index_of[name])];
    return;
  }
  Motion m;
  m.trajectory.joint_names = msg->joint_names;
  for (const auto& name : msg->joint_names) {
    if (!s.index_of.count(name)) {
      std::cerr << "fake_robot: command on '" << topic << "' names unknown joint '" << name << "'\n";
      return;
    }
    m.index.push_back(s.index_of[name]);
  }
  const auto n = static_cast<Eigen::Index>(m.index.size());
  bool velocities = true;
  for (const auto& p : msg->points) velocities = velocities && p.velocities.size() == m.index.size();
  if (msg->points.front().time_from_start.toSec() > 0) {
    Eigen::VectorXd q0(n);
    for (Eigen::Index i = 0; i < n; ++i) q0[i] = s.q[static_cast<Eigen::Index>(m.index[static_cast<size_t>(i)])];
    m.trajectory.times.push_back(0.0);
    m.trajectory.positions.push_back(q0);
    if (velocities) m.trajectory.velocities.push_back(Eigen::VectorXd::Zero(n));
  }
  for (const auto& p : msg->points) {
    if (p.positions.size() != m.index.size()) {
      std::cerr << "fake_robot: command on '" << topic << "' has a point of the wrong size\n";
      return;
    }
    m.trajectory.times.push_back(p.time_from_start.toSec());
    m.trajectory.positions.push_back(Eigen::Map<const Eigen::VectorXd>(p.positions.data(), n));
    if (velocities) m.trajectory.velocities.push_back(Eigen::Map<const Eigen::VectorXd>(p.velocities.data(), n));
  }
  try {
    m.trajectory.validate();
  } catch (const std::exception& e) {
    std::cerr << "fake_robot: command on '" << topic << "' rejected: " << e.what() << "\n";
    return;
  }
  m.start = msg->header.stamp.isZero() ? now : msg->header.stamp.toSec();
  s.motions[topic] = std::move(m);
}

constexpr const char* kObjectBody = "target";

// The generated instance of that name, from any category's train or test split.
dualpick::objects::ObjectInstance findInstance(const std::string& name) {
  for (const auto& c : dualpick::objects::categories())
    for (const auto split : {dualpick::objects::Split::kTrain, dualpick::objects::Split::kTest})
      for (auto& o : dualpick::objects::generateSplit(c, dualpick::objects::GenerateOptions{}, split))
        if (o.name == name) return o;
  throw std::runtime_error("--object: no generated instance is named '" + name + "'");
}

// The measured positions of `names` in the simulation (body joints and both hands' actuated ones).
void readSimulated(const dualpick::sim::MujocoRobot& sim, const std::vector<std::string>& names, Eigen::VectorXd& q) {
  const auto state = sim.jointState();
  const auto left = sim.handState(dualpick::robot::Arm::kLeft), right = sim.handState(dualpick::robot::Arm::kRight);
  auto take = [&](const std::vector<std::string>& from, const Eigen::VectorXd& values) {
    for (size_t i = 0; i < names.size(); ++i) {
      const auto it = std::find(from.begin(), from.end(), names[i]);
      if (it != from.end()) q[static_cast<Eigen::Index>(i)] = values[it - from.begin()];
    }
  };
  take(state.names, state.position);
  take(left.names, left.position);
  take(right.names, right.position);
}

}  // namespace

int main(int argc, char** argv) {
  setenv("MUJOCO_GL", "osmesa", 0);
  CLI::App app{"fake Centauro for the RosRobot tests"};
  std::string config, fault = "none";
  double fault_after = -1.0, rate = 200.0, camera_rate = 5.0, lag = 0.01, stale_by = 1.0;
  bool camera = true;
  std::string object, sim_options_file, object_report;
  double object_x = 0.9, object_y = 0.0, object_yaw = 0.0;
  app.add_option("--object", object, "a generated instance on the table; runs the physics");
  app.add_option("--x", object_x, "m, world x of the object's origin");
  app.add_option("--y", object_y, "m, world y of the object's origin");
  app.add_option("--yaw", object_yaw, "rad, the object's yaw");
  app.add_option("--sim-options", sim_options_file, "SimOptions YAML of the world (table, physics)");
  app.add_option("--object-report", object_report, "write the object's rest and highest z (JSON) on exit");
  app.add_option("--config", config, "RosRobotOptions YAML (defaults when absent)");
  app.add_option("--fault", fault, "none|silent|stale|wrong_count|nan|die|frame_size (depth one pixel narrower)")
      ->check(CLI::IsMember({"none", "silent", "stale", "wrong_count", "nan", "die", "frame_size"}));
  app.add_option("--fault-after", fault_after, "s after the first arm command; < 0: from the start");
  app.add_option("--rate", rate, "joint state rate, Hz")->check(CLI::PositiveNumber);
  app.add_option("--camera-rate", camera_rate, "Kinect frame rate, Hz")->check(CLI::PositiveNumber);
  app.add_option("--lag", lag, "s, time constant of the joints following their command (0: exact)");
  app.add_option("--stale-by", stale_by, "s subtracted from stamps under --fault stale");
  app.add_flag("!--no-camera", camera, "publish no Kinect frames");
  CLI11_PARSE(app, argc, argv);

  const dualpick::hardware::RosRobotOptions options =
      config.empty() ? dualpick::hardware::RosRobotOptions{} : dualpick::hardware::loadRosRobotOptions(config);
  dualpick::sim::SimOptions sim_options =
      sim_options_file.empty() ? dualpick::sim::SimOptions{} : dualpick::sim::loadSimOptions(sim_options_file);
  sim_options.urdf = options.urdf;
  const bool physics = !object.empty();
  std::unique_ptr<dualpick::sim::MujocoRobot> sim_owner, view_owner;
  if (physics) {
    const dualpick::objects::ObjectInstance o = findInstance(object);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(object_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(object_x, object_y, sim_options.table.height - dualpick::sim::lowestCollisionPoint(o));
    const dualpick::sim::ObjectMjcf mjcf = dualpick::sim::objectMjcf(o, kObjectBody, T);
    sim_owner = std::make_unique<dualpick::sim::MujocoRobot>(sim_options, mjcf.body, mjcf.assets);
    // The renderer draws a copy of the simulated state, so the stepping (and the joint states)
    // never wait for a frame.
    view_owner = std::make_unique<dualpick::sim::MujocoRobot>(sim_options, mjcf.body, mjcf.assets);
    sim_owner->step(static_cast<int>(std::lround(0.3 / sim_owner->model()->opt.timestep)));  // settle
  } else {
    sim_owner = std::make_unique<dualpick::sim::MujocoRobot>(sim_options);
  }
  dualpick::sim::MujocoRobot& sim = *sim_owner;

  std::mutex sim_mutex;  // physics: the stepping and the renderer share the simulation
  const double rest_z = physics ? dualpick::sim::bodyPose(sim, kObjectBody).translation().z() : 0.0;
  double highest_z = rest_z;

  ros::init(argc, argv, "fake_robot", ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  ros::NodeHandle nh;

  State s;
  s.names = options.bodyJoints();
  for (const auto* h : {&options.left_hand, &options.right_hand})
    s.names.insert(s.names.end(), h->controller.joints.begin(), h->controller.joints.end());
  s.q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.names.size()));
  for (size_t i = 0; i < s.names.size(); ++i) s.index_of[s.names[i]] = i;
  readSimulated(sim, s.names, s.q);
  s.target = s.q;

  std::vector<ros::Subscriber> subs;
  auto subscribe = [&](const std::string& topic, bool arm) {
    subs.push_back(nh.subscribe<trajectory_msgs::JointTrajectory>(
        topic, 10, [&s, topic, arm](const trajectory_msgs::JointTrajectoryConstPtr& msg) { onCommand(s, topic, arm, msg); }));
  };
  for (const auto& g : options.groups) subscribe(g.topic, true);
  subscribe(options.left_hand.controller.topic, false);
  subscribe(options.right_hand.controller.topic, false);
  ros::Publisher state_pub = nh.advertise<sensor_msgs::JointState>(options.joint_states_topic, 20);
  ros::Publisher color_pub = nh.advertise<sensor_msgs::Image>(options.camera.color_topic, 2);
  ros::Publisher depth_pub = nh.advertise<sensor_msgs::Image>(options.camera.depth_topic, 2);
  ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>(options.camera.info_topic, 2);
  tf2_ros::TransformBroadcaster tf;
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // Whether the fault is active now (ROS time).
  auto faulty = [&](double now) {
    if (fault == "none") return false;
    if (fault_after < 0) return true;
    std::lock_guard<std::mutex> lock(s.mutex);
    return s.first_arm_command >= 0 && now >= s.first_arm_command + fault_after;
  };

  std::thread renderer;
  if (camera)
    renderer = std::thread([&] {
      const std::vector<std::string> names = s.names;
      const std::string frame_id = sim_options.kinect_frame;
      ros::WallRate r(camera_rate);
      while (!g_stop && ros::ok()) {
        const ros::Time stamp = ros::Time::now();
        const bool fault_now = faulty(stamp.toSec());
        if (fault_now && fault == "silent") {
          r.sleep();
          continue;
        }
        dualpick::robot::FrameResult result;
        if (physics) {
          dualpick::sim::MujocoRobot& view = *view_owner;
          {
            std::lock_guard<std::mutex> lock(sim_mutex);
            mju_copy(view.mutableData()->qpos, sim.data()->qpos, sim.model()->nq);
          }
          mj_kinematics(view.model(), view.mutableData());
          result = view.captureRgbd();
        } else {
          Eigen::VectorXd q;
          {
            std::lock_guard<std::mutex> lock(s.mutex);
            q = s.q;
          }
          sim.teleport(names, q);
          result = sim.captureRgbd();
        }
        if (!result.ok) {
          std::cerr << "fake_robot: render failed: " << result.reason << "\n";
          break;
        }
        const auto& f = result.frame;
        geometry_msgs::TransformStamped t;
        t.header.stamp = stamp;
        t.header.frame_id = options.camera.base_frame;
        t.child_frame_id = frame_id;
        const Eigen::Quaterniond rot(f.T_base_camera.linear());
        t.transform.rotation.w = rot.w();
        t.transform.rotation.x = rot.x();
        t.transform.rotation.y = rot.y();
        t.transform.rotation.z = rot.z();
        t.transform.translation.x = f.T_base_camera.translation().x();
        t.transform.translation.y = f.T_base_camera.translation().y();
        t.transform.translation.z = f.T_base_camera.translation().z();
        tf.sendTransform(t);
        const auto w = static_cast<uint32_t>(f.intrinsics.width), h = static_cast<uint32_t>(f.intrinsics.height);
        sensor_msgs::Image color, depth;  // as iai_kinect2: bgr8 colour, 16UC1 depth in mm
        color.header.stamp = depth.header.stamp = stamp;
        color.header.frame_id = depth.header.frame_id = frame_id;
        color.width = depth.width = w;
        color.height = depth.height = h;
        color.encoding = "bgr8";
        color.step = 3 * w;
        color.data.resize(static_cast<size_t>(3) * w * h);
        for (size_t p = 0; p < static_cast<size_t>(w) * h; ++p)
          for (int c = 0; c < 3; ++c) color.data[3 * p + static_cast<size_t>(c)] = f.rgb[3 * p + static_cast<size_t>(2 - c)];
        depth.encoding = "16UC1";
        depth.step = 2 * w;
        depth.data.resize(static_cast<size_t>(2) * w * h);
        for (size_t p = 0; p < static_cast<size_t>(w) * h; ++p) {
          const auto mm = static_cast<uint16_t>(std::lround(1000.0 * f.depth[p]));
          std::memcpy(&depth.data[2 * p], &mm, 2);
        }
        sensor_msgs::CameraInfo info;
        info.header = depth.header;
        info.width = w;
        info.height = h;
        info.distortion_model = "plumb_bob";
        info.D.assign(5, 0.0);
        info.K = {f.intrinsics.fx, 0, f.intrinsics.cx, 0, f.intrinsics.fy, f.intrinsics.cy, 0, 0, 1};
        info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        info.P = {f.intrinsics.fx, 0, f.intrinsics.cx, 0, 0, f.intrinsics.fy, f.intrinsics.cy, 0, 0, 0, 1, 0};
        if (fault_now && fault == "frame_size") {  // a mismatched image: same data, a narrower header
          depth.width -= 1;
          depth.step -= 2;
        }
        color_pub.publish(color);
        depth_pub.publish(depth);
        info_pub.publish(info);
        r.sleep();
      }
    });

  std::cout << "fake_robot: ready, " << s.names.size() << " joints, fault " << fault << std::endl;
  ros::WallRate r(rate);
  const double dt = 1.0 / rate;
  const auto physics_start = std::chrono::steady_clock::now();
  long long steps_done = 0;
  while (!g_stop && ros::ok()) {
    const double now = ros::Time::now().toSec();
    const bool fault_now = faulty(now);
    if (fault_now && fault == "die") std::_Exit(3);  // as abrupt as a crash
    sensor_msgs::JointState msg;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      for (auto it = s.motions.begin(); it != s.motions.end();) {
        const Motion& m = it->second;
        const double t = now - m.start;
        if (t >= 0) {
          const Eigen::VectorXd q = m.trajectory.positionAt(t);
          for (size_t i = 0; i < m.index.size(); ++i) s.target[static_cast<Eigen::Index>(m.index[i])] = q[static_cast<Eigen::Index>(i)];
        }
        it = t > m.trajectory.duration() ? s.motions.erase(it) : std::next(it);
      }
      if (physics) {
        // The references go to the servos; the simulation catches up with the wall clock.
        std::lock_guard<std::mutex> sim_lock(sim_mutex);
        sim.setTargets(s.names, s.target);
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - physics_start).count();
        const auto due = static_cast<long long>(elapsed / sim.model()->opt.timestep);
        if (due > steps_done) sim.step(static_cast<int>(due - steps_done));
        steps_done = std::max(steps_done, due);
        readSimulated(sim, s.names, s.q);
        highest_z = std::max(highest_z, dualpick::sim::bodyPose(sim, kObjectBody).translation().z());
      } else {
        const double alpha = lag > 0 ? std::min(1.0, dt / lag) : 1.0;
        s.q += alpha * (s.target - s.q);
      }
      msg.name = s.names;
      msg.position.assign(s.q.data(), s.q.data() + s.q.size());
    }
    msg.velocity.assign(msg.name.size(), 0.0);
    msg.effort.assign(msg.name.size(), 0.0);
    msg.header.stamp = ros::Time(now);
    if (fault_now) {
      if (fault == "stale") msg.header.stamp = ros::Time(now - stale_by);
      if (fault == "wrong_count") msg.position.pop_back();
      if (fault == "nan") msg.position[2] = std::numeric_limits<double>::quiet_NaN();
    }
    if (!(fault_now && fault == "silent")) state_pub.publish(msg);
    r.sleep();
  }
  g_stop = true;
  if (renderer.joinable()) renderer.join();
  if (physics && !object_report.empty()) {
    std::ofstream report(object_report);
    report << "{\"instance\": \"" << object << "\", \"rest_z\": " << rest_z << ", \"highest_z\": " << highest_z
           << ", \"final_z\": " << dualpick::sim::bodyPose(sim, kObjectBody).translation().z() << "}\n";
  }
  spinner.stop();
  ros::shutdown();
  return 0;
}
