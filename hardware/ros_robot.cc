#include "dualpick/hardware/ros_robot.h"

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "dualpick/hardware/ros_messages.h"
#include "dualpick/hardware/trajectory_safety.h"

namespace dualpick::hardware {

using robot::Arm;
using robot::ExecutionResult;
using robot::ExecutionStatus;
using robot::HandResult;
using robot::HandStatus;
using Clock = std::chrono::steady_clock;

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

using SyncPolicy =
    message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::Image, sensor_msgs::CameraInfo>;

}  // namespace

struct RosRobot::Impl {
  RosRobotOptions options;
  kinematics::RobotModel model;
  std::vector<std::string> names;  // body joints, then left hand, then right hand
  size_t body_count = 0;
  std::map<std::string, size_t> index_of;
  Eigen::VectorXd lower, upper, velocity_limit;
  JointLimits body_limits;

  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> nh;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  ros::Subscriber state_sub;
  std::vector<ros::Publisher> group_pubs;
  ros::Publisher hand_pubs[2];
  std::unique_ptr<message_filters::Subscriber<sensor_msgs::Image>> color_sub, depth_sub;
  std::unique_ptr<message_filters::Subscriber<sensor_msgs::CameraInfo>> info_sub;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener;

  // Written by the spinner thread, read by the caller: everything below under `mutex`.
  mutable std::mutex mutex;
  std::condition_variable cv;
  bool have_state = false;
  double state_stamp = 0.0;       // header stamp, ROS time
  double state_arrival = 0.0;     // ROS time it arrived: arrival - stamp is its age on arrival
  Clock::time_point received;     // when the last valid state arrived (steady clock)
  MeasuredJoints measured;        // per `names`
  long state_count = 0;
  std::string message_error;
  long error_count = 0;
  bool last_message_bad = false;  // the latest joint-state message was rejected
  sensor_msgs::ImageConstPtr color, depth;
  sensor_msgs::CameraInfoConstPtr info;
  long frame_count = 0;
  bool blocked[2] = {false, false};  // the hand's last close stopped short (contact)

  Impl(const RosRobotOptions& o, kinematics::RobotModel m) : options(o), model(std::move(m)) {}

  const RosHandOptions& hand(Arm arm) const { return arm == Arm::kLeft ? options.left_hand : options.right_hand; }
  static int side(Arm arm) { return arm == Arm::kLeft ? 0 : 1; }

  void onState(const sensor_msgs::JointStateConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    const SafetyResult check = applyJointState(*msg, names, index_of, measured);
    if (!check.ok()) {
      message_error = "joint state on '" + options.joint_states_topic + "' rejected: " + check.reason;
      ++error_count;
      last_message_bad = true;
      cv.notify_all();
      return;
    }
    state_stamp = msg->header.stamp.toSec();
    state_arrival = ros::Time::now().toSec();
    received = Clock::now();
    have_state = true;
    last_message_bad = false;
    ++state_count;
    cv.notify_all();
  }

  void onFrame(const sensor_msgs::ImageConstPtr& c, const sensor_msgs::ImageConstPtr& d,
               const sensor_msgs::CameraInfoConstPtr& i) {
    std::lock_guard<std::mutex> lock(mutex);
    color = c;
    depth = d;
    info = i;
    ++frame_count;
    cv.notify_all();
  }

  // Empty when the latest state is valid, arrived within max_age and was at most max_age old
  // then (its stamp); else why not. Silence and stale stamps are told apart.
  std::string stateProblem(double max_age) const {
    if (last_message_bad) return message_error;
    if (!have_state) return "no joint state received on '" + options.joint_states_topic + "'";
    const double arrival_age = seconds(Clock::now() - received);
    if (arrival_age > max_age)
      return "no joint state on '" + options.joint_states_topic + "' for " + num(arrival_age) + " s (limit " +
             num(max_age) + " s)";
    const SafetyResult fresh = checkStateFresh(state_stamp, state_arrival, max_age);
    if (!fresh.ok()) return "stale joint states on '" + options.joint_states_topic + "': " + fresh.reason;
    return "";
  }

  // Waits until each publisher has a subscriber; empty, or the topic that has none.
  std::string waitForSubscribers(const std::vector<const ros::Publisher*>& pubs) const {
    const auto deadline = Clock::now() + std::chrono::duration<double>(options.safety.subscriber_timeout);
    for (const ros::Publisher* p : pubs)
      while (p->getNumSubscribers() == 0) {
        if (Clock::now() > deadline || !ros::ok())
          return "no controller subscribes to '" + p->getTopic() + "' (waited " +
                 num(options.safety.subscriber_timeout) + " s)";
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    return "";
  }

  // An empty trajectory: a JointTrajectoryController stops and holds where it is.
  void hold(const std::vector<size_t>& groups) {
    for (const size_t g : groups) {
      trajectory_msgs::JointTrajectory stop;
      stop.joint_names = options.groups[g].joints;
      group_pubs[g].publish(stop);
    }
  }
};

RosRobot::RosRobot(const RosRobotOptions& options, kinematics::RobotModel model)
    : impl_(std::make_unique<Impl>(options, std::move(model))) {
  Impl& m = *impl_;
  try {
    m.options.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("ROS options: ") + e.what());
  }
  m.names = m.options.bodyJoints();
  m.body_count = m.names.size();
  for (const auto* h : {&m.options.left_hand, &m.options.right_hand})
    m.names.insert(m.names.end(), h->controller.joints.begin(), h->controller.joints.end());
  const auto n = static_cast<Eigen::Index>(m.names.size());
  m.lower.resize(n);
  m.upper.resize(n);
  m.velocity_limit.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::string& name = m.names[static_cast<size_t>(k)];
    if (!m.model.hasJoint(name))
      throw std::runtime_error("ROS options: joint '" + name + "' is not in the robot model '" + m.model.source() + "'");
    const auto& joint = m.model.joints()[m.model.jointIndex(name)];
    if (!joint.movable() || joint.mimic)
      throw std::runtime_error("ROS options: joint '" + name + "' is fixed or a mimic joint in '" + m.model.source() + "'");
    m.lower[k] = joint.lower;
    m.upper[k] = joint.upper;
    m.velocity_limit[k] = joint.velocity;
    m.index_of[name] = static_cast<size_t>(k);
  }
  const auto nb = static_cast<Eigen::Index>(m.body_count);
  m.body_limits.names.assign(m.names.begin(), m.names.begin() + nb);
  m.body_limits.lower = m.lower.head(nb);
  m.body_limits.upper = m.upper.head(nb);
  m.body_limits.velocity = m.velocity_limit.head(nb);
  m.body_limits.acceleration = Eigen::VectorXd::Constant(nb, m.options.safety.acceleration_limit);
  for (Eigen::Index k = 0; k < nb; ++k) {
    const auto it = m.options.safety.acceleration_limits.find(m.names[static_cast<size_t>(k)]);
    if (it != m.options.safety.acceleration_limits.end()) m.body_limits.acceleration[k] = it->second;
  }

  if (!ros::isInitialized()) {
    int argc = 0;
    // One node per process, named uniquely; no SIGINT handler (the program owns its signals).
    ros::init(argc, nullptr, m.options.node_name,
              ros::init_options::NoSigintHandler | ros::init_options::AnonymousName | ros::init_options::NoRosout);
  }
  if (!ros::master::check())
    throw std::runtime_error("no ROS master at '" + ros::master::getURI() + "' (set ROS_MASTER_URI)");
  // Started by hand, the node outlives its NodeHandles: several RosRobots may come and go.
  if (!ros::isStarted()) ros::start();
  m.nh = std::make_unique<ros::NodeHandle>();
  m.nh->setCallbackQueue(&m.queue);
  m.state_sub = m.nh->subscribe<sensor_msgs::JointState>(m.options.joint_states_topic, 20, &Impl::onState, &m,
                                                          ros::TransportHints().tcpNoDelay());
  for (const auto& g : m.options.groups)
    m.group_pubs.push_back(m.nh->advertise<trajectory_msgs::JointTrajectory>(g.topic, 4));
  m.hand_pubs[0] = m.nh->advertise<trajectory_msgs::JointTrajectory>(m.options.left_hand.controller.topic, 4);
  m.hand_pubs[1] = m.nh->advertise<trajectory_msgs::JointTrajectory>(m.options.right_hand.controller.topic, 4);
  const auto& cam = m.options.camera;
  m.color_sub = std::make_unique<message_filters::Subscriber<sensor_msgs::Image>>(*m.nh, cam.color_topic, 2);
  m.depth_sub = std::make_unique<message_filters::Subscriber<sensor_msgs::Image>>(*m.nh, cam.depth_topic, 2);
  m.info_sub = std::make_unique<message_filters::Subscriber<sensor_msgs::CameraInfo>>(*m.nh, cam.info_topic, 2);
  m.sync = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(SyncPolicy(10), *m.color_sub, *m.depth_sub,
                                                                         *m.info_sub);
  m.sync->setMaxIntervalDuration(ros::Duration(cam.sync_tolerance));
  m.sync->registerCallback(&Impl::onFrame, &m);
  m.tf_buffer = std::make_unique<tf2_ros::Buffer>(ros::Duration(10.0));
  m.tf_listener = std::make_unique<tf2_ros::TransformListener>(*m.tf_buffer, *m.nh, true);
  m.spinner = std::make_unique<ros::AsyncSpinner>(1, &m.queue);
  m.spinner->start();

  std::unique_lock<std::mutex> lock(m.mutex);
  // A stream of nothing but malformed messages is an answer too: give up on it early.
  constexpr long kMalformedBeforeGivingUp = 20;
  const bool got = m.cv.wait_for(lock, std::chrono::duration<double>(m.options.safety.startup_timeout), [&] {
    return m.have_state || m.error_count >= kMalformedBeforeGivingUp;
  });
  if (!got || !m.have_state) {
    const std::string why = m.error_count > 0 ? ": " + std::to_string(m.error_count) + " messages rejected, the last: " + m.message_error
                                              : " (no message at all; is the robot or its state publisher running?)";
    lock.unlock();
    m.spinner->stop();
    throw std::runtime_error("no valid joint state on '" + m.options.joint_states_topic + "'" +
                             (got ? "" : " within " + num(m.options.safety.startup_timeout) + " s") + why);
  }
}

RosRobot::~RosRobot() {
  if (!impl_) return;
  Impl& m = *impl_;
  if (m.spinner) m.spinner->stop();  // no callback runs past here
  m.state_sub.shutdown();
  if (m.color_sub) m.color_sub->unsubscribe();
  if (m.depth_sub) m.depth_sub->unsubscribe();
  if (m.info_sub) m.info_sub->unsubscribe();
  m.queue.clear();
}

const RosRobotOptions& RosRobot::options() const { return impl_->options; }

std::string RosRobot::lastMessageError() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->message_error;
}

double RosRobot::now() const { return ros::Time::now().toSec(); }

robot::JointState RosRobot::jointState() const {
  const Impl& m = *impl_;
  const auto nb = static_cast<Eigen::Index>(m.body_count);
  robot::JointState state;
  state.names.assign(m.names.begin(), m.names.begin() + nb);
  state.lower = m.lower.head(nb);
  state.upper = m.upper.head(nb);
  state.velocity_limit = m.velocity_limit.head(nb);
  std::lock_guard<std::mutex> lock(m.mutex);
  state.stamp = m.state_stamp;
  state.position = m.measured.q.head(nb);
  state.velocity = m.measured.qd.head(nb);
  state.effort = m.measured.effort.head(nb);
  return state;
}

ExecutionResult RosRobot::execute(const robot::JointTrajectory& trajectory) {
  Impl& m = *impl_;
  const auto& safety = m.options.safety;
  ExecutionResult result;
  auto reject = [&](const std::string& why) {
    result.status = ExecutionStatus::kRejected;
    result.reason = why;
    return result;
  };
  // Which groups move, and where each trajectory joint sits in the measured state.
  std::vector<size_t> groups;
  std::vector<size_t> index;
  for (const auto& name : trajectory.joint_names) {
    const auto it = m.index_of.find(name);
    if (it == m.index_of.end() || it->second >= m.body_count)
      return reject("joint '" + name + "' is not a torso or arm joint of this robot");
    index.push_back(it->second);
    for (size_t g = 0; g < m.options.groups.size(); ++g) {
      const auto& js = m.options.groups[g].joints;
      if (std::find(js.begin(), js.end(), name) != js.end() && std::find(groups.begin(), groups.end(), g) == groups.end())
        groups.push_back(g);
    }
  }
  std::sort(groups.begin(), groups.end());
  TrajectorySafetyOptions check;
  check.sample_dt = safety.sample_dt;
  check.velocity_margin = safety.velocity_margin;
  check.start_tolerance = safety.start_tolerance;
  const SafetyResult limits = checkTrajectoryLimits(trajectory, m.body_limits, check);
  if (!limits.ok()) return reject("refused: " + limits.reason);

  Eigen::VectorXd measured;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    const std::string problem = m.stateProblem(safety.max_state_age);
    if (!problem.empty()) return reject("refused: " + problem);
    measured = m.measured.q;
  }
  const SafetyResult start = checkTrajectoryStart(trajectory, m.names, measured, check);
  if (!start.ok()) return reject("refused: " + start.reason);
  std::vector<const ros::Publisher*> pubs;
  for (const size_t g : groups) pubs.push_back(&m.group_pubs[g]);
  const std::string unsubscribed = m.waitForSubscribers(pubs);
  if (!unsubscribed.empty()) return reject("refused: " + unsubscribed);

  // One message per controller: the trajectory's waypoints with their (Hermite) velocities, so a
  // JointTrajectoryController's cubic interpolation reproduces the checked curve; joints of the
  // controller the trajectory leaves out hold their measured positions.
  const ros::Time t0 = ros::Time::now() + ros::Duration(safety.command_lead);
  std::vector<Eigen::VectorXd> wq(trajectory.times.size()), wv(trajectory.times.size());
  for (size_t w = 0; w < trajectory.times.size(); ++w) {
    Eigen::VectorXd qdd;
    // At a waypoint, sample() gives the segment's start velocity (derived ones included; zero at the ends).
    trajectory.sample(trajectory.times[w], wq[w], wv[w], qdd);
    wq[w] = trajectory.positions[w];
    if (!trajectory.velocities.empty()) wv[w] = trajectory.velocities[w];
  }
  for (const size_t g : groups) {
    trajectory_msgs::JointTrajectory msg;
    msg.header.stamp = t0;
    msg.joint_names = m.options.groups[g].joints;
    for (size_t w = 0; w < trajectory.times.size(); ++w) {
      trajectory_msgs::JointTrajectoryPoint p;
      for (const auto& joint : msg.joint_names) {
        const auto it = std::find(trajectory.joint_names.begin(), trajectory.joint_names.end(), joint);
        if (it == trajectory.joint_names.end()) {
          p.positions.push_back(measured[static_cast<Eigen::Index>(m.index_of.at(joint))]);
          p.velocities.push_back(0.0);
        } else {
          const auto e = it - trajectory.joint_names.begin();
          p.positions.push_back(wq[w][e]);
          p.velocities.push_back(wv[w][e]);
        }
      }
      p.time_from_start = ros::Duration(trajectory.times[w]);
      msg.points.push_back(p);
    }
    m.group_pubs[g].publish(msg);
  }

  // Watch the motion: tracking error at each new state (against the desired position at that
  // state's stamp), the stream's arrival and stamps, and malformed messages.
  const double end = trajectory.duration() + safety.settle_time;
  const double watchdog = safety.connection_timeout;
  long seen_state, seen_errors;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    seen_state = m.state_count;
    seen_errors = m.error_count;
  }
  double sum_sq = 0.0;
  long samples = 0;
  Eigen::VectorXd desired, qd, last_q = measured;
  auto stop = [&](ExecutionStatus status, const std::string& why) {
    m.hold(groups);
    result.status = status;
    result.reason = why + "; holding position";
  };
  for (;;) {
    std::this_thread::sleep_for(std::chrono::duration<double>(safety.monitor_period));
    const double t_now = (ros::Time::now() - t0).toSec();
    std::unique_lock<std::mutex> lock(m.mutex);
    if (m.error_count != seen_errors) {
      const std::string why = m.message_error;
      lock.unlock();
      stop(ExecutionStatus::kAborted, why + " at t = " + num(t_now) + " s");
      break;
    }
    const double silent = seconds(Clock::now() - m.received);
    if (silent > watchdog) {
      lock.unlock();
      stop(ExecutionStatus::kAborted, "connection lost: no joint state on '" + m.options.joint_states_topic + "' for " +
                                          num(silent) + " s (limit " + num(watchdog) + " s) at t = " + num(t_now) + " s");
      break;
    }
    const double age = m.state_arrival - m.state_stamp;  // old on arrival: stale, not silent
    if (age > watchdog) {
      lock.unlock();
      stop(ExecutionStatus::kAborted, "stale joint states on '" + m.options.joint_states_topic + "': " +
                                          num(age) + " s old on arrival (limit " + num(watchdog) + " s) at t = " + num(t_now) + " s");
      break;
    }
    if (m.state_count != seen_state) {
      seen_state = m.state_count;
      last_q = m.measured.q;
      const double ts = m.state_stamp - t0.toSec();
      lock.unlock();
      trajectory.sample(std::clamp(ts, 0.0, trajectory.duration()), desired, qd);
      double worst = 0.0;
      size_t worst_i = 0;
      for (size_t i = 0; i < index.size(); ++i) {
        const double e = std::abs(desired[static_cast<Eigen::Index>(i)] - last_q[static_cast<Eigen::Index>(index[i])]);
        sum_sq += e * e;
        ++samples;
        if (e > worst) {
          worst = e;
          worst_i = i;
        }
      }
      result.max_tracking_error = std::max(result.max_tracking_error, worst);
      if (worst > safety.tracking_tolerance) {
        stop(ExecutionStatus::kTrackingError, "tracking error of joint '" + trajectory.joint_names[worst_i] + "' " +
                                                  num(worst) + " rad exceeds " + num(safety.tracking_tolerance) +
                                                  " rad at t = " + num(ts) + " s");
        break;
      }
    } else {
      lock.unlock();
    }
    if (t_now >= end) {
      result.status = ExecutionStatus::kSucceeded;
      result.reason = "reached the goal";
      break;
    }
  }
  result.duration = std::max(0.0, (ros::Time::now() - t0).toSec());
  result.rms_tracking_error = samples ? std::sqrt(sum_sq / static_cast<double>(samples)) : 0.0;
  const Eigen::VectorXd& goal = trajectory.positions.back();
  for (size_t i = 0; i < index.size(); ++i)
    result.final_error = std::max(
        result.final_error, std::abs(goal[static_cast<Eigen::Index>(i)] - last_q[static_cast<Eigen::Index>(index[i])]));
  return result;
}

std::vector<std::string> RosRobot::handPostures(Arm arm) const {
  std::vector<std::string> names;
  for (const auto& entry : impl_->hand(arm).postures) names.push_back(entry.first);
  return names;
}

HandResult RosRobot::openHand(Arm arm) { return closeHand(arm, "open", 1.0); }

HandResult RosRobot::closeHand(Arm arm, const std::string& posture, double force_limit) {
  Impl& m = *impl_;
  const RosHandOptions& h = m.hand(arm);
  const std::string side = arm == Arm::kLeft ? "left" : "right";
  const auto it = h.postures.find(posture);
  if (it == h.postures.end()) return {HandStatus::kRejected, side + " hand has no posture '" + posture + "'"};
  if (!(force_limit > 0 && force_limit <= 1))
    return {HandStatus::kRejected, "force_limit must be in (0, 1], got " + std::to_string(force_limit)};
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    const std::string problem = m.stateProblem(m.options.safety.max_state_age);
    if (!problem.empty()) return {HandStatus::kRejected, "refused: " + problem};
  }
  ros::Publisher& pub = m.hand_pubs[Impl::side(arm)];
  const std::string unsubscribed = m.waitForSubscribers({&pub});
  if (!unsubscribed.empty()) return {HandStatus::kRejected, "refused: " + unsubscribed};

  trajectory_msgs::JointTrajectory msg;
  msg.header.stamp = ros::Time(0);  // start now, from where the fingers are
  msg.joint_names = h.controller.joints;
  trajectory_msgs::JointTrajectoryPoint p;
  std::vector<double> goal;
  for (const auto& joint : h.controller.joints) {
    const auto f = it->second.find(joint);
    const size_t k = m.index_of.at(joint);
    goal.push_back(m.lower[static_cast<Eigen::Index>(k)] +
                   (f == it->second.end() ? 0.0 : f->second) *
                       (m.upper[static_cast<Eigen::Index>(k)] - m.lower[static_cast<Eigen::Index>(k)]));
    p.positions.push_back(goal.back());
    p.velocities.push_back(0.0);
    p.effort.push_back(force_limit * h.max_effort);  // the fingers' force limit, where the driver takes one
  }
  p.time_from_start = ros::Duration(h.close_time);
  msg.points.push_back(p);
  pub.publish(msg);

  // Wait out the motion, watching the state stream.
  const auto deadline = Clock::now() + std::chrono::duration<double>(h.close_time + h.settle_time);
  Eigen::VectorXd q;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::duration<double>(m.options.safety.monitor_period));
    std::lock_guard<std::mutex> lock(m.mutex);
    const std::string problem = m.stateProblem(m.options.safety.connection_timeout);
    if (!problem.empty()) return {HandStatus::kRejected, side + " hand: " + problem};
    if (Clock::now() >= deadline) {
      q = m.measured.q;
      break;
    }
  }
  double worst = 0.0;
  std::string worst_joint;
  for (size_t i = 0; i < goal.size(); ++i) {
    const double e = std::abs(goal[i] - q[static_cast<Eigen::Index>(m.index_of.at(h.controller.joints[i]))]);
    if (e > worst) {
      worst = e;
      worst_joint = h.controller.joints[i];
    }
  }
  std::lock_guard<std::mutex> lock(m.mutex);
  m.blocked[Impl::side(arm)] = worst > h.blocked_error;
  if (m.blocked[Impl::side(arm)])
    return {HandStatus::kBlocked, "'" + worst_joint + "' stopped " + num(worst) + " rad short of its target"};
  return {HandStatus::kSucceeded, "reached the posture"};
}

robot::HandState RosRobot::handState(Arm arm) const {
  const Impl& m = *impl_;
  const RosHandOptions& h = m.hand(arm);
  robot::HandState state;
  state.names = h.controller.joints;
  const auto n = static_cast<Eigen::Index>(state.names.size());
  state.position.resize(n);
  state.effort.resize(n);
  std::lock_guard<std::mutex> lock(m.mutex);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(m.index_of.at(state.names[static_cast<size_t>(i)]));
    state.position[i] = m.measured.q[k];
    state.effort[i] = m.measured.effort[k];
  }
  // No tactile sensing on this interface: a finger stopped short of its target counts as contact.
  state.in_contact = m.blocked[Impl::side(arm)];
  return state;
}

robot::FrameResult RosRobot::captureRgbd(const robot::CaptureRequest& /*request*/) {
  Impl& m = *impl_;
  const auto& cam = m.options.camera;
  robot::FrameResult result;
  sensor_msgs::ImageConstPtr color, depth;
  sensor_msgs::CameraInfoConstPtr info;
  {
    std::unique_lock<std::mutex> lock(m.mutex);
    const long before = m.frame_count;
    // A frame that arrives after the call: never one from before a motion that just ended.
    if (!m.cv.wait_for(lock, std::chrono::duration<double>(cam.timeout), [&] { return m.frame_count > before; })) {
      result.reason = "no synchronised frame on '" + cam.color_topic + "', '" + cam.depth_topic + "' and '" +
                      cam.info_topic + "' within " + num(cam.timeout) + " s";
      return result;
    }
    color = m.color;
    depth = m.depth;
    info = m.info;
  }
  result = decodeRgbd(*color, *depth, *info, cam);
  if (!result.ok) return result;
  robot::RgbdFrame& f = result.frame;
  const std::string frame = cam.camera_frame.empty() ? depth->header.frame_id : cam.camera_frame;
  try {
    const auto tf = m.tf_buffer->lookupTransform(cam.base_frame, frame, depth->header.stamp, ros::Duration(cam.tf_timeout));
    const auto& r = tf.transform.rotation;
    const auto& t = tf.transform.translation;
    f.T_base_camera = Eigen::Isometry3d::Identity();
    f.T_base_camera.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
    f.T_base_camera.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  } catch (const tf2::TransformException& e) {
    result.ok = false;
    result.reason = "no camera pose '" + cam.base_frame + "' <- '" + frame + "' at the frame's stamp: " + e.what();
  }
  return result;
}

}  // namespace dualpick::hardware
