#include "dualpick/sim/mujoco_robot.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dualpick/sim/mjcf_writer.h"
#include "dualpick/sim/mujoco_errors.h"
#include "dualpick/sim/sim_kinect.h"

namespace dualpick::sim {

using robot::Arm;
using robot::ExecutionResult;
using robot::ExecutionStatus;
using robot::HandResult;
using robot::HandStatus;

namespace {
int armIndex(Arm arm) { return arm == Arm::kLeft ? 0 : 1; }
const char* armName(Arm arm) { return arm == Arm::kLeft ? "left" : "right"; }

ExecutionResult faultedAs(ExecutionResult r, const std::string& why) {
  r.status = ExecutionStatus::kAborted;
  r.reason = why;
  return r;
}
HandResult faultedAs(HandResult r, const std::string& why) {
  r.status = HandStatus::kRejected;
  r.reason = why;
  return r;
}

// A command that steps the simulation: a MuJoCo error fails it (and every later one, until
// reset()) with the message, instead of leaving the process.
template <typename Command>
auto guarded(std::string& fault, Command command) -> decltype(command()) {
  using Result = decltype(command());
  if (!fault.empty()) return faultedAs(Result{}, "the simulation faulted earlier (" + fault + ")");
  try {
    return command();
  } catch (const MujocoError& e) {
    fault = e.what();
    return faultedAs(Result{}, fault);
  }
}
}  // namespace

std::shared_ptr<const CompiledWorld> CompiledWorld::compile(const SimOptions& options, const std::string& extra_worldbody,
                                                           const std::string& extra_assets) {
  auto robot = kinematics::RobotModel::fromUrdfFile(resolveModelPath(options.urdf));
  auto layout = RobotLayout::make(robot, options);
  std::string mjcf = writeMjcf(robot, layout, options, extra_worldbody, extra_assets);
  ModelPtr model = loadModelFromXmlString(mjcf, "generated from " + robot.source());
  return std::make_shared<const CompiledWorld>(
      CompiledWorld{options, std::move(robot), std::move(layout), std::move(mjcf), std::move(model)});
}

namespace {
SimOptions withNoise(SimOptions options, const KinectNoiseOptions& noise) {
  options.kinect_noise = noise;
  return options;
}
}  // namespace

MujocoRobot::MujocoRobot(const SimOptions& options, const std::string& extra_worldbody,
                         const std::string& extra_assets)
    : MujocoRobot(CompiledWorld::compile(options, extra_worldbody, extra_assets), options.kinect_noise) {}

MujocoRobot::MujocoRobot(std::shared_ptr<const CompiledWorld> world, const KinectNoiseOptions& kinect_noise)
    : world_(std::move(world)),
      options_(withNoise(world_->options, kinect_noise)),
      robot_(world_->robot),
      layout_(world_->layout),
      model_(mj_copyModel(nullptr, world_->model.get())),
      data_(makeData(model_.get())) {
  if (!model_) throw std::runtime_error("MuJoCo: mj_copyModel failed (out of memory?)");
  const mjModel* m = model_.get();
  base_body_ = requireId(m, mjOBJ_BODY, robot_.links()[robot_.joints()[0].child_link].name);

  auto addServo = [&](int joint_index, bool feedforward) {
    const auto& joint = robot_.joints()[joint_index];
    Servo s;
    s.joint = joint_index;
    s.actuator = requireId(m, mjOBJ_ACTUATOR, joint.name);
    const int jid = requireId(m, mjOBJ_JOINT, joint.name);
    s.qpos = m->jnt_qposadr[jid];
    s.dof = m->jnt_dofadr[jid];
    s.kp = m->actuator_gainprm[s.actuator * mjNGAIN];
    s.kv = -m->actuator_biasprm[s.actuator * mjNBIAS + 2];
    s.feedforward = feedforward && options_.actuators.gravity_feedforward;
    servos_.push_back(s);
  };
  for (const int j : layout_.bodyJoints()) addServo(j, true);
  for (const int j : layout_.left_hand) addServo(j, false);
  for (const int j : layout_.right_hand) addServo(j, false);

  for (const int j : robot_.movableJoints()) {
    const int jid = requireId(m, mjOBJ_JOINT, robot_.joints()[j].name);
    coord_qpos_.push_back(m->jnt_qposadr[jid]);
    coord_dof_.push_back(m->jnt_dofadr[jid]);
  }
  body_is_robot_.assign(m->nbody, false);
  body_hand_.assign(m->nbody, -1);
  for (size_t l = 1; l < robot_.links().size(); ++l) {
    const int b = requireId(m, mjOBJ_BODY, robot_.links()[l].name);
    body_is_robot_[b] = true;
    if (layout_.link_in_hand[l])
      body_hand_[b] = layout_.link_group[l] == LinkGroup::kLeftArm ? armIndex(Arm::kLeft) : armIndex(Arm::kRight);
  }
  for (const auto* postures : {&options_.hands.left, &options_.hands.right})
    for (const auto& [name, fractions] : *postures)
      for (const auto& [joint, fraction] : fractions) {
        if (!robot_.hasJoint(joint))
          throw std::runtime_error("hand posture '" + name + "': robot has no joint '" + joint + "'");
        if (fraction < 0 || fraction > 1)
          throw std::runtime_error("hand posture '" + name + "': fraction for '" + joint + "' must be in [0, 1]");
      }
  reset();
}

MujocoRobot::~MujocoRobot() = default;

void MujocoRobot::placeFreeBody(const std::string& body, const Eigen::Isometry3d& T_world_body) {
  const mjModel* m = model_.get();
  const int b = mj_name2id(m, mjOBJ_BODY, body.c_str());
  if (b < 0) throw std::invalid_argument("placeFreeBody: no body '" + body + "'");
  const int j = m->body_jntadr[b];
  if (m->body_jntnum[b] != 1 || m->jnt_type[j] != mjJNT_FREE)
    throw std::invalid_argument("placeFreeBody: body '" + body + "' has no free joint");
  mjtNum* qpos = data_->qpos + m->jnt_qposadr[j];
  const Eigen::Quaterniond q(T_world_body.linear());
  for (int k = 0; k < 3; ++k) qpos[k] = T_world_body.translation()[k];
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  for (int k = 0; k < 6; ++k) data_->qvel[m->jnt_dofadr[j] + k] = 0.0;
  mj_forward(m, data_.get());
}

void MujocoRobot::reset() {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);  // a sound state again after a fault
  fault_.clear();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot_.dof());
  for (const auto& [name, value] : options_.home) {
    if (!robot_.hasJoint(name)) throw std::runtime_error("option 'home': robot has no joint '" + name + "'");
    const auto& joint = robot_.joints()[robot_.jointIndex(name)];
    if (!joint.movable() || value < joint.lower || value > joint.upper)
      throw std::runtime_error("option 'home': " + name + " = " + std::to_string(value) + " is outside [" +
                               std::to_string(joint.lower) + ", " + std::to_string(joint.upper) + "]");
    q[joint.q_index] = value;
  }
  for (int k = 0; k < robot_.dof(); ++k) {
    const auto& joint = robot_.joints()[robot_.movableJoints()[k]];
    q[k] = std::clamp(q[k], joint.lower, joint.upper);
  }
  robot_.applyMimic(q);
  for (int k = 0; k < robot_.dof(); ++k) d->qpos[coord_qpos_[static_cast<size_t>(k)]] = q[k];
  for (auto& s : servos_) {
    s.target = d->qpos[s.qpos];
    s.target_velocity = s.target_acceleration = 0.0;
  }
  mj_forward(m, d);
  next_observation_ = 0.0;
}

void MujocoRobot::setObserver(double period, std::function<void(const mjModel*, const mjData*)> observer) {
  if (observer && !(period > 0)) throw std::invalid_argument("setObserver: period must be positive");
  observer_period_ = period;
  observer_ = std::move(observer);
  next_observation_ = data_->time;
}

void MujocoRobot::applyControls() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // Inverse-dynamics feed-forward M(q) qdd_ref, with the mass matrix of the last step.
  qacc_ref_.assign(static_cast<size_t>(m->nv), 0.0);
  qfrc_inertia_.assign(static_cast<size_t>(m->nv), 0.0);
  bool accelerating = false;
  for (const auto& s : servos_)
    if (s.feedforward && s.target_acceleration != 0.0) {
      qacc_ref_[static_cast<size_t>(s.dof)] = s.target_acceleration;
      accelerating = true;
    }
  if (accelerating) mj_mulM(m, d, qfrc_inertia_.data(), qacc_ref_.data());
  for (const auto& s : servos_) {
    // force = kp (ctrl - q) - kv qd: shifting ctrl adds the velocity, bias and
    // inertial feed-forward, still clamped by the actuator's force range.
    double ff = s.kv * s.target_velocity;
    if (s.feedforward) ff += d->qfrc_bias[s.dof] + qfrc_inertia_[static_cast<size_t>(s.dof)];
    d->ctrl[s.actuator] = s.target + ff / s.kp;
  }
}

void MujocoRobot::stepOnce() {
  applyControls();
  mj_step(model_.get(), data_.get());
  // MuJoCo drops constraints past njmax / nconmax with only a warning count: never silently.
  if (data_->warning[mjWARN_CNSTRFULL].number > 0 || data_->warning[mjWARN_CONTACTFULL].number > 0)
    throw MujocoError("more constraint rows or contacts than the model's njmax " +
                             std::to_string(model_->njmax) + " / nconmax " + std::to_string(model_->nconmax) +
                             " (sim/mjcf_writer.cc) at t = " + std::to_string(data_->time) + " s");
  if (observer_ && data_->time + 1e-9 >= next_observation_) {
    observer_(model_.get(), data_.get());
    next_observation_ += observer_period_;
  }
}

void MujocoRobot::step(int steps) {
  if (!fault_.empty()) throw MujocoError("stepped after a fault: " + fault_);
  try {
    for (int i = 0; i < steps; ++i) stepOnce();
  } catch (const MujocoError& e) {
    fault_ = e.what();
    throw;
  }
}


double MujocoRobot::now() const { return data_->time; }

Eigen::Isometry3d MujocoRobot::T_world_base() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const mjtNum* p = data_->xpos + 3 * base_body_;
  const mjtNum* q = data_->xquat + 4 * base_body_;
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

robot::JointState MujocoRobot::jointState() const {
  const mjData* d = data_.get();
  const std::vector<int> joints = layout_.bodyJoints();
  robot::JointState state;
  state.stamp = d->time;
  const auto n = static_cast<Eigen::Index>(joints.size());
  state.position.resize(n);
  state.velocity.resize(n);
  state.effort.resize(n);
  state.lower.resize(n);
  state.upper.resize(n);
  state.velocity_limit.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Servo& s = servos_[static_cast<size_t>(i)];  // body joints come first in servos_
    const auto& joint = robot_.joints()[s.joint];
    state.names.push_back(joint.name);
    state.position[i] = d->qpos[s.qpos];
    state.velocity[i] = d->qvel[s.dof];
    state.effort[i] = d->actuator_force[s.actuator];
    state.lower[i] = joint.lower;
    state.upper[i] = joint.upper;
    state.velocity_limit[i] = joint.velocity;
  }
  return state;
}

ExecutionResult MujocoRobot::execute(const robot::JointTrajectory& trajectory) {
  return guarded(fault_, [&] { return track(trajectory); });
}

ExecutionResult MujocoRobot::track(const robot::JointTrajectory& trajectory) {
  ExecutionResult result;
  try {
    trajectory.validate();
  } catch (const std::invalid_argument& e) {
    result.status = ExecutionStatus::kRejected;
    result.reason = e.what();
    return result;
  }
  const mjData* d = data_.get();
  const size_t body_servos = layout_.bodyJoints().size();
  std::vector<size_t> index;  // servo of each trajectory joint
  for (const auto& name : trajectory.joint_names) {
    size_t k = 0;
    while (k < body_servos && robot_.joints()[servos_[k].joint].name != name) ++k;
    if (k == body_servos) {
      result.status = ExecutionStatus::kRejected;
      result.reason = "joint '" + name + "' is not a torso or arm joint of this robot";
      return result;
    }
    index.push_back(k);
  }
  // Reject before moving: a start far from the current state, positions or velocities beyond limits.
  const double dt_check = std::max(0.005, trajectory.duration() / 400.0);
  Eigen::VectorXd q, qd, qdd;
  for (double t = 0.0;; t = std::min(t + dt_check, trajectory.duration())) {
    trajectory.sample(t, q, qd);
    for (size_t i = 0; i < index.size(); ++i) {
      const auto& joint = robot_.joints()[servos_[index[i]].joint];
      const auto e = static_cast<Eigen::Index>(i);
      if (q[e] < joint.lower - 1e-6 || q[e] > joint.upper + 1e-6) {
        result.status = ExecutionStatus::kRejected;
        result.reason = "joint '" + joint.name + "' leaves its limits at t = " + std::to_string(t) + " s";
        return result;
      }
      if (std::abs(qd[e]) > joint.velocity * options_.execution.velocity_margin) {
        result.status = ExecutionStatus::kRejected;
        result.reason = "joint '" + joint.name + "' exceeds its velocity limit (" + std::to_string(std::abs(qd[e])) +
                        " > " + std::to_string(joint.velocity) + " rad/s) at t = " + std::to_string(t) + " s";
        return result;
      }
    }
    if (t >= trajectory.duration()) break;
  }
  trajectory.sample(0.0, q, qd);
  for (size_t i = 0; i < index.size(); ++i) {
    const double start_error = std::abs(q[static_cast<Eigen::Index>(i)] - d->qpos[servos_[index[i]].qpos]);
    if (start_error > options_.execution.start_tolerance) {
      result.status = ExecutionStatus::kRejected;
      result.reason = "trajectory starts " + std::to_string(start_error) + " rad away from joint '" +
                      trajectory.joint_names[i] + "'";
      return result;
    }
  }

  const double dt = model_->opt.timestep;
  const double t0 = d->time;
  double sum_sq = 0.0;
  long samples = 0;
  size_t worst_joint = 0;
  const int steps = static_cast<int>(std::ceil(trajectory.duration() / dt));
  for (int k = 1; k <= steps + static_cast<int>(std::ceil(options_.execution.settle_time / dt)); ++k) {
    trajectory.sample(k * dt, q, qd, qdd);
    for (size_t i = 0; i < index.size(); ++i) {
      servos_[index[i]].target = q[static_cast<Eigen::Index>(i)];
      servos_[index[i]].target_velocity = qd[static_cast<Eigen::Index>(i)];
      servos_[index[i]].target_acceleration = qdd[static_cast<Eigen::Index>(i)];
    }
    stepOnce();
    for (size_t i = 0; i < index.size(); ++i) {
      const double e = std::abs(q[static_cast<Eigen::Index>(i)] - d->qpos[servos_[index[i]].qpos]);
      if (e > result.max_tracking_error) worst_joint = i;
      result.max_tracking_error = std::max(result.max_tracking_error, e);
      sum_sq += e * e;
      ++samples;
    }
    if (result.max_tracking_error > options_.execution.abort_error) {
      for (const size_t i : index) {  // hold where the arm is instead of pushing on
        servos_[i].target = d->qpos[servos_[i].qpos];
        servos_[i].target_velocity = servos_[i].target_acceleration = 0.0;
      }
      result.status = ExecutionStatus::kTrackingError;
      const auto w = static_cast<Eigen::Index>(worst_joint);
      result.reason = "tracking error " + std::to_string(result.max_tracking_error) + " rad of joint '" +
                      trajectory.joint_names[worst_joint] + "' (at " + std::to_string(d->qpos[servos_[index[worst_joint]].qpos]) +
                      ", commanded " + std::to_string(q[w]) + ") exceeds " +
                      std::to_string(options_.execution.abort_error) + " rad at t = " +
                      std::to_string(d->time - t0) + " s (" + robotContacts() + ")";
      break;
    }
  }
  for (const size_t i : index) servos_[i].target_velocity = servos_[i].target_acceleration = 0.0;
  result.duration = d->time - t0;
  result.rms_tracking_error = samples ? std::sqrt(sum_sq / static_cast<double>(samples)) : 0.0;
  const Eigen::VectorXd& goal = trajectory.positions.back();
  for (size_t i = 0; i < index.size(); ++i)
    result.final_error =
        std::max(result.final_error, std::abs(goal[static_cast<Eigen::Index>(i)] - d->qpos[servos_[index[i]].qpos]));
  if (result.status != ExecutionStatus::kTrackingError) {
    result.status = ExecutionStatus::kSucceeded;
    result.reason = "reached the goal";
  }
  return result;
}

std::string MujocoRobot::robotContacts() const {
  // Body pairs, so that a stopped motion says what it ran into.
  std::vector<std::string> pairs;
  for (int c = 0; c < data_->ncon; ++c) {
    const int b1 = model_->geom_bodyid[data_->contact[c].geom1];
    const int b2 = model_->geom_bodyid[data_->contact[c].geom2];
    if (!body_is_robot_[b1] && !body_is_robot_[b2]) continue;
    const char* n1 = mj_id2name(model_.get(), mjOBJ_BODY, b1);
    const char* n2 = mj_id2name(model_.get(), mjOBJ_BODY, b2);
    const std::string pair = std::string(n1 ? n1 : "?") + "-" + (n2 ? n2 : "?");
    if (std::find(pairs.begin(), pairs.end(), pair) == pairs.end()) pairs.push_back(pair);
  }
  if (pairs.empty()) return "no robot contact";
  std::string out = "contacts:";
  for (const auto& p : pairs) out += " " + p;
  return out;
}

std::vector<int> MujocoRobot::handServos(Arm arm) const {
  const size_t first = layout_.bodyJoints().size() + (arm == Arm::kLeft ? 0 : layout_.left_hand.size());
  const size_t count = arm == Arm::kLeft ? layout_.left_hand.size() : layout_.right_hand.size();
  std::vector<int> idx;
  for (size_t k = 0; k < count; ++k) idx.push_back(static_cast<int>(first + k));
  return idx;
}

std::vector<std::string> MujocoRobot::handPostures(Arm arm) const {
  std::vector<std::string> names;
  for (const auto& entry : arm == Arm::kLeft ? options_.hands.left : options_.hands.right) names.push_back(entry.first);
  return names;
}

HandResult MujocoRobot::openHand(Arm arm) {
  const auto& postures = arm == Arm::kLeft ? options_.hands.left : options_.hands.right;
  return guarded(fault_, [&] { return moveHand(arm, postures.at("open"), 1.0); });
}

HandResult MujocoRobot::closeHand(Arm arm, const std::string& posture, double force_limit) {
  const auto& postures = arm == Arm::kLeft ? options_.hands.left : options_.hands.right;
  const auto it = postures.find(posture);
  if (it == postures.end())
    return {HandStatus::kRejected, std::string(armName(arm)) + " hand has no posture '" + posture + "'"};
  if (!(force_limit > 0 && force_limit <= 1))
    return {HandStatus::kRejected, "force_limit must be in (0, 1], got " + std::to_string(force_limit)};
  return guarded(fault_, [&] { return moveHand(arm, it->second, force_limit); });
}

HandResult MujocoRobot::moveHand(Arm arm, const std::map<std::string, double>& fractions, double force_limit) {
  mjModel* m = model_.get();
  const std::vector<int> idx = handServos(arm);
  std::vector<double> start, goal;
  for (const int k : idx) {
    Servo& s = servos_[static_cast<size_t>(k)];
    const auto& joint = robot_.joints()[s.joint];
    const auto it = fractions.find(joint.name);
    const double f = it == fractions.end() ? 0.0 : it->second;
    start.push_back(s.target);
    goal.push_back(joint.lower + f * (joint.upper - joint.lower));
    const double limit = options_.actuators.hand_effort * options_.actuators.hand.effort_scale * force_limit;
    m->actuator_forcerange[2 * s.actuator] = -limit;
    m->actuator_forcerange[2 * s.actuator + 1] = limit;
  }
  const double dt = m->opt.timestep;
  const int ramp = std::max(1, static_cast<int>(std::ceil(options_.hands.close_time / dt)));
  for (int k = 1; k <= ramp; ++k) {
    const double s = static_cast<double>(k) / ramp;
    const double blend = s * s * (3 - 2 * s);  // smoothstep: no jerk at either end
    for (size_t i = 0; i < idx.size(); ++i) servos_[static_cast<size_t>(idx[i])].target = start[i] + blend * (goal[i] - start[i]);
    stepOnce();
  }
  step(static_cast<int>(std::ceil(options_.hands.settle_time / dt)));
  double worst = 0.0;
  std::string worst_joint;
  for (size_t i = 0; i < idx.size(); ++i) {
    const Servo& s = servos_[static_cast<size_t>(idx[i])];
    const double e = std::abs(goal[i] - data_->qpos[s.qpos]);
    if (e > worst) {
      worst = e;
      worst_joint = robot_.joints()[s.joint].name;
    }
  }
  if (worst > options_.hands.blocked_error)
    return {HandStatus::kBlocked, "'" + worst_joint + "' stopped " + std::to_string(worst) + " rad short of its target"};
  return {HandStatus::kSucceeded, "reached the posture"};
}

robot::HandState MujocoRobot::handState(Arm arm) const {
  robot::HandState state;
  const std::vector<int> idx = handServos(arm);
  state.position.resize(static_cast<Eigen::Index>(idx.size()));
  state.effort.resize(static_cast<Eigen::Index>(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) {
    const Servo& s = servos_[static_cast<size_t>(idx[i])];
    state.names.push_back(robot_.joints()[s.joint].name);
    state.position[static_cast<Eigen::Index>(i)] = data_->qpos[s.qpos];
    state.effort[static_cast<Eigen::Index>(i)] = data_->actuator_force[s.actuator];
  }
  const int hand = armIndex(arm);
  for (int c = 0; c < data_->ncon; ++c) {
    const int b1 = model_->geom_bodyid[data_->contact[c].geom1];
    const int b2 = model_->geom_bodyid[data_->contact[c].geom2];
    if ((body_hand_[b1] == hand && !body_is_robot_[b2]) || (body_hand_[b2] == hand && !body_is_robot_[b1]))
      state.in_contact = true;
  }
  return state;
}

namespace {

// Per thread, the sensor render state of the compiled worlds whose robots it rendered last: a
// batch's worker builds a robot per trial from a few worlds, and every robot's model is a copy of
// its world's (the same visual assets). Made from the world's own model, which outlives them.
class SensorContexts {
 public:
  std::shared_ptr<RenderContext> get(const std::shared_ptr<const CompiledWorld>& world, const SimKinectOptions& o) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->world.lock() != world) continue;
      if (it->sensor->bufferWidth() != o.intrinsics.width || it->sensor->bufferHeight() != o.intrinsics.height ||
          it->show_sites != o.show_sites)
        continue;
      Entry e = std::move(*it);  // most recent last
      entries_.erase(it);
      entries_.push_back(std::move(e));
      return entries_.back().sensor;
    }
    auto gl = OffscreenContext::thisThread();
    entries_.push_back({world, SimKinect::makeSensorContext(world->model.get(), o), gl, o.show_sites});
    // Expired worlds first, then the oldest, beyond kMaxEntries.
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](Entry& e) { return e.world.expired() && e.release(); }),
                   entries_.end());
    while (entries_.size() > kMaxEntries) {
      entries_.front().release();
      entries_.erase(entries_.begin());
    }
    return entries_.back().sensor;
  }
  ~SensorContexts() {
    for (auto& e : entries_) e.release();
  }

 private:
  static constexpr std::size_t kMaxEntries = 8;
  struct Entry {
    std::weak_ptr<const CompiledWorld> world;
    std::shared_ptr<RenderContext> sensor;
    std::shared_ptr<OffscreenContext> gl;  // MuJoCo frees GL objects in the current context
    bool show_sites = false;
    bool release() {
      try {
        if (gl) gl->makeCurrent();
      } catch (...) {
      }
      sensor.reset();
      return true;
    }
  };
  std::vector<Entry> entries_;
};

}  // namespace

SimKinect& MujocoRobot::kinect() {
  // Created on first use: the GL context costs time and memory a physics-only run never needs.
  if (!kinect_) {
    SimKinectOptions ko;
    ko.intrinsics = options_.kinect;
    ko.noise = options_.kinect_noise;
    thread_local SensorContexts shared;
    kinect_ = std::make_unique<SimKinect>(model_.get(), ko, shared.get(world_, ko));
  }
  return *kinect_;
}

std::vector<std::uint8_t> MujocoRobot::renderView(int width, int height, const ViewCamera& view) {
  return kinect().renderRgb(data_.get(), width, height, view);
}

robot::FrameResult MujocoRobot::captureRgbd(const robot::CaptureRequest& request) {
  robot::FrameResult result;
  if (!fault_.empty()) {
    result.reason = "the simulation faulted earlier (" + fault_ + ")";
    return result;
  }
  try {
    result.frame = kinect().render(data_.get(), data_->time, T_world_base().inverse(), request.colour);
    result.ok = true;
    result.reason = "rendered";
  } catch (const MujocoError& e) {
    fault_ = e.what();
    result.ok = false;
    result.reason = fault_;
  } catch (const std::exception& e) {
    result.ok = false;
    result.reason = e.what();
  }
  return result;
}

void MujocoRobot::setTargets(const std::vector<std::string>& joints, const Eigen::VectorXd& q) {
  if (static_cast<Eigen::Index>(joints.size()) != q.size())
    throw std::invalid_argument("setTargets: " + std::to_string(joints.size()) + " names for " +
                                std::to_string(q.size()) + " values");
  for (size_t i = 0; i < joints.size(); ++i) {
    auto it = std::find_if(servos_.begin(), servos_.end(),
                           [&](const Servo& s) { return robot_.joints()[s.joint].name == joints[i]; });
    if (it == servos_.end()) throw std::invalid_argument("setTargets: joint '" + joints[i] + "' has no servo");
    it->target = q[static_cast<Eigen::Index>(i)];
    it->target_velocity = it->target_acceleration = 0.0;
  }
}

Eigen::VectorXd MujocoRobot::robotPositions() const {
  Eigen::VectorXd q(robot_.dof());
  for (int k = 0; k < robot_.dof(); ++k) q[k] = data_->qpos[coord_qpos_[static_cast<size_t>(k)]];
  return q;
}

int MujocoRobot::contactCount() const { return data_->ncon; }

void MujocoRobot::teleport(const std::vector<std::string>& joints, const Eigen::VectorXd& q) {
  if (static_cast<Eigen::Index>(joints.size()) != q.size())
    throw std::invalid_argument("teleport: " + std::to_string(joints.size()) + " names for " +
                                std::to_string(q.size()) + " values");
  Eigen::VectorXd full = robotPositions();
  for (size_t i = 0; i < joints.size(); ++i) {
    const auto& joint = robot_.joints()[robot_.jointIndex(joints[i])];
    if (!joint.movable()) throw std::invalid_argument("teleport: joint '" + joints[i] + "' is fixed");
    full[joint.q_index] = q[static_cast<Eigen::Index>(i)];
  }
  robot_.applyMimic(full);
  for (int k = 0; k < robot_.dof(); ++k) {
    data_->qpos[coord_qpos_[static_cast<size_t>(k)]] = full[k];
    data_->qvel[coord_dof_[static_cast<size_t>(k)]] = 0.0;
  }
  for (auto& s : servos_) {
    s.target = data_->qpos[s.qpos];
    s.target_velocity = s.target_acceleration = 0.0;
  }
  mj_forward(model_.get(), data_.get());
}

}  // namespace dualpick::sim
