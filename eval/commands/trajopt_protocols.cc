// The trajopt protocols' problems (trajopt_protocols.h).
#include "commands/trajopt_protocols.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "commands/reference_problems.h"
#include "dualpick/core/collision/collision_checker.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/kinematics/inverse_kinematics.h"
#include "dualpick/core/planning/checker_distance.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/pipeline/pick_pipeline.h"
#include "dualpick/core/planning/costs.h"

namespace dualpick::eval {
namespace {

planning::DualArmProblem baseProblem(const kinematics::RobotModel& model, const Eigen::VectorXd& start,
                                     const Eigen::VectorXd& goal, bool closure, planning::ObstacleDistance* obstacles) {
  planning::DualArmProblem p;
  p.model = &model;
  p.joints = armJoints();
  p.start = start;
  p.goal = goal;
  p.fixed_q = model.zeroConfiguration();
  p.closure = closure;
  p.obstacles = obstacles;
  return p;
}

// Self-collision, plus the environment. Distances beyond the obstacle cost's safety margin do
// not matter: a short cap lets the checker skip far pairs by their bounding spheres.
std::shared_ptr<planning::ObstacleDistance> checker(const kinematics::RobotModel& model, const collision::Environment& env) {
  collision::CollisionOptions co;
  co.max_distance = 2.0 * planning::CostOptions{}.d_safe;
  return std::make_shared<planning::CheckerDistance>(collision::CollisionChecker(model, env, co));
}

ProtocolSetup table1Setup(const kinematics::RobotModel& model) {
  ProtocolSetup s;
  s.obstacles = checker(model, collision::Environment{});
  for (const bool closure : {false, true})
    s.problems.push_back({closure ? "closure" : "free",
                          baseProblem(model, table1Start(), table1Goal(), closure, s.obstacles.get())});
  return s;
}

// The table of sim::SimOptions (top 0.80 m above the floor, x 0.55-1.35 m, y +-0.7 m) in the
// root (world) frame.
constexpr double kTableTop = 0.80;
// reach_cloud's can: 10 cm beyond the point between reach's goal hands (x 0.95, y 0, 0.33 m
// above the table; nearer, they are inside it), turned a quarter so its handles face them.
constexpr double kCanX = 1.05, kCanYaw = 1.5708;
void addTable(collision::Environment& env) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.95, 0.0, kTableTop - 0.02);
  env.addBox("table_top", T, Eigen::Vector3d(0.80, 1.40, 0.04));
}

ProtocolSetup reachSetup(const kinematics::RobotModel& model) {
  // The arms start below the table's surface.
  collision::Environment env;
  addTable(env);
  ProtocolSetup s;
  s.obstacles = checker(model, env);
  s.problems.push_back({"reach", baseProblem(model, simHome(), table1Start(), false, s.obstacles.get())});
  return s;
}

ProtocolSetup reachCloudSetup(const kinematics::RobotModel& model) {
  // The pick's reach: reach's problem with a watering can standing between the hands' goals, as
  // the pick's planner sees the object: its points as the pick's obstacle spheres (a training
  // instance's full cloud, PickOptions' count and radius), turned so its handles face the hands.
  const objects::ObjectInstance can =
      objects::generateInstance(objects::category("watering_can"), {}, objects::Split::kTrain, 0);
  const std::vector<Eigen::Vector3d> cloud = objects::fullCloud(can.surface);
  const pipeline::PickOptions pick;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(kCanX, 0.0, kTableTop);
  T.linear() = Eigen::AngleAxisd(kCanYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  collision::Environment env;
  addTable(env);
  const int count = std::max(1, std::min<int>(pick.object_spheres, static_cast<int>(cloud.size())));
  for (int k = 0; k < count; ++k)
    env.addSphere("object_" + std::to_string(k), T * cloud[static_cast<std::size_t>(k) * cloud.size() / count],
                  pick.object_sphere_radius);
  ProtocolSetup s;
  s.obstacles = checker(model, env);
  s.problems.push_back({"reach_cloud", baseProblem(model, simHome(), table1Start(), false, s.obstacles.get())});
  return s;
}

// Both arms' joints of a full configuration, in armJoints() order.
Eigen::VectorXd armsOf(const kinematics::RobotModel& model, const Eigen::VectorXd& q) {
  Eigen::VectorXd a(14);
  for (size_t i = 0; i < armJoints().size(); ++i)
    a[static_cast<Eigen::Index>(i)] = q[model.joints()[model.jointIndex(armJoints()[i])].q_index];
  return a;
}

// The full configuration with the arms at `arms` (armJoints() order), the rest at zero.
Eigen::VectorXd withArms(const kinematics::RobotModel& model, const Eigen::VectorXd& arms) {
  Eigen::VectorXd q = model.zeroConfiguration();
  for (size_t i = 0; i < armJoints().size(); ++i)
    q[model.joints()[model.jointIndex(armJoints()[i])].q_index] = arms[static_cast<Eigen::Index>(i)];
  return q;
}

// Both hands at their poses, from `seed`, away from the joint limits; throws naming the protocol.
Eigen::VectorXd bothHandsAt(const kinematics::RobotModel& model, const char* protocol, const std::string& what,
                            const Eigen::Isometry3d& left, const Eigen::Isometry3d& right, const Eigen::VectorXd& seed) {
  kinematics::IkOptions ik;
  ik.limit_margin = 0.15;  // the joint-limit term's margin and some
  const auto r = kinematics::solveBothArms(model, left, right, seed, ik);
  if (!r.ok()) throw std::runtime_error(std::string("bench trajopt ") + protocol + ": no IK for the " + what + ": " + r.reason);
  return r.q;
}

// A held object: the hands where table1 starts them (palms facing, 0.40 m apart, 0.33 m above
// the table), the pair moved rigidly by `motion` about the point between the palms.
struct HeldPair {
  Eigen::Isometry3d left, right;
};
HeldPair table1Pair(const kinematics::RobotModel& model, const Eigen::Isometry3d& motion) {
  const auto poses = kinematics::linkPoses(model, withArms(model, table1Start()));
  const Eigen::Isometry3d& L = poses[model.linkIndex(kinematics::kLeftHandLink)];
  const Eigen::Isometry3d& R = poses[model.linkIndex(kinematics::kRightHandLink)];
  Eigen::Isometry3d about = Eigen::Isometry3d::Identity();
  about.translation() = 0.5 * (L.translation() + R.translation());
  const Eigen::Isometry3d M = about * motion * about.inverse();
  return {M * L, M * R};
}

// The pair's IK along `motions` (each from the last's answer, table1Start first): the branch a
// continuous motion reaches.
Eigen::VectorXd followPair(const kinematics::RobotModel& model, const char* protocol,
                           const std::vector<Eigen::Isometry3d>& motions) {
  Eigen::VectorXd q = withArms(model, table1Start());
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const HeldPair h = table1Pair(model, motions[i]);
    q = bothHandsAt(model, protocol, "step " + std::to_string(i + 1) + " of " + std::to_string(motions.size()),
                    h.left, h.right, q);
  }
  return q;
}

Eigen::Isometry3d yawed(double angle) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

Eigen::Isometry3d shifted(const Eigen::Vector3d& d) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = d;
  return T;
}

ProtocolSetup turnSetup(const kinematics::RobotModel& model) {
  // The held pair turned about the vertical through its middle from -20 to +20 degrees, closure
  // on, torso fixed, the table below. With the torso fixed the arms turn the pair by about +-20
  // degrees away from their limits (+-30 at 0.02 rad from them), not the 90 of a full turn.
  constexpr double kHalf = 20.0 * M_PI / 180.0;
  const Eigen::VectorXd q_start = followPair(model, "turn", {yawed(-0.5 * kHalf), yawed(-kHalf)});
  const Eigen::VectorXd q_goal = followPair(model, "turn", {yawed(0.5 * kHalf), yawed(kHalf)});
  collision::Environment env;
  addTable(env);
  ProtocolSetup s;
  s.obstacles = checker(model, env);
  s.problems.push_back({"turn", baseProblem(model, armsOf(model, q_start), armsOf(model, q_goal), true, s.obstacles.get())});
  return s;
}

ProtocolSetup shelfSetup(const kinematics::RobotModel& model) {
  // The held pair lifted from 0.13 m above the table into a shelf's opening: from 0.10 m nearer
  // the robot to 0.05 m farther than table1's hands, 0.20 m up, between a board 0.10 m below the
  // goal's palms (its front edge 0.07 m behind them) and one 0.12 m above. The straight line meets
  // the lower board's front edge.
  const Eigen::Vector3d start_shift(-0.10, 0.0, -0.20), goal_shift(0.05, 0.0, 0.0);
  const Eigen::VectorXd q_start = followPair(model, "shelf", {shifted(0.5 * start_shift), shifted(start_shift)});
  const Eigen::VectorXd q_goal = followPair(model, "shelf", {shifted(goal_shift)});
  const HeldPair goal = table1Pair(model, shifted(goal_shift));
  const Eigen::Vector3d palms = 0.5 * (goal.left.translation() + goal.right.translation());
  constexpr double kBelow = 0.10, kAbove = 0.12, kInside = 0.07, kDepth = 0.35, kBoard = 0.02;
  collision::Environment env;
  addTable(env);
  for (const auto& [name, top] : {std::pair<const char*, double>{"shelf_lower", palms.z() - kBelow},
                                  std::pair<const char*, double>{"shelf_upper", palms.z() + kAbove + kBoard}}) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(palms.x() - kInside + 0.5 * kDepth, 0.0, top - 0.5 * kBoard);
    env.addBox(name, T, Eigen::Vector3d(kDepth, 0.80, kBoard));
  }
  ProtocolSetup s;
  s.obstacles = checker(model, env);
  s.problems.push_back({"shelf", baseProblem(model, armsOf(model, q_start), armsOf(model, q_goal), true, s.obstacles.get())});
  return s;
}

ProtocolSetup barSetup(const kinematics::RobotModel& model) {
  // A bar lies across both wrists: the hands where table1 starts them, palms turned down and
  // fingers forward, then lifted 0.25 m keeping the relative pose and both orientations.
  const Eigen::VectorXd q_table1 = withArms(model, table1Start());
  const auto poses = kinematics::linkPoses(model, q_table1);
  Eigen::Matrix3d palms_down;
  palms_down.col(0) = -Eigen::Vector3d::UnitZ();  // palm normal
  palms_down.col(2) = Eigen::Vector3d::UnitX();   // fingers
  palms_down.col(1) = palms_down.col(2).cross(palms_down.col(0));
  auto target = [&](const char* link, double lift) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = palms_down;
    T.translation() = poses[model.linkIndex(link)].translation() + Eigen::Vector3d(0, 0, lift);
    return T;
  };
  constexpr double kLift = 0.25;
  const Eigen::VectorXd start = bothHandsAt(model, "bar", "start", target(kinematics::kLeftHandLink, 0.0),
                                            target(kinematics::kRightHandLink, 0.0), q_table1);
  const Eigen::VectorXd goal = bothHandsAt(model, "bar", "goal", target(kinematics::kLeftHandLink, kLift),
                                           target(kinematics::kRightHandLink, kLift), start);
  ProtocolSetup s;
  s.obstacles = checker(model, collision::Environment{});
  auto p = baseProblem(model, armsOf(model, start), armsOf(model, goal), true, s.obstacles.get());
  for (const char* link : {kinematics::kLeftHandLink, kinematics::kRightHandLink})
    p.orientation.push_back({link, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), 0.1});
  s.problems.push_back({"bar", p});
  return s;
}

}  // namespace

const std::vector<TrajoptProtocol>& trajoptProtocols() {
  static const std::vector<TrajoptProtocol> list = {
      {"table1", "lift of both hands by 0.30 m in free space, with and without closure (the seed's Fig. 5)", &table1Setup},
      {"reach", "from below the table to both hands above it (the seed's Fig. 7)", &reachSetup},
      {"reach_cloud", "reach with a watering can's points (the pick's obstacle spheres) between the hands", &reachCloudSetup},
      {"bar", "a bar on both wrists lifted 0.25 m: closure and palms kept down (the seed's Fig. 6)", &barSetup},
      {"turn", "a held object turned 40 degrees about the vertical above the table, closure on, torso fixed", &turnSetup},
      {"shelf", "a held object lifted from above the table into a shelf's opening, closure on", &shelfSetup},
  };
  return list;
}

const TrajoptProtocol& trajoptProtocol(const std::string& name) {
  std::string names;
  for (const auto& p : trajoptProtocols()) {
    if (name == p.name) return p;
    names += (names.empty() ? "" : ", ") + std::string(p.name);
  }
  throw std::invalid_argument("trajopt protocol '" + name + "' is not one of: " + names);
}

}  // namespace dualpick::eval
