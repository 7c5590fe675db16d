// FloatingHand (floating_hand.h): the hand follows a mocap target through the motion; the
// checks read contacts, the object's pose in the hand and the trigger joints.
#include "dualpick/sim/floating_hand.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/sim/mjcf_writer.h"
#include "dualpick/sim/mujoco_errors.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/sim_kinect.h"

namespace dualpick::sim {
namespace {

constexpr double kRestClearance = 0.0005;  // m between the object's lowest point and the table top

std::string vec3(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(9);
  s << v.x() << " " << v.y() << " " << v.z();
  return s.str();
}

// The camera the renderer needs (SimKinect checks a camera with the Kinect's field of view).
std::string cameraMjcf(const SimOptions& sim) {
  const Eigen::Vector3d eye(-0.75, -0.25, 0.6), target(0.0, 0.0, 0.1);
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const double fovy = 2.0 * std::atan(0.5 * sim.kinect.height / sim.kinect.fy) * 180.0 / M_PI;
  std::ostringstream s;
  s.precision(12);
  s << "    <camera name=\"kinect2\" pos=\"" << vec3(eye) << "\" xyaxes=\"" << vec3(right) << " " << vec3(up)
    << "\" fovy=\"" << fovy << "\"/>\n";
  return s.str();
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = a.translation() + s * (b.translation() - a.translation());
  T.linear() = Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return T;
}

double smoothstep(double s) { return s * s * (3 - 2 * s); }

double angleOf(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

}  // namespace

const char* toString(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::kCollided: return "collided";
    case GraspOutcome::kNotLifted: return "not_lifted";
    case GraspOutcome::kSlipped: return "slipped";
    case GraspOutcome::kHeld: return "held";
    case GraspOutcome::kFunctional: return "functional";
    case GraspOutcome::kFaulted: return "faulted";
  }
  return "unknown";
}

double FloatingHandResult::score() const {
  if (!held) return 0.0;
  double s = 1.0 - 0.5 * (slip / kSlipScale + slip_angle / kTurnScale);
  if (trigger_travel >= 0.0) s += std::max(0.0, trigger_travel - min_trigger_travel);
  return s;
}

std::shared_ptr<const FloatingHandWorld> FloatingHandWorld::compile(const objects::ObjectInstance& instance,
                                                                    const SimOptions& sim,
                                                                    const FloatingHandOptions& options) {
  auto w = std::make_shared<FloatingHandWorld>();
  w->sim = sim;
  w->options = options;
  w->instance = instance;
  w->robot = kinematics::RobotModel::fromUrdfFile(resolveModelPath(sim.urdf));
  w->layout = RobotLayout::make(w->robot, sim);
  const bool right = options.hand == robot::Arm::kRight;
  const std::string root = right ? sim.right_hand_root : sim.left_hand_root;
  const std::string palm = right ? "right_hand_palm" : "left_hand_palm";
  if (!w->robot.hasLink(palm)) throw std::runtime_error("URDF '" + w->robot.source() + "': no link '" + palm + "'");
  // The palm is fixed in the hand (a joint between them would move it with the fingers).
  if (w->robot.movableChainTo(palm) != w->robot.movableChainTo(root))
    throw std::runtime_error("URDF '" + w->robot.source() + "': a joint moves '" + palm + "' within the hand below '" + root + "'");
  const Eigen::VectorXd q0 = w->robot.zeroConfiguration();
  const Eigen::Isometry3d T_root_palm = kinematics::linkPose(w->robot, q0, w->robot.linkIndex(root)).inverse() *
                                        kinematics::linkPose(w->robot, q0, w->robot.linkIndex(palm));
  w->T_palm_mount = T_root_palm.inverse();
  w->T_world_object.translation().z() = -lowestCollisionPoint(instance) + kRestClearance;
  const ObjectMjcf object = objectMjcf(instance, "object", w->T_world_object);
  w->mjcf = writeFloatingHandMjcf(w->robot, w->layout, sim, root, options.weld_timeconst,
                                  cameraMjcf(sim) + object.body, object.assets);
  w->model = loadModelFromXmlString(w->mjcf, "floating hand with '" + instance.name + "'");
  return w;
}

FloatingHand::FloatingHand(std::shared_ptr<const FloatingHandWorld> world)
    : world_(std::move(world)), model_(mj_copyModel(nullptr, world_->model.get())), data_(makeData(model_.get())) {
  if (!model_) throw std::runtime_error("MuJoCo: mj_copyModel failed (out of memory?)");
  const mjModel* m = model_.get();
  object_body_ = requireId(m, mjOBJ_BODY, "object");
  mount_body_ = requireId(m, mjOBJ_BODY, "hand_mount");
  mount_qpos_ = m->jnt_qposadr[m->body_jntadr[mount_body_]];
  object_qpos_ = m->jnt_qposadr[m->body_jntadr[object_body_]];
  mocap_ = m->body_mocapid[requireId(m, mjOBJ_BODY, "hand_target")];
  is_hand_.assign(static_cast<size_t>(m->nbody), false);
  for (int b = 1; b < m->nbody; ++b)
    for (int k = b; k > 0 && !is_hand_[static_cast<size_t>(b)]; k = m->body_parentid[k]) is_hand_[static_cast<size_t>(b)] = k == mount_body_;
  const auto& joints = world_->options.hand == robot::Arm::kRight ? world_->layout.right_hand : world_->layout.left_hand;
  for (const int j : joints) {
    const auto& joint = world_->robot.joints()[j];
    actuators_.push_back(requireId(m, mjOBJ_ACTUATOR, joint.name));
    joint_names_.push_back(joint.name);
    lower_.push_back(joint.lower);
    upper_.push_back(joint.upper);
    joint_qpos_.push_back(m->jnt_qposadr[requireId(m, mjOBJ_JOINT, joint.name)]);
  }
  for (const auto& joint : world_->robot.joints()) {
    if (!joint.mimic) continue;
    const auto master = std::find(joints.begin(), joints.end(), joint.mimic->master_joint);
    if (master == joints.end()) continue;
    coupled_.push_back({m->jnt_qposadr[requireId(m, mjOBJ_JOINT, joint.name)], static_cast<int>(master - joints.begin()),
                        joint.mimic->offset, joint.mimic->multiplier});
  }
  start_.assign(actuators_.size(), 0.0);
  goal_.assign(actuators_.size(), 0.0);
  for (size_t t = 0; t < world_->instance.triggers.size(); ++t)
    trigger_qpos_.push_back(m->jnt_qposadr[requireId(m, mjOBJ_JOINT, "object_trigger" + std::to_string(t))]);
}

FloatingHand::~FloatingHand() = default;

Eigen::Isometry3d FloatingHand::bodyPose(int body) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const mjtNum* q = data_->xquat + 4 * body;
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  T.translation() = Eigen::Vector3d(data_->xpos[3 * body], data_->xpos[3 * body + 1], data_->xpos[3 * body + 2]);
  return T;
}

void FloatingHand::placeHand(const Eigen::Isometry3d& T_object_palm, bool teleport) {
  const Eigen::Isometry3d T = world_->T_world_object * T_object_palm * world_->T_palm_mount;
  const Eigen::Quaterniond q(T.linear());
  const double pose[7] = {T.translation().x(), T.translation().y(), T.translation().z(), q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * mocap_ + k] = pose[k];
  for (int k = 0; k < 4; ++k) data_->mocap_quat[4 * mocap_ + k] = pose[3 + k];
  if (teleport) {
    for (int k = 0; k < 7; ++k) data_->qpos[mount_qpos_ + k] = pose[k];
    const int dof = model_->jnt_dofadr[model_->body_jntadr[mount_body_]];
    for (int k = 0; k < 6; ++k) data_->qvel[dof + k] = 0.0;
  }
}

const std::map<std::string, double>& FloatingHand::posture(const std::string& name) const {
  const auto& postures = world_->options.hand == robot::Arm::kRight ? world_->sim.hands.right : world_->sim.hands.left;
  const auto it = postures.find(name);
  if (it == postures.end()) throw std::invalid_argument("floating hand: no hand posture '" + name + "'");
  return it->second;
}

void FloatingHand::reset(const Eigen::Isometry3d& T_object_palm, const std::map<std::string, double>& shape) {
  mj_resetData(model_.get(), data_.get());
  const Eigen::Isometry3d& T = world_->T_world_object;
  const Eigen::Quaterniond q(T.linear());
  const double pose[7] = {T.translation().x(), T.translation().y(), T.translation().z(), q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 7; ++k) data_->qpos[object_qpos_ + k] = pose[k];
  placeHand(T_object_palm, true);
  for (size_t i = 0; i < actuators_.size(); ++i) {
    const auto it = shape.find(joint_names_[i]);
    const double qi = lower_[i] + (it == shape.end() ? 0.0 : it->second) * (upper_[i] - lower_[i]);
    data_->ctrl[actuators_[i]] = qi;
    data_->qpos[joint_qpos_[i]] = qi;
    start_[i] = goal_[i] = qi;
  }
  for (const Coupled& c : coupled_) data_->qpos[c.qpos] = c.offset + c.multiplier * data_->qpos[joint_qpos_[static_cast<size_t>(c.master)]];
  mj_forward(model_.get(), data_.get());
}

void FloatingHand::setPosture(const std::map<std::string, double>& fractions, double blend) {
  for (size_t i = 0; i < actuators_.size(); ++i) {
    const auto it = fractions.find(joint_names_[i]);
    if (it != fractions.end()) goal_[i] = lower_[i] + it->second * (upper_[i] - lower_[i]);
    data_->ctrl[actuators_[i]] = start_[i] + blend * (goal_[i] - start_[i]);
  }
}

void FloatingHand::step(int steps) {
  for (int k = 0; k < steps; ++k) {
    mj_step(model_.get(), data_.get());
    if (data_->warning[mjWARN_BADQACC].number > 0 || data_->warning[mjWARN_CNSTRFULL].number > 0)
      throw std::runtime_error("floating hand with '" + world_->instance.name + "': MuJoCo became unstable");
  }
}

double FloatingHand::deepestHandContact() const {
  const mjModel* m = model_.get();
  double deepest = 0.0;
  for (int k = 0; k < data_->ncon; ++k) {
    const mjContact& c = data_->contact[k];
    if (is_hand_[static_cast<size_t>(m->geom_bodyid[c.geom1])] != is_hand_[static_cast<size_t>(m->geom_bodyid[c.geom2])])
      deepest = std::max(deepest, -c.dist);
  }
  return deepest;
}

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> FloatingHand::handObjectContacts() const {
  const mjModel* m = model_.get();
  const Eigen::Isometry3d T_object_world = (bodyPose(object_body_)).inverse();
  const auto isHand = [&](int b) { return is_hand_[static_cast<size_t>(b)]; };
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  for (int k = 0; k < data_->ncon; ++k) {
    const mjContact& c = data_->contact[k];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    if (isHand(b1) == isHand(b2) || (isHand(b1) ? b2 : b1) == 0) continue;
    // MuJoCo's normal points from geom1 to geom2: turned to point from the hand into the object.
    Eigen::Vector3d n(c.frame[0], c.frame[1], c.frame[2]);
    if (!isHand(b1)) n = -n;
    out.emplace_back(T_object_world * Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]), T_object_world.linear() * n);
  }
  return out;
}

double FloatingHand::penetration(const Eigen::Isometry3d& T_object_palm, const std::string& shape) {
  reset(T_object_palm, posture(shape));
  return deepestHandContact();
}

FloatingHandResult FloatingHand::execute(const GraspMotion& motion) {
  try {
    return run(motion);
  } catch (const MujocoError& e) {
    // One motion's fault ends that motion only: a learning run samples thousands.
    FloatingHandResult r;
    r.outcome = GraspOutcome::kFaulted;
    r.reason = e.what();
    r.min_trigger_travel = world_->options.min_trigger_travel;
    return r;
  }
}

FloatingHandResult FloatingHand::run(const GraspMotion& motion) {
  const FloatingHandOptions& o = world_->options;
  const auto& closed = posture(motion.posture);
  const auto& preshape = posture(motion.preshape);
  FloatingHandResult r;
  r.min_trigger_travel = o.min_trigger_travel;
  // Collision of the open hand along the approach, without dynamics.
  for (int k = 0; k <= o.approach_checks; ++k) {
    const double s = o.approach_checks > 0 ? static_cast<double>(k) / o.approach_checks : 1.0;
    r.penetration = std::max(r.penetration, penetration(interpolate(motion.T_object_pregrasp, motion.T_object_grasp, s), motion.preshape));
  }
  if (r.penetration > o.max_penetration) {
    r.outcome = GraspOutcome::kCollided;
    r.reason = "the hand (" + motion.preshape + ") enters the object or the table on the approach by " + std::to_string(r.penetration) + " m";
    return r;
  }
  const double dt = model_->opt.timestep;
  const auto steps = [&](double seconds) { return std::max(1, static_cast<int>(std::ceil(seconds / dt))); };
  reset(motion.T_object_pregrasp, preshape);
  step(steps(o.settle_time));
  const double rest_z = bodyPose(object_body_).translation().z();
  for (int k = 1, n = steps(o.approach_time); k <= n; ++k) {
    placeHand(interpolate(motion.T_object_pregrasp, motion.T_object_grasp, smoothstep(static_cast<double>(k) / n)), false);
    step(1);
  }
  const auto observe = [&](const char* stage) {
    if (observer_) observer_(stage);
  };
  observe("grasp");
  for (int k = 1, n = steps(world_->sim.hands.close_time); k <= n; ++k) {
    setPosture(closed, smoothstep(static_cast<double>(k) / n));
    step(1);
  }
  step(steps(world_->sim.hands.settle_time));
  observe("closed");
  for (size_t i = 0; i < actuators_.size(); ++i) start_[i] = data_->ctrl[actuators_[i]];
  Eigen::Isometry3d T_lift = motion.T_object_grasp;
  for (int k = 1, n = steps(o.lift_time); k <= n; ++k) {
    // The lift is along the world's up, which is the object frame's z at rest.
    T_lift.translation() = motion.T_object_grasp.translation() + o.lift * smoothstep(static_cast<double>(k) / n) * Eigen::Vector3d::UnitZ();
    placeHand(T_lift, false);
    step(1);
  }
  observe("lifted");
  const Eigen::Isometry3d T_hand_object0 = bodyPose(mount_body_).inverse() * bodyPose(object_body_);
  step(steps(o.hold_time));
  observe("held");
  const auto measure = [&] {
    const Eigen::Isometry3d T_hand_object = bodyPose(mount_body_).inverse() * bodyPose(object_body_);
    r.slip = (T_hand_object.translation() - T_hand_object0.translation()).norm();
    r.slip_angle = angleOf(T_hand_object0.linear().transpose() * T_hand_object.linear());
    r.lift = bodyPose(object_body_).translation().z() - rest_z;
    r.held = r.lift >= o.min_lift_fraction * o.lift && !handObjectContacts().empty() && r.slip <= o.max_slip;
    if (r.lift < o.min_lift_fraction * o.lift) {
      r.outcome = GraspOutcome::kNotLifted;
      r.reason = "the object rose " + std::to_string(r.lift) + " m of the " + std::to_string(o.lift) + " m lift";
    } else if (!r.held) {
      r.outcome = GraspOutcome::kSlipped;
      r.reason = "the object moved " + std::to_string(r.slip) + " m / " + std::to_string(r.slip_angle) +
                 " rad in the hand over the hold";
    }
  };
  measure();
  r.sim_time = data_->time;
  if (!r.held) return r;
  r.outcome = GraspOutcome::kHeld;

  if (motion.trigger && trigger_qpos_.empty()) {
    r.reason = "the motion pulls a trigger but '" + world_->instance.name + "' has none";
  } else if (motion.trigger) {
    for (int k = 1, n = steps(o.trigger_time); k <= n; ++k) {
      setPosture(o.trigger_posture, smoothstep(static_cast<double>(k) / n));
      step(1);
    }
    step(steps(o.trigger_settle));
    observe("trigger");
    for (size_t t = 0; t < trigger_qpos_.size(); ++t)
      r.trigger_travel = std::max(r.trigger_travel, data_->qpos[trigger_qpos_[t]] / world_->instance.triggers[t].travel);
    measure();
    r.sim_time = data_->time;
    if (!r.held) {
      r.reason = "pulling the trigger: " + r.reason;
      return r;
    }
    r.functional = r.trigger_travel >= o.min_trigger_travel;
    if (!r.functional)
      r.reason = "the index finger moved the trigger by " + std::to_string(r.trigger_travel) + " of its travel (at least " +
                 std::to_string(o.min_trigger_travel) + ")";
  } else if (!motion.region.empty()) {
    const auto& regions = world_->instance.functional;
    const auto region = std::find_if(regions.begin(), regions.end(), [&](const auto& f) { return f.name == motion.region; });
    if (region == regions.end())
      throw std::invalid_argument("floating hand: '" + world_->instance.name + "' has no functional region '" + motion.region + "'");
    std::vector<Eigen::Vector3d> normals;
    for (const auto& [p, n] : handObjectContacts())
      if (region->distanceToCore(p) <= region->radius + o.region_margin) normals.push_back(n);
    double widest = 0.0;
    for (size_t a = 0; a < normals.size(); ++a)
      for (size_t b = a + 1; b < normals.size(); ++b)
        widest = std::max(widest, std::acos(std::clamp(normals[a].dot(normals[b]), -1.0, 1.0)));
    r.functional = widest >= o.handle_min_angle;
    if (!r.functional)
      r.reason = "the hand touches '" + motion.region + "' with " + std::to_string(normals.size()) +
                 " contacts whose normals span " + std::to_string(widest) + " rad (at least " +
                 std::to_string(o.handle_min_angle) + ": from both sides)";
  } else {
    r.reason = "no functional constraint: the motion pulls no trigger and names no region";
  }
  if (r.functional) r.outcome = GraspOutcome::kFunctional;
  return r;
}

std::vector<std::uint8_t> FloatingHand::render(int width, int height, double azimuth) {
  if (!camera_) {
    SimKinectOptions k;
    k.intrinsics = world_->sim.kinect;
    k.noise = world_->sim.kinect_noise;
    camera_ = std::make_unique<SimKinect>(model_.get(), k);
  }
  ViewCamera view;
  view.lookat = world_->T_world_object.translation() + Eigen::Vector3d(0, 0, 0.1);
  view.distance = 0.7;
  view.azimuth = azimuth;
  view.elevation = -25.0;
  return camera_->renderRgb(data_.get(), width, height, view);
}

}  // namespace dualpick::sim
