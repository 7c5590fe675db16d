// The pick loop (pick_pipeline.h). Each stage is a short block that either fills the result and
// goes on or records its failure and returns; the order is the loop's.
#include "dualpick/core/pipeline/pick_pipeline.h"

#include <algorithm>
#include <map>
#include <random>
#include <tuple>
#include <chrono>
#include <functional>
#include <cmath>
#include <stdexcept>

#include "dualpick/core/collision/collision_checker.h"
#include "dualpick/core/perception/free_space.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/planning/checker_distance.h"

namespace dualpick::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The planned joints: both arms, in the planning problem's order.
const std::vector<std::string>& armJoints() {
  static const std::vector<std::string> names = planning::DualArmProblem{}.joints;
  return names;
}

// The robot model's coordinates from a joint state (joints it does not report stay 0).
Eigen::VectorXd fullConfiguration(const kinematics::RobotModel& model, const robot::JointState& state) {
  Eigen::VectorXd q = model.zeroConfiguration();
  for (std::size_t i = 0; i < state.names.size(); ++i)
    if (model.hasJoint(state.names[i])) {
      const auto& j = model.joints()[static_cast<std::size_t>(model.jointIndex(state.names[i]))];
      if (j.q_index >= 0) q[j.q_index] = state.position[static_cast<Eigen::Index>(i)];
    }
  model.applyMimic(q);
  return q;
}

Eigen::VectorXd armsOf(const kinematics::RobotModel& model, const Eigen::VectorXd& q) {
  Eigen::VectorXd a(static_cast<Eigen::Index>(armJoints().size()));
  for (std::size_t i = 0; i < armJoints().size(); ++i)
    a[static_cast<Eigen::Index>(i)] = q[model.joints()[static_cast<std::size_t>(model.jointIndex(armJoints()[i]))].q_index];
  return a;
}

Eigen::VectorXd armVelocityLimits(const kinematics::RobotModel& model) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(armJoints().size()));
  for (std::size_t i = 0; i < armJoints().size(); ++i)
    v[static_cast<Eigen::Index>(i)] = model.joints()[static_cast<std::size_t>(model.jointIndex(armJoints()[i]))].velocity;
  return v;
}

// Self-collision, the table, what else the detector saw on it (`scene`, base frame, one point
// per voxel) and (optionally) the reconstructed object.
std::unique_ptr<planning::CheckerDistance> obstacles(const kinematics::RobotModel& model, const PickOptions& o,
                                                     const Eigen::Isometry3d& T_root_base,
                                                     const Eigen::MatrixXd* object_points, const Eigen::MatrixXd& scene) {
  collision::Environment env;
  if (scene.rows() > 0) {
    std::vector<Eigen::Vector3d> points_root;
    points_root.reserve(static_cast<std::size_t>(scene.rows()));
    for (Eigen::Index i = 0; i < scene.rows(); ++i) points_root.push_back(T_root_base * Eigen::Vector3d(scene.row(i).transpose()));
    env.addPointCloud("scene", points_root, o.detection.obstacles.voxel);
  }
  const TableRegion& t = o.detection.table;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.5 * (t.min_x + t.max_x), 0.5 * (t.min_y + t.max_y), t.top_z - 0.5 * o.table_thickness);
  env.addBox("table_top", T_root_base * T, Eigen::Vector3d(t.max_x - t.min_x, t.max_y - t.min_y, o.table_thickness));
  if (object_points && object_points->rows() > 0 && o.object_spheres > 0) {
    const Eigen::Index n = object_points->rows();
    const int count = std::max(1, std::min<int>(o.object_spheres, static_cast<int>(n)));
    for (int k = 0; k < count; ++k) {
      const Eigen::Index i = static_cast<Eigen::Index>(static_cast<double>(k) * static_cast<double>(n) / count);
      env.addSphere("object_" + std::to_string(k), T_root_base * Eigen::Vector3d(object_points->row(i).transpose()),
                    o.object_sphere_radius);
    }
  }
  collision::CollisionOptions co;
  co.max_distance = 2.0 * o.planning.costs.d_safe;
  return std::make_unique<planning::CheckerDistance>(collision::CollisionChecker(model, env, co));
}

// A hand's way, from s = 0 (where it is) to s = 1.
using HandPath = std::function<Eigen::Isometry3d(double s)>;

// A rigid motion of the world carrying both hands (so their relative pose, the closure, holds
// throughout): by s * shift and turned by s * rotation (axis times angle) about `centre`.
struct PairMotion {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();

  Eigen::Isometry3d at(double s) const {
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    const double angle = s * rotation.norm();
    if (angle > 0.0) M.linear() = Eigen::AngleAxisd(angle, rotation.normalized()).toRotationMatrix();
    M.translation() = centre + s * shift - M.linear() * centre;
    return M;
  }
};

// One way up for the lift (FreeIk::lift): besides the rise, a shift in the root frame (x forward,
// y left) and a turn (axis times angle, root frame) about the hands' middle.
struct LiftWay {
  double dx = 0.0, dy = 0.0;  // m
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
};

// In the order tried: straight up; drawn back towards the body (a lift far out at the edge of
// the reach, as the watering cans' top handle at x 0.95, often has no configuration straight
// above), forward or sideways; turned about the vertical; tilted about x or y (drill_test_01's
// right forearm and drill_test_00's left wrist reach their roll limits on every way up without
// a turn).
const std::vector<LiftWay>& liftWays() {
  static const std::vector<LiftWay> ways = [] {
    std::vector<LiftWay> w = {{0.0, 0.0},  {-0.05, 0.0},  {-0.10, 0.0},  {0.05, 0.0},
                              {0.0, 0.05}, {0.0, -0.05}, {-0.05, 0.05}, {-0.05, -0.05}};
    for (const double dx : {0.0, -0.05})
      for (const double yaw : {0.2, -0.2}) w.push_back({dx, 0.0, Eigen::Vector3d(0.0, 0.0, yaw)});
    for (const double yaw : {0.1, -0.1, 0.35, -0.35}) w.push_back({0.0, 0.0, Eigen::Vector3d(0.0, 0.0, yaw)});
    for (const double tilt : {0.15, -0.15}) w.push_back({0.0, 0.0, Eigen::Vector3d(tilt, 0.0, 0.0)});
    for (const double tilt : {0.15, -0.15}) w.push_back({0.0, 0.0, Eigen::Vector3d(0.0, tilt, 0.0)});
    return w;
  }();
  return ways;
}

// IK whose solutions are free of collisions (self and table; the object is allowed at the
// grasp). One arm after the other (the left first, the right with the left in place), each
// from the given configuration first, then from seeded random ones: an arm's retries do not
// depend on the other arm's luck.
class FreeIk {
 public:
  FreeIk(const kinematics::RobotModel& model, const PickOptions& o, const Eigen::Isometry3d& T_root_base,
         const Eigen::MatrixXd& scene)
      : model_(model), o_(o), checker_(obstacles(model, o, T_root_base, nullptr, scene)) {}

  // Empty on success, else "<what>: <arm>: <last failure>".
  std::string operator()(const Eigen::Isometry3d& left, const Eigen::Isometry3d& right, const Eigen::VectorXd& seed_q,
                         const char* what, kinematics::IkResult& out) {
    return bothArms(left, right, seed_q, what, out, [this](const char* link, const Eigen::Isometry3d& target,
                                                           const Eigen::VectorXd& q, kinematics::IkResult& r) {
      return solveArm(link, target, q, r);
    });
  }

  // Both hands carried from their poses at seed_q by the rigid motion `motion` (s = 0 to 1; the
  // closure holds at every step), each followed as followArm does: empty on success.
  // path (optional): the configurations of the steps, both arms at the same step together (the
  // hands moved by the same fraction of their way), the last one out.q.
  std::string follow(const PairMotion& motion, const Eigen::VectorXd& seed_q, const char* what, kinematics::IkResult& out,
                     std::vector<Eigen::VectorXd>* path = nullptr) {
    const auto poses = kinematics::linkPoses(model_, seed_q);
    const auto carried = [&](const char* link) {
      const Eigen::Isometry3d start = poses[static_cast<std::size_t>(model_.linkIndex(link))];
      return HandPath([&motion, start](double s) { return motion.at(s) * start; });
    };
    std::map<std::string, std::vector<Eigen::VectorXd>> steps;
    const std::string failure = bothArms(motion.at(1.0) * poses[static_cast<std::size_t>(model_.linkIndex(kinematics::kLeftHandLink))],
                                         motion.at(1.0) * poses[static_cast<std::size_t>(model_.linkIndex(kinematics::kRightHandLink))],
                                         seed_q, what, out,
                                         [&](const char* link, const Eigen::Isometry3d&, const Eigen::VectorXd& q,
                                             kinematics::IkResult& r) {
                                           return followPath(link, carried(link), q, r, path ? &steps[link] : nullptr);
                                         });
    if (!failure.empty() || !path) return failure;
    const auto& l = steps[kinematics::kLeftHandLink];
    const auto& r = steps[kinematics::kRightHandLink];
    path->clear();
    for (std::size_t i = 0; i < std::max(l.size(), r.size()); ++i) {
      Eigen::VectorXd q = out.q;
      for (const auto& [link, arm] : {std::make_pair(kinematics::kLeftHandLink, &l), std::make_pair(kinematics::kRightHandLink, &r)})
        if (!arm->empty())
          for (const int c : armCoordinates(link)) q[c] = (*arm)[std::min(i, arm->size() - 1)][c];
      path->push_back(q);
    }
    return failure;
  }

  // Pre-grasps and grasps: each arm's pre-grasp from the seeds (as operator()), accepted only
  // when the grasp follows from it. Why: a grasp solved on its own may lie on another branch of
  // the arm (several radians away on one joint), and the joint-space approach between the two
  // then swings the hand about instead of moving it 10 cm along the line.
  std::string approach(const shape::ControlPoses& g, const Eigen::VectorXd& seed_q, kinematics::IkResult& pre,
                       kinematics::IkResult& grasp) {
    Eigen::VectorXd q_pre = seed_q, q_grasp = seed_q;
    for (const auto& [link, pre_target, grasp_target, side] :
         {std::make_tuple(kinematics::kLeftHandLink, &g.left_pregrasp, &g.left_grasp, "left hand"),
          std::make_tuple(kinematics::kRightHandLink, &g.right_pregrasp, &g.right_grasp, "right hand")}) {
      const std::vector<int> coords = armCoordinates(link);
      const Accept grasp_follows = [&, link = link, grasp_target = grasp_target](const Eigen::VectorXd& q) {
        Eigen::VectorXd start = q_grasp;
        for (const int c : coords) start[c] = q[c];
        const std::string failure = followArm(link, *grasp_target, start, grasp);
        return failure.empty() ? failure : "the grasp does not follow from the pre-grasp: " + failure;
      };
      const std::string failure = solveArm(link, *pre_target, q_pre, pre, grasp_follows);
      if (!failure.empty()) return std::string("pre-grasp: ") + side + ": " + failure;
      q_pre = pre.q;
      q_grasp = grasp.q;
    }
    return "";
  }

  // Both hands raised by `height` from their poses at seed_q, carried together (the closure
  // holds), followed from seed_q so that the lift stays on the grasp's branches. The ways up
  // (liftWays) in order, each at full height, then at 85 % (a drill's arms reach a shoulder or
  // elbow limit on the way); else solved from the seeds at full height (a plan from a
  // configuration on another branch rarely keeps the closure).
  // path: the followed steps (follow's), empty when the lift was solved from the seeds.
  std::string lift(double height, const Eigen::VectorXd& seed_q, kinematics::IkResult& out,
                   std::vector<Eigen::VectorXd>* path = nullptr) {
    const auto poses = kinematics::linkPoses(model_, seed_q);
    const Eigen::Isometry3d& left = poses[static_cast<std::size_t>(model_.linkIndex(kinematics::kLeftHandLink))];
    const Eigen::Isometry3d& right = poses[static_cast<std::size_t>(model_.linkIndex(kinematics::kRightHandLink))];
    const auto motion = [&](double dz, const LiftWay& w) {
      PairMotion m;
      m.centre = 0.5 * (left.translation() + right.translation());
      m.shift = Eigen::Vector3d(w.dx, w.dy, dz);
      m.rotation = w.rotation;
      return m;
    };
    for (const double fraction : {1.0, 0.85})
      for (const LiftWay& w : liftWays())
        if (follow(motion(fraction * height, w), seed_q, "lift", out, path).empty()) return "";
    if (path) path->clear();
    std::string first;
    for (std::size_t k = 0; k < 3; ++k) {  // straight up and drawn back
      const PairMotion m = motion(height, liftWays()[k]);
      const std::string failure = (*this)(m.at(1.0) * left, m.at(1.0) * right, seed_q, "lift", out);
      if (failure.empty()) return "";
      if (first.empty()) first = failure;
    }
    return first;
  }

 private:
  // A further test of an IK solution (empty: accepted, else why not).
  using Accept = std::function<std::string(const Eigen::VectorXd&)>;
  using ArmSolve =
      std::function<std::string(const char* link, const Eigen::Isometry3d&, const Eigen::VectorXd&, kinematics::IkResult&)>;

  // The left arm, then the right with the left in place.
  std::string bothArms(const Eigen::Isometry3d& left, const Eigen::Isometry3d& right, const Eigen::VectorXd& seed_q,
                       const char* what, kinematics::IkResult& out, const ArmSolve& solve) {
    Eigen::VectorXd q = seed_q;
    for (const auto& [link, target, side] : {std::make_tuple(kinematics::kLeftHandLink, &left, "left hand"),
                                             std::make_tuple(kinematics::kRightHandLink, &right, "right hand")}) {
      const std::string failure = solve(link, *target, q, out);
      if (!failure.empty()) return std::string(what) + ": " + side + ": " + failure;
      q = out.q;
    }
    return "";
  }

  std::string solveArm(const char* link, const Eigen::Isometry3d& target, const Eigen::VectorXd& seed_q,
                       kinematics::IkResult& out, const Accept& accept = nullptr) {
    std::string last;
    const std::vector<std::string> joints = kinematics::defaultArmJoints(model_, link);
    const std::vector<bool> moved = linksMovedBy(joints);
    const std::vector<Eigen::VectorXd> seeds = seedsNear(link, joints, target, seed_q);
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      kinematics::IkOptions ik = o_.ik;
      ik.seed = o_.ik.seed + static_cast<unsigned>(k);
      out = kinematics::solveArm(model_, link, joints, target, seeds[k], ik);
      if (!out.ok()) {
        last = out.reason;
        continue;
      }
      last = collisionOf(out.q, moved);
      if (last.empty() && accept) last = accept(out.q);
      if (last.empty()) return "";
    }
    return last;
  }

  // One hand from its pose at seed_q to `target` along the straight line (positions linear,
  // orientations slerped), as followPath. Empty on success.
  std::string followArm(const char* link, const Eigen::Isometry3d& target, const Eigen::VectorXd& seed_q,
                        kinematics::IkResult& out, std::vector<Eigen::VectorXd>* steps_out = nullptr) {
    const Eigen::Isometry3d start = kinematics::linkPoses(model_, seed_q)[static_cast<std::size_t>(model_.linkIndex(link))];
    const Eigen::Quaterniond q0(start.linear()), q1(target.linear());
    return followPath(link, [&](double s) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = q0.slerp(s, q1).toRotationMatrix();
      T.translation() = (1.0 - s) * start.translation() + s * target.translation();
      return T;
    }, seed_q, out, steps_out);
  }

  // One hand from its pose at seed_q along `way` (way(0) is that pose) in steps of at most
  // PickOptions::follow_step between way(0) and way(1), each step's IK from the previous one
  // without restarts, so that the arm stays on its branch; the end must be free of collisions.
  // Empty on success.
  std::string followPath(const char* link, const HandPath& way, const Eigen::VectorXd& seed_q, kinematics::IkResult& out,
                         std::vector<Eigen::VectorXd>* steps_out = nullptr) {
    if (steps_out) steps_out->clear();
    const std::vector<std::string> joints = kinematics::defaultArmJoints(model_, link);
    const Eigen::Isometry3d start = way(0.0), target = way(1.0);
    const double distance = (target.translation() - start.translation()).norm();
    const double angle = Eigen::Quaterniond(start.linear()).angularDistance(Eigen::Quaterniond(target.linear()));
    const int steps = std::max(1, static_cast<int>(std::ceil(std::max(distance / o_.follow_step[0], angle / o_.follow_step[1]))));
    // The steps between only keep the arm on its branch: 5x the final tolerances.
    constexpr double kBetweenSlack = 5.0;
    kinematics::IkOptions between = o_.ik, last = o_.ik;
    between.restarts = last.restarts = 0;
    between.position_tolerance *= kBetweenSlack;
    between.rotation_tolerance *= kBetweenSlack;
    Eigen::VectorXd q = seed_q;
    for (int i = 1; i <= steps; ++i) {
      const kinematics::IkOptions& ik = i == steps ? last : between;
      out = kinematics::solveArm(model_, link, joints, way(static_cast<double>(i) / steps), q, ik);
      if (!out.ok()) {
        std::string limits;
        for (const auto& name : joints) {
          const auto& j = model_.joints()[static_cast<std::size_t>(model_.jointIndex(name))];
          if (q[j.q_index] < j.lower + 0.02 || q[j.q_index] > j.upper - 0.02) limits += " " + name;
        }
        return "no configuration at step " + std::to_string(i) + " of " + std::to_string(steps) + " (" + out.reason +
               (limits.empty() ? "" : "; at a limit:" + limits) + ")";
      }
      q = out.q;
      if (steps_out) steps_out->push_back(q);
    }
    return collisionOf(q, linksMovedBy(joints));
  }

  // Why q is refused: its deepest collision among the links `moved`, named; empty when free.
  std::string collisionOf(const Eigen::VectorXd& q, const std::vector<bool>& moved) {
    std::vector<double> per_link;
    const int worst = clearance(q, moved, per_link);
    if (worst < 0) return "";
    const std::string& name = model_.links()[static_cast<std::size_t>(worst)].name;
    const collision::DistanceResult closest = checker_->checker().minDistance();
    const std::string other = closest.first == name ? closest.second : closest.second == name ? closest.first : "";
    return "in collision (" + name + (other.empty() ? "" : " with " + other) + ", " +
           std::to_string(static_cast<int>(std::lround(-1000.0 * per_link[static_cast<std::size_t>(worst)]))) +
           " mm deep)";
  }

  std::vector<int> armCoordinates(const char* link) const {
    std::vector<int> c;
    for (const auto& name : kinematics::defaultArmJoints(model_, link))
      c.push_back(model_.joints()[static_cast<std::size_t>(model_.jointIndex(name))].q_index);
    return c;
  }

  // The link of this arm deepest in a collision, or -1 when all its links are free; per_link
  // gets every link's distance. Only this arm's links count: the other arm may
  // still be where the seed had it.
  int clearance(const Eigen::VectorXd& q, const std::vector<bool>& moved, std::vector<double>& per_link) {
    checker_->checker().setLinkPoses(kinematics::linkPoses(model_, q));
    checker_->checker().linkDistances(per_link);
    int worst = -1;
    for (std::size_t i = 0; i < per_link.size(); ++i)
      if (moved[i] && per_link[i] <= 0.0 && (worst < 0 || per_link[i] < per_link[static_cast<std::size_t>(worst)]))
        worst = static_cast<int>(i);
    return worst;
  }

  // The seeds of one arm's solves: the given configuration, then the configurations of a fixed
  // random sample of the arm whose hand pose is nearest the target (they lie on the branches
  // that reach it, elbows where the sample had them, instead of anywhere).
  std::vector<Eigen::VectorXd> seedsNear(const char* link, const std::vector<std::string>& joints,
                                         const Eigen::Isometry3d& target, const Eigen::VectorXd& seed_q) {
    constexpr int kSampleSize = 3000;
    constexpr double kMetresPerRadian = 0.1;
    auto& sample = samples_[link];
    const int tip = model_.linkIndex(link);
    std::vector<int> qi;
    for (const auto& name : joints) qi.push_back(model_.joints()[static_cast<std::size_t>(model_.jointIndex(name))].q_index);
    if (sample.empty()) {
      std::mt19937 rng(o_.ik.seed);
      const Eigen::VectorXd lo = model_.lowerLimits(), hi = model_.upperLimits();
      Eigen::VectorXd q = seed_q;
      for (int n = 0; n < kSampleSize; ++n) {
        Eigen::VectorXd arm(static_cast<Eigen::Index>(qi.size()));
        for (std::size_t c = 0; c < qi.size(); ++c) {
          arm[static_cast<Eigen::Index>(c)] = std::uniform_real_distribution<double>(lo[qi[c]], hi[qi[c]])(rng);
          q[qi[c]] = arm[static_cast<Eigen::Index>(c)];
        }
        sample.push_back({arm, kinematics::linkPoses(model_, q)[static_cast<std::size_t>(tip)]});
      }
    }
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t n = 0; n < sample.size(); ++n) {
      const Eigen::Isometry3d& T = sample[n].second;
      const double angle = Eigen::AngleAxisd(T.linear().transpose() * target.linear()).angle();
      order.push_back({(T.translation() - target.translation()).norm() + kMetresPerRadian * angle, n});
    }
    const std::size_t keep = std::min<std::size_t>(static_cast<std::size_t>(o_.ik_collision_retries), order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end());
    std::vector<Eigen::VectorXd> seeds = {seed_q};
    for (std::size_t k = 0; k < keep; ++k) {
      Eigen::VectorXd q = seed_q;
      for (std::size_t c = 0; c < qi.size(); ++c) q[qi[c]] = sample[order[k].second].first[static_cast<Eigen::Index>(c)];
      seeds.push_back(q);
    }
    return seeds;
  }

  // Per link: whether one of `joints` is between it and the root.
  std::vector<bool> linksMovedBy(const std::vector<std::string>& joints) const {
    const auto& links = model_.links();
    std::vector<bool> moved(links.size(), false);
    for (std::size_t i = 0; i < links.size(); ++i) {  // parents come before children
      const int pj = links[i].parent_joint;
      if (pj < 0) continue;
      const auto& j = model_.joints()[static_cast<std::size_t>(pj)];
      moved[i] = std::find(joints.begin(), joints.end(), j.name) != joints.end() ||
                 (j.parent_link >= 0 && moved[static_cast<std::size_t>(j.parent_link)]);
    }
    return moved;
  }

  const kinematics::RobotModel& model_;
  const PickOptions& o_;
  std::unique_ptr<planning::CheckerDistance> checker_;
  std::map<std::string, std::vector<std::pair<Eigen::VectorXd, Eigen::Isometry3d>>> samples_;  // per hand link
};

Eigen::Isometry3d rootToBase(const kinematics::RobotModel& model, const PickOptions& o, const Eigen::VectorXd& q) {
  if (!model.hasLink(o.base_link)) throw std::invalid_argument("runPick: options.base_link '" + o.base_link + "' is not a link of the model");
  return kinematics::linkPoses(model, q)[static_cast<std::size_t>(model.linkIndex(o.base_link))];
}

// The approach's and the lift's planning options: the velocity limits scaled by approach_speed.
planning::PlanningOptions slowOptions(const PickOptions& o) {
  planning::PlanningOptions slow = o.planning;
  slow.velocity_scale = o.approach_speed;
  return slow;
}

// The torso joint (options.torso_joint); throws naming the option when the model has no such
// movable joint.
const kinematics::Joint& torsoJoint(const kinematics::RobotModel& model, const PickOptions& o) {
  if (model.hasJoint(o.torso_joint)) {
    const kinematics::Joint& j = model.joints()[static_cast<std::size_t>(model.jointIndex(o.torso_joint))];
    if (j.q_index >= 0) return j;
  }
  throw std::invalid_argument("runPick: options.torso_joint '" + o.torso_joint + "' is not a movable joint of the model");
}

// Whether the robot turns from `from` to `to` (the torso alone) clear of itself and the table,
// checked at torso_checks configurations along the way.
bool turnIsFree(const kinematics::RobotModel& model, const PickOptions& o, planning::CheckerDistance& checker,
                const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  for (int k = 1; k <= std::max(1, o.torso_checks); ++k) {
    const Eigen::VectorXd q = from + (to - from) * (static_cast<double>(k) / std::max(1, o.torso_checks));
    if (checker.minDistance(kinematics::linkPoses(model, q)) <= 0.0) return false;
  }
  return true;
}

robot::JointTrajectory holdTrajectory(const Eigen::VectorXd& q, double seconds) {
  robot::JointTrajectory t;
  t.joint_names = armJoints();
  t.times = {0.0, seconds};
  t.positions = {q, q};
  return t;
}

class Trial {
 public:
  Trial(PickResult& result, const std::function<void(Stage)>& on_stage) : r_(result), on_stage_(on_stage) {}
  Clock::time_point start(Stage stage) {
    if (on_stage_) on_stage_(stage);
    return Clock::now();
  }
  // Records a stage; returns its ok so the caller can stop at the first failure.
  bool record(Stage stage, Clock::time_point start, bool ok, const std::string& reason = "") {
    r_.stages.push_back({stage, ok, since(start), ok ? std::string() : reason});
    if (!ok) {
      r_.failed_stage = stage;
      r_.reason = std::string(toString(stage)) + ": " + reason;
    }
    return ok;
  }

 private:
  PickResult& r_;
  const std::function<void(Stage)>& on_stage_;
};

void executeGrasp(robot::RobotInterface& robot, const kinematics::RobotModel& model, const planning::PlannerEntry& planner,
                  const PickOptions& o, PickResult& r, Clock::time_point approach_start,
                  const std::function<void(Stage)>& on_stage) {
  Trial trial(r, on_stage);
  Clock::time_point t = approach_start;
  const Eigen::Isometry3d T_root_base = rootToBase(model, o, fullConfiguration(model, robot.jointState()));
  FreeIk solveFree(model, o, T_root_base, r.detection.obstacle_points_base);
  planning::Termination termination;
  termination.time_limit_s = o.planning_time_limit_s;
  const planning::PlanningOptions slow = slowOptions(o);
  // From where the arms are: a loaded arm may have settled a little off the pre-grasp (0.06-0.07
  // rad on one joint, real_cans), beyond what a trajectory may start from.
  const Eigen::VectorXd q_at = armsOf(model, fullConfiguration(model, robot.jointState()))
                                   .cwiseMax(armsOf(model, model.lowerLimits()))
                                   .cwiseMin(armsOf(model, model.upperLimits()));
  const robot::ExecutionResult in =
      robot.execute(planning::timePlan(armJoints(), {q_at, r.q_grasp}, armVelocityLimits(model), slow));
  // A guarded move: stopping on contact with the object (a tracking error) ends the approach;
  // the hands close from there.
  const bool approached = in.ok() || in.status == robot::ExecutionStatus::kTrackingError;
  if (!trial.record(Stage::kApproach, t, approached, "approach: " + in.reason)) return;
  if (!in.ok()) r.stages.back().reason = "stopped on contact: " + in.reason;

  // Grasping: both hands close; each must stop on the object.
  t = trial.start(Stage::kGrasping);
  std::string grasp_failure;
  for (const robot::Arm arm : {robot::Arm::kLeft, robot::Arm::kRight}) {
    const robot::HandResult h = robot.closeHand(arm, o.posture, o.force_limit);
    const char* side = arm == robot::Arm::kLeft ? "left" : "right";
    if (!h.ok()) grasp_failure += std::string(side) + " hand: " + h.reason + "; ";
    else if (!robot.handState(arm).in_contact) grasp_failure += std::string(side) + " hand closed on nothing; ";
  }
  if (!trial.record(Stage::kGrasping, t, grasp_failure.empty(), grasp_failure)) return;

  // Lift with the closure constraint (the hands keep their relative pose), the table only.
  t = trial.start(Stage::kLift);
  auto lift_obstacles = obstacles(model, o, T_root_base, nullptr, r.detection.obstacle_points_base);
  planning::DualArmProblem up;
  up.model = &model;
  up.joints = armJoints();
  // From where the hands are now (they stopped on the object, not at the planned grasp): both
  // raised by lift_height (FreeIk::lift), so the closure holds exactly between start and goal.
  const Eigen::VectorXd q_held = fullConfiguration(model, robot.jointState());
  kinematics::IkResult lift_held;
  std::vector<Eigen::VectorXd> lift_path;
  const std::string lift_failure =
      solveFree.lift(o.lift_height, q_held, lift_held, &lift_path);
  if (!trial.record(Stage::kLift, t, lift_failure.empty(), "ik: " + lift_failure)) return;
  r.stages.pop_back();
  r.q_lift = armsOf(model, lift_held.q);
  up.fixed_q = q_held;
  // A joint holding a load may stand a little past its limit; the plan starts from the limit.
  up.start = armsOf(model, q_held)
                 .cwiseMax(armsOf(model, model.lowerLimits()))
                 .cwiseMin(armsOf(model, model.upperLimits()));
  up.goal = r.q_lift;
  // The followed IK steps hold the closure all the way up; the straight line between start and
  // goal in joint space need not (drill_test_01 at yaw +0.25: no valid lift in 5 s from it).
  for (std::size_t i = 0; i + 1 < lift_path.size(); ++i) up.initial_path.push_back(armsOf(model, lift_path[i]));
  up.closure = true;
  up.obstacles = lift_obstacles.get();
  planning::PlanningOptions lift_options = o.planning;
  lift_options.velocity_scale = o.approach_speed;
  const planning::PlanResult lift_plan = planner.solve(up, lift_options, o.planner_config, termination);
  if (!trial.record(Stage::kLift, t, lift_plan.valid(),
                    "plan: " + std::string(planning::toString(lift_plan.status)) + ": " + lift_plan.reason))
    return;
  const robot::ExecutionResult lifted = robot.execute(lift_plan.trajectory);
  r.stages.pop_back();
  if (!trial.record(Stage::kLift, t, lifted.ok(), "execute: " + lifted.reason)) return;

  // Hold.
  t = trial.start(Stage::kHold);
  const robot::ExecutionResult held = robot.execute(holdTrajectory(r.q_lift, o.hold_time));
  if (!trial.record(Stage::kHold, t, held.ok(), held.reason)) return;
  r.completed = true;
}


}  // namespace

const char* toString(Stage stage) {
  switch (stage) {
    case Stage::kCapture: return "capture";
    case Stage::kSegmentation: return "segmentation";
    case Stage::kCloud: return "cloud";
    case Stage::kPose: return "pose";
    case Stage::kGrasp: return "grasp";
    case Stage::kIk: return "ik";
    case Stage::kTrajectory: return "trajectory";
    case Stage::kApproach: return "approach";
    case Stage::kGrasping: return "grasping";
    case Stage::kLift: return "lift";
    case Stage::kHold: return "hold";
  }
  return "?";
}

PickResult runPick(robot::RobotInterface& robot, const PickModels& models, const PickRequest& request,
                   const PickOptions& o) {
  if (!models.robot) throw std::invalid_argument("runPick: no robot model");
  const auto space = models.shape_spaces.find(request.category);
  if (space == models.shape_spaces.end() || !space->second)
    throw std::invalid_argument("runPick: no shape space for category '" + request.category + "'");
  const shape::ShapeSpaceModel& shape_model = *space->second;
  const kinematics::RobotModel& model = *models.robot;
  const planning::PlannerEntry& planner = planning::planner(o.planner);  // throws listing the names
  const DetectorEntry& detector_entry = pipeline::detector(o.detector);
  std::unique_ptr<ObjectDetector> detector = detector_entry.make(o.detection);

  PickResult r;
  Trial trial(r, request.on_stage);
  const Clock::time_point pipeline_start = Clock::now();

  // Capture.
  Clock::time_point t = trial.start(Stage::kCapture);
  robot::CaptureRequest capture;
  capture.colour = detector_entry.reads_colour;
  const robot::FrameResult frame = robot.captureRgbd(capture);
  if (!trial.record(Stage::kCapture, t, frame.ok, frame.reason)) return r;

  // Detection: segmentation, cloud, pose (their own times from the detector).
  t = trial.start(Stage::kSegmentation);
  r.detection = detector->detect(frame.frame, request.category);
  const Detection& d = r.detection;
  r.times_s["segmentation"] = d.segmentation_s;
  r.times_s["pose"] = d.cloud_s + d.pose_s;
  r.stages.push_back({Stage::kSegmentation, d.status != DetectionStatus::kInvalidInput && d.status != DetectionStatus::kModelError,
                      d.segmentation_s, ""});
  if (!r.stages.back().ok) {
    r.stages.back().reason = d.reason;
    r.failed_stage = Stage::kSegmentation;
    r.reason = "segmentation: " + d.reason;
    return r;
  }
  r.stages.push_back({Stage::kCloud, d.ok(), d.cloud_s, d.ok() ? "" : d.reason});
  if (!d.ok()) {
    r.failed_stage = Stage::kCloud;
    r.reason = "cloud: " + d.reason;
    return r;
  }
  Eigen::Isometry3d T_initial = d.T_base_object;
  double pose_s = d.pose_s;
  if (request.T_base_object_prior) {
    T_initial = *request.T_base_object_prior;
  } else {
    // The detector's yaw (a principal axis) chosen again on the category's whole shape.
    t = Clock::now();
    const perception::TemplateYawResult fit = perception::fitTemplateYaw(d.points_base, shape_model.canonical, T_initial, o.template_yaw);
    pose_s += since(t);
    r.times_s["pose"] += since(t);
    if (!fit.ok()) {
      r.stages.push_back({Stage::kPose, false, pose_s, "template yaw: " + fit.reason});
      r.failed_stage = Stage::kPose;
      r.reason = "pose: template yaw: " + fit.reason;
      return r;
    }
    T_initial = fit.T_base_object;
  }
  r.stages.push_back({Stage::kPose, true, pose_s, ""});

  // Grasp: registration and transfer (the control poses in the base frame).
  t = trial.start(Stage::kGrasp);
  const robot::JointState state = robot.jointState();
  const Eigen::VectorXd q_now = fullConfiguration(model, state);
  const Eigen::Isometry3d T_root_base = rootToBase(model, o, q_now);
  const shape::RegistrationOptions registration = forCategory(o.registration, request.category);
  shape::ViewEvidence evidence;
  if (registration.free_space_weight > 0.0) evidence.free_space = perception::freeSpacePull(frame.frame, o.free_space_pull_options);
  if (registration.unseen_weight > 0.0) evidence.unseen = perception::unseenRays(frame.frame, d.depthless_pixels, o.unseen_rays);
  r.registration = shape::registerView(shape_model, d.points_base, T_initial, registration, evidence);
  // The other of the two poses (the one turned half round, or the first when the turned one was
  // kept): the pick may fall back on it below.
  std::optional<shape::RegistrationResult> other_pose;
  if (!request.T_base_object_prior && o.half_turn_check && r.registration.ok()) {
    // The pose turned half round about the table normal, registered too; kept when the camera
    // saw through its reconstruction clearly less.
    Eigen::Isometry3d T_turned = T_initial;
    T_turned.linear() = T_initial.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    shape::RegistrationResult turned = shape::registerView(shape_model, d.points_base, T_turned, registration, evidence);
    r.free_space[0] = perception::freeSpaceViolations(r.registration.shape_base, frame.frame, o.free_space).fraction();
    if (turned.ok()) {
      r.free_space[1] = perception::freeSpaceViolations(turned.shape_base, frame.frame, o.free_space).fraction();
      if (r.free_space[1] < o.half_turn_ratio * r.free_space[0]) {
        std::swap(r.registration, turned);
        r.half_turned = true;
      }
      const double kept = r.free_space[r.half_turned ? 1 : 0], other = r.free_space[r.half_turned ? 0 : 1];
      if (o.half_turn_fallback_ratio > 0.0 && other <= o.half_turn_fallback_ratio * kept) other_pose = std::move(turned);
    }
  }
  const double grasp_registration_s = since(t);
  if (!trial.record(Stage::kGrasp, t, r.registration.ok(), r.registration.reason)) return r;
  const GraspTargets targets =
      pressed(request.oracle_grasps ? *request.oracle_grasps : graspTargets(r.registration, o.nominal_bar_radius), o.press);

  // IK: both pre-grasps near the current configuration, the grasps from there, the lift above;
  // else with the torso turned (options.torso_yaws); else for the other pose.
  t = trial.start(Stage::kIk);
  GraspConfigurations ik = solveGraspIk(model, targets, q_now, o, d.obstacle_points_base);
  if (!ik.failure.empty() && other_pose && !request.oracle_grasps) {
    GraspConfigurations other_ik =
        solveGraspIk(model, pressed(graspTargets(*other_pose, o.nominal_bar_radius), o.press), q_now, o, d.obstacle_points_base);
    if (other_ik.failure.empty()) {
      ik = std::move(other_ik);
      r.registration = std::move(*other_pose);
      r.half_turned = !r.half_turned;
      r.turned_for_reach = true;
    }
  }
  const Eigen::VectorXd& q_plan = ik.q_start;  // the torso turned, when the IK turned it
  if (!trial.record(Stage::kIk, t, ik.failure.empty(), ik.failure)) return r;
  r.torso_turn = ik.torso_turn;
  r.q_pregrasp = ik.q_pregrasp;
  r.q_grasp = ik.q_grasp;
  r.q_lift = ik.q_lift;
  r.grasp_roll = ik.roll;
  r.times_s["grasp"] = grasp_registration_s + r.stages.back().time_s;

  // Trajectory to both pre-grasps around the table and the reconstructed object.
  t = trial.start(Stage::kTrajectory);
  const Eigen::MatrixXd& object_points = r.registration.shape_base;
  auto reach_obstacles = obstacles(model, o, T_root_base, &object_points, d.obstacle_points_base);
  planning::DualArmProblem reach;
  reach.model = &model;
  reach.joints = armJoints();
  reach.start = armsOf(model, q_now);
  reach.goal = r.q_pregrasp;
  reach.fixed_q = q_plan;
  reach.obstacles = reach_obstacles.get();
  planning::Termination termination;
  termination.time_limit_s = o.planning_time_limit_s;
  const planning::PlanResult plan = planner.solve(reach, o.planning, o.planner_config, termination);
  const bool planned = trial.record(Stage::kTrajectory, t, plan.valid(), std::string(planning::toString(plan.status)) + ": " + plan.reason);
  r.times_s["trajectory"] = r.stages.back().time_s;
  r.times_s["pipeline"] = since(pipeline_start);
  if (!planned) return r;

  // Approach: turn the torso (when the IK did), execute the reach, then the rest from the pre-grasp.
  t = trial.start(Stage::kApproach);
  if (ik.torso_turn != 0.0) {
    const kinematics::Joint& torso = torsoJoint(model, o);
    const robot::ExecutionResult turned = robot.execute(
        planning::timePlan({o.torso_joint}, {q_now.segment(torso.q_index, 1), q_plan.segment(torso.q_index, 1)},
                           Eigen::VectorXd::Constant(1, torso.velocity), slowOptions(o)));
    if (!trial.record(Stage::kApproach, t, turned.ok(), "torso turn: " + turned.reason)) return r;
    r.stages.pop_back();
  }
  const robot::ExecutionResult reached = robot.execute(plan.trajectory);
  if (!trial.record(Stage::kApproach, t, reached.ok(), "reach: " + reached.reason)) return r;
  r.stages.pop_back();
  executeGrasp(robot, model, planner, o, r, t, request.on_stage);
  return r;
}

GraspTargets graspTargets(const shape::RegistrationResult& reg, double nominal_bar_radius) {
  GraspTargets t;
  t.poses = reg.grasp_base;
  for (std::size_t hand = 0; hand < 2; ++hand) {
    const shape::BarRefinement& bar = hand == 0 ? reg.left_bar : reg.right_bar;
    const double radius = bar.refined() ? bar.radius : nominal_bar_radius;
    t.bar_axis_point[hand] = reg.palm_contact[hand] + radius * Eigen::Vector3d::UnitX();
  }
  return t;
}

GraspTargets pressed(GraspTargets t, const std::array<double, 2>& press) {
  for (std::size_t hand = 0; hand < 2; ++hand) {
    const int along = hand == 0 ? 2 : 0;
    Eigen::Isometry3d& grasp = hand == 0 ? t.poses.left_grasp : t.poses.right_grasp;
    grasp.translation() += press[hand] * grasp.linear().col(along);
    t.bar_axis_point[hand][along] -= press[hand];
  }
  return t;
}

Eigen::Isometry3d turnedAboutBar(const Eigen::Isometry3d& pose, const Eigen::Isometry3d& grasp,
                                 const Eigen::Vector3d& axis_point, double angle) {
  const Eigen::Vector3d p = grasp * axis_point;
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle, grasp.linear().col(1)).toRotationMatrix();
  turn.translation() = p - turn.linear() * p;
  return turn * pose;
}

namespace {
// solveGraspIk with the torso where q_now has it.
GraspConfigurations solveGraspIkAt(const kinematics::RobotModel& model, const GraspTargets& targets,
                                   const Eigen::VectorXd& q_now, const PickOptions& o, const Eigen::MatrixXd& scene) {
  const Eigen::Isometry3d T_root_base = rootToBase(model, o, q_now);
  // The turns to try, both hands', in order of the total turn (the stable sort keeps the
  // options' order among equals); the targets as given first.
  std::vector<std::array<double, 2>> rolls = {{0.0, 0.0}};
  for (const double l : o.bar_rolls)
    for (const double r : o.bar_rolls)
      if (l != 0.0 || r != 0.0) rolls.push_back({l, r});
  std::stable_sort(rolls.begin() + 1, rolls.end(), [](const auto& a, const auto& b) {
    return std::abs(a[0]) + std::abs(a[1]) < std::abs(b[0]) + std::abs(b[1]);
  });
  FreeIk solveFree(model, o, T_root_base, scene);
  GraspConfigurations out;
  const shape::ControlPoses& gb = targets.poses;
  for (const auto& roll : rolls) {
    const auto& a = targets.bar_axis_point;
    const shape::ControlPoses turned = {turnedAboutBar(gb.left_pregrasp, gb.left_grasp, a[0], roll[0]),
                                        turnedAboutBar(gb.left_grasp, gb.left_grasp, a[0], roll[0]),
                                        turnedAboutBar(gb.right_pregrasp, gb.right_grasp, a[1], roll[1]),
                                        turnedAboutBar(gb.right_grasp, gb.right_grasp, a[1], roll[1])};
    const shape::ControlPoses g = {T_root_base * turned.left_pregrasp, T_root_base * turned.left_grasp,
                                   T_root_base * turned.right_pregrasp, T_root_base * turned.right_grasp};
    kinematics::IkResult pre, grasp, lift;
    std::string failure = solveFree.approach(g, q_now, pre, grasp);
    if (failure.empty()) failure = solveFree.lift(o.lift_height, grasp.q, lift);
    if (failure.empty()) {
      out.failure.clear();
      out.q_pregrasp = armsOf(model, pre.q);
      out.q_grasp = armsOf(model, grasp.q);
      out.q_lift = armsOf(model, lift.q);
      out.roll = roll;
      out.poses = turned;
      return out;
    }
    if (out.failure.empty()) out.failure = failure;  // the targets as given: the one reported
  }
  return out;
}
}  // namespace

GraspConfigurations solveGraspIk(const kinematics::RobotModel& model, const GraspTargets& targets,
                                 const Eigen::VectorXd& q_now, const PickOptions& o, const Eigen::MatrixXd& scene) {
  GraspConfigurations ik = solveGraspIkAt(model, targets, q_now, o, scene);
  ik.q_start = q_now;
  if (ik.failure.empty() || o.torso_yaws.empty()) return ik;
  const Eigen::Index torso = torsoJoint(model, o).q_index;
  std::vector<double> yaws = o.torso_yaws;
  std::stable_sort(yaws.begin(), yaws.end(),
                   [&](double a, double b) { return std::abs(a - q_now[torso]) < std::abs(b - q_now[torso]); });
  const auto checker = obstacles(model, o, rootToBase(model, o, q_now), nullptr, scene);
  for (const double yaw : yaws) {
    Eigen::VectorXd q = q_now;
    q[torso] = yaw;
    if (q == q_now || !turnIsFree(model, o, *checker, q_now, q)) continue;
    GraspConfigurations turned = solveGraspIkAt(model, targets, q, o, scene);
    if (!turned.failure.empty()) continue;
    turned.q_start = q;
    turned.torso_turn = yaw - q_now[torso];
    return turned;
  }
  ik.failure += " (nor with the torso turned to any of options.torso_yaws)";
  return ik;
}

const std::vector<std::string>& plannedJoints() { return armJoints(); }

shape::RegistrationOptions forCategory(shape::RegistrationOptions options, const std::string& category) {
  const objects::Category& c = objects::category(category);
  options.wide_bar_search = c.bar_wide_search;
  options.bar_radius = c.bar_radius;
  options.bar_end_anchor = c.bar_end_anchor;
  return options;
}

void executeGrasp(robot::RobotInterface& robot, const kinematics::RobotModel& model, const PickOptions& o,
                  PickResult& r, const std::function<void(Stage)>& on_stage) {
  if (on_stage) on_stage(Stage::kApproach);
  executeGrasp(robot, model, planning::planner(o.planner), o, r, Clock::now(), on_stage);
}

}  // namespace dualpick::pipeline
