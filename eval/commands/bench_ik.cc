// dualpick bench ik: our damped-least-squares IK against KDL's ChainIkSolverPos_NR_JL on the
// same random reachable poses (FK of uniformly random arm configurations within the limits)
// from the same random seeds, per arm. The KDL chain is built here from our RobotModel (root ->
// hand frame; torso_yaw and every other joint off the arm fixed at 0), and checked against our
// FK before timing. Success for both solvers is judged the same way: the returned configuration
// within the joint limits and, by our FK, within kVerifyPosition / kVerifyRotation of the target.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>

#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/core/geometry/transforms.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/kinematics/inverse_kinematics.h"

namespace dualpick::eval {
namespace {

using Clock = std::chrono::steady_clock;
using kinematics::RobotModel;

constexpr double kKdlEps = 1e-5;        // DESIGN.md reference settings
constexpr unsigned kKdlMaxIterations = 500;
constexpr double kOurTolerance = 1e-5;  // same figure for our position [m] and rotation [rad] tolerance
constexpr double kVerifyPosition = 2e-5;  // [m] success criterion for both (FK check)
constexpr double kVerifyRotation = 2e-5;  // [rad]
constexpr double kLimitSlack = 1e-9;
constexpr double kKdlFkMatchTol = 1e-9;  // KDL chain FK vs ours

struct Arm {
  std::string name, tip;
  std::vector<int> joints;  // indices into model.joints(), the solved ones
};

KDL::Frame toKdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}
Eigen::Isometry3d fromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
    T.translation()[r] = F.p[r];
  }
  return T;
}

// Root -> tip, one segment per URDF joint on the way; only `arm.joints` move.
KDL::Chain buildKdlChain(const RobotModel& model, const Arm& arm) {
  std::vector<int> path;
  for (int link = model.linkIndex(arm.tip); model.links()[link].parent_joint >= 0;
       link = model.joints()[model.links()[link].parent_joint].parent_link)
    path.push_back(model.links()[link].parent_joint);
  std::reverse(path.begin(), path.end());
  KDL::Chain chain;
  for (const int j : path) {
    const auto& joint = model.joints()[j];
    const KDL::Frame F = toKdl(joint.T_parent_joint);
    const bool moves = std::find(arm.joints.begin(), arm.joints.end(), j) != arm.joints.end();
    if (!moves) {
      chain.addSegment(KDL::Segment(model.links()[joint.child_link].name, KDL::Joint(joint.name, KDL::Joint::None), F));
      continue;
    }
    if (joint.type == kinematics::JointType::kPrismatic)
      throw std::runtime_error("bench ik: prismatic joint '" + joint.name + "' not supported");
    const Eigen::Vector3d axis = joint.T_parent_joint.linear() * joint.axis;  // in the parent frame
    const KDL::Joint kj(joint.name, F.p, KDL::Vector(axis.x(), axis.y(), axis.z()), KDL::Joint::RotAxis);
    // KDL stores the tip relative to the joint's pose at 0, so F is the tip at q = 0.
    chain.addSegment(KDL::Segment(model.links()[joint.child_link].name, kj, F));
  }
  return chain;
}

struct SolverStats {
  int solved = 0, total = 0;
  std::vector<double> ms;
  double mean() const { return ms.empty() ? 0 : std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size(); }
  double quantile(double f) const {
    if (ms.empty()) return 0;
    std::vector<double> s = ms;
    std::sort(s.begin(), s.end());
    return s[std::min(s.size() - 1, static_cast<size_t>(f * (s.size() - 1) + 0.5))];
  }
  double rate() const { return total ? static_cast<double>(solved) / total : 0; }
  nlohmann::json json() const {
    return {{"success_rate", rate()}, {"solved", solved},          {"poses", total},
            {"mean_ms", mean()},      {"median_ms", quantile(0.5)}, {"p95_ms", quantile(0.95)}};
  }
};

bool verified(const RobotModel& model, const Arm& arm, const Eigen::VectorXd& q, const Eigen::Isometry3d& target) {
  for (const int j : arm.joints) {
    const auto& joint = model.joints()[j];
    if (q[joint.q_index] < joint.lower - kLimitSlack || q[joint.q_index] > joint.upper + kLimitSlack) return false;
  }
  const Eigen::Isometry3d T = kinematics::linkPose(model, q, model.linkIndex(arm.tip));
  return (T.translation() - target.translation()).norm() <= kVerifyPosition &&
         geometry::rotationDistance(T.linear(), target.linear()) <= kVerifyRotation;
}

struct ArmResult {
  SolverStats ours, ours_single, kdl;
};

ArmResult benchArm(const RobotModel& model, const Arm& arm, int poses, unsigned seed) {
  const int n = static_cast<int>(arm.joints.size());
  KDL::Chain chain = buildKdlChain(model, arm);
  if (static_cast<int>(chain.getNrOfJoints()) != n) throw std::runtime_error("bench ik: KDL chain joint count");
  KDL::JntArray qmin(n), qmax(n);
  for (int c = 0; c < n; ++c) {
    qmin(c) = model.joints()[arm.joints[c]].lower;
    qmax(c) = model.joints()[arm.joints[c]].upper;
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv vel(chain);
  KDL::ChainIkSolverPos_NR_JL ik(chain, qmin, qmax, fk, vel, kKdlMaxIterations, kKdlEps);

  std::mt19937 rng(seed);
  auto randomQ = [&](Eigen::VectorXd& q, KDL::JntArray& kq) {
    q = model.zeroConfiguration();
    kq.resize(n);
    for (int c = 0; c < n; ++c) {
      const auto& joint = model.joints()[arm.joints[c]];
      kq(c) = q[joint.q_index] = std::uniform_real_distribution<double>(joint.lower, joint.upper)(rng);
    }
  };
  // The KDL chain must reproduce our FK before its numbers mean anything.
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd q;
    KDL::JntArray kq;
    randomQ(q, kq);
    KDL::Frame F;
    fk.JntToCart(kq, F);
    const Eigen::Isometry3d ours = kinematics::linkPose(model, q, model.linkIndex(arm.tip));
    if (!(fromKdl(F).matrix() - ours.matrix()).isZero(kKdlFkMatchTol))
      throw std::runtime_error("bench ik: KDL chain FK differs from ours for " + arm.tip);
  }

  kinematics::IkOptions opt;
  opt.position_tolerance = opt.rotation_tolerance = kOurTolerance;
  opt.seed = seed;
  kinematics::IkOptions single = opt;
  single.restarts = 0;
  std::vector<std::string> names;
  for (const int j : arm.joints) names.push_back(model.joints()[j].name);

  ArmResult out;
  for (int i = 0; i < poses; ++i) {
    Eigen::VectorXd q_goal, q_seed;
    KDL::JntArray kq_goal, kq_seed, kq_out(n);
    randomQ(q_goal, kq_goal);
    randomQ(q_seed, kq_seed);
    const Eigen::Isometry3d target = kinematics::linkPose(model, q_goal, model.linkIndex(arm.tip));
    const KDL::Frame ktarget = toKdl(target);

    for (auto* mode : {&out.ours, &out.ours_single}) {
      const auto t0 = Clock::now();
      const auto r = kinematics::solveArm(model, arm.tip, names, target, q_seed, mode == &out.ours ? opt : single);
      mode->ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      if (r.status == kinematics::IkStatus::kInvalidInput) throw std::runtime_error("bench ik: " + r.reason);
      mode->total++;
      if (r.ok() && verified(model, arm, r.q, target)) mode->solved++;
    }
    const auto t0 = Clock::now();
    const int rc = ik.CartToJnt(kq_seed, ktarget, kq_out);
    out.kdl.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    out.kdl.total++;
    Eigen::VectorXd q = q_seed;
    for (int c = 0; c < n; ++c) q[model.joints()[arm.joints[c]].q_index] = kq_out(c);
    if (rc >= 0 && verified(model, arm, q, target)) out.kdl.solved++;
  }
  return out;
}

}  // namespace

Runner setupBenchIk(CLI::App& ik_app) {
  CLI::App* cmd = &ik_app;
  struct Args {
    std::string json, urdf = std::string(DUALPICK_MODELS_DIR) + "/centauro/centauro_upper_body.urdf";
    int poses = 1000;
    unsigned seed = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--json", a->json, "Write the results as JSON to this file");
  cmd->add_option("--poses", a->poses, "Random reachable poses per arm")->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", a->seed, "Seed of the poses and start configurations");
  cmd->add_option("--urdf", a->urdf, "Robot URDF")->check(CLI::ExistingFile);
  return [a]() {
    const RobotModel model = RobotModel::fromUrdfFile(a->urdf);
    nlohmann::json out = {{"poses_per_arm", a->poses},
                          {"seed", a->seed},
                          {"kdl", {{"solver", "ChainIkSolverPos_NR_JL + ChainIkSolverVel_pinv"},
                                   {"eps", kKdlEps},
                                   {"max_iterations", kKdlMaxIterations}}},
                          {"ours_tolerance", kOurTolerance},
                          {"verify", {{"position_m", kVerifyPosition}, {"rotation_rad", kVerifyRotation}}}};
    std::printf("%-6s %-22s %9s %10s %10s %10s\n", "arm", "solver", "success", "mean ms", "median ms", "p95 ms");
    for (const auto& [name, tip] : {std::pair{"left", kinematics::kLeftHandLink},
                                    std::pair{"right", kinematics::kRightHandLink}}) {
      Arm arm{name, tip, {}};
      for (const auto& j : kinematics::defaultArmJoints(model, tip)) arm.joints.push_back(model.jointIndex(j));
      const ArmResult r = benchArm(model, arm, a->poses, a->seed);
      for (const auto& [label, s] : {std::pair{"ours (20 restarts)", &r.ours},
                                     std::pair{"ours (no restart)", &r.ours_single}, std::pair{"KDL NR_JL", &r.kdl}})
        std::printf("%-6s %-22s %8.1f%% %10.3f %10.3f %10.3f\n", name, label, 100 * s->rate(), s->mean(),
                    s->quantile(0.5), s->quantile(0.95));
      const double speed = r.kdl.mean() / r.ours.mean();
      std::printf("%-6s ratios ours/KDL: success %.2fx, mean time %.3fx (KDL/ours %.1fx), median %.3fx\n", name,
                  r.ours.rate() / std::max(r.kdl.rate(), 1e-12), r.ours.mean() / r.kdl.mean(), speed,
                  r.ours.quantile(0.5) / r.kdl.quantile(0.5));
      out["arms"][name] = {{"tip", tip},
                           {"ours", r.ours.json()},
                           {"ours_no_restart", r.ours_single.json()},
                           {"kdl", r.kdl.json()},
                           {"success_ratio_ours_over_kdl", r.ours.rate() / std::max(r.kdl.rate(), 1e-12)},
                           {"mean_time_ratio_ours_over_kdl", r.ours.mean() / r.kdl.mean()},
                           {"median_time_ratio_ours_over_kdl", r.ours.quantile(0.5) / r.kdl.quantile(0.5)}};
    }
    if (!a->json.empty()) writeResult(a->json, out);
    return 0;
  };
}

}  // namespace dualpick::eval
