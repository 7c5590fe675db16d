// dualpick bench trajopt: the dual-arm trajectory optimisation protocols of the seed (table1
// lift with and without closure, reach from below the table, bar lift with closure and fixed
// hand orientations), every registered planner that handles a problem, seeded runs each, as JSON
// and as a table in the seed's Table I format with each planner's median time over stomp_new's.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/reference_problems.h"
#include "dualpick/core/collision/collision_checker.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/kinematics/inverse_kinematics.h"
#include "dualpick/core/planning/checker_distance.h"
#include "dualpick/core/planning/planners.h"

namespace dualpick::eval {
namespace {

// The problems of a protocol; they point at `obstacles` (kept alive by the caller).
struct ProtocolSetup {
  std::vector<planning::DualArmProblem> problems;
  std::shared_ptr<planning::ObstacleDistance> obstacles;
};

struct Protocol {
  const char* name;
  const char* description;
  ProtocolSetup (*setup)(const kinematics::RobotModel& model);
};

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
    s.problems.push_back(baseProblem(model, table1Start(), table1Goal(), closure, s.obstacles.get()));
  return s;
}

ProtocolSetup reachSetup(const kinematics::RobotModel& model) {
  // The table of sim::SimOptions (top 0.80 m above the floor, x 0.55-1.35 m, y +-0.7 m) in the
  // root (world) frame; the arms start below its surface.
  collision::Environment env;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.95, 0.0, 0.78);
  env.addBox("table_top", T, Eigen::Vector3d(0.80, 1.40, 0.04));
  ProtocolSetup s;
  s.obstacles = checker(model, env);
  s.problems.push_back(baseProblem(model, simHome(), table1Start(), false, s.obstacles.get()));
  return s;
}

// Both arms' joints of a full configuration, in armJoints() order.
Eigen::VectorXd armsOf(const kinematics::RobotModel& model, const Eigen::VectorXd& q) {
  Eigen::VectorXd a(14);
  for (size_t i = 0; i < armJoints().size(); ++i)
    a[static_cast<Eigen::Index>(i)] = q[model.joints()[model.jointIndex(armJoints()[i])].q_index];
  return a;
}

ProtocolSetup barSetup(const kinematics::RobotModel& model) {
  // A bar lies across both wrists: the hands where table1 starts them, palms turned down and
  // fingers forward, then lifted 0.25 m keeping the relative pose and both orientations.
  const Eigen::VectorXd q0 = model.zeroConfiguration();
  Eigen::VectorXd q_table1 = q0;
  for (size_t i = 0; i < armJoints().size(); ++i)
    q_table1[model.joints()[model.jointIndex(armJoints()[i])].q_index] = table1Start()[static_cast<Eigen::Index>(i)];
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
  kinematics::IkOptions ik;
  ik.limit_margin = 0.15;  // start and goal away from the limits (the joint-limit term's margin)
  const auto start = kinematics::solveBothArms(model, target(kinematics::kLeftHandLink, 0.0),
                                               target(kinematics::kRightHandLink, 0.0), q_table1, ik);
  if (!start.ok()) throw std::runtime_error("bench trajopt bar: no IK for the start: " + start.reason);
  const auto goal = kinematics::solveBothArms(model, target(kinematics::kLeftHandLink, kLift),
                                              target(kinematics::kRightHandLink, kLift), start.q, ik);
  if (!goal.ok()) throw std::runtime_error("bench trajopt bar: no IK for the goal: " + goal.reason);
  ProtocolSetup s;
  s.obstacles = checker(model, collision::Environment{});
  auto p = baseProblem(model, armsOf(model, start.q), armsOf(model, goal.q), true, s.obstacles.get());
  for (const char* link : {kinematics::kLeftHandLink, kinematics::kRightHandLink})
    p.orientation.push_back({link, Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), 0.1});
  s.problems.push_back(p);
  return s;
}

const std::vector<Protocol>& protocols() {
  static const std::vector<Protocol> list = {
      {"table1", "lift of both hands by 0.30 m in free space, with and without closure (the seed's Fig. 5)", &table1Setup},
      {"reach", "from below the table to both hands above it (the seed's Fig. 7)", &reachSetup},
      {"bar", "a bar on both wrists lifted 0.25 m: closure and palms kept down (the seed's Fig. 6)", &barSetup},
  };
  return list;
}

struct Row {
  std::string planner;
  bool closure = false;
  int runs = 0, valid = 0;
  double mean = 0, stddev = 0, median = 0, p95 = 0;
  double max_t = 0, max_r = 0, path = 0;
  std::string last_failure;
};

Row runPlanner(const planning::PlannerEntry& entry, const planning::DualArmProblem& problem, int runs, double time_limit) {
  Row row;
  row.planner = entry.name;
  row.closure = problem.closure;
  row.runs = runs;
  std::vector<double> times;
  for (int run = 0; run < runs; ++run) {
    planning::PlanningOptions common;
    common.seed = static_cast<unsigned>(run + 1);
    planning::Termination termination;
    termination.time_limit_s = time_limit;
    termination.max_iterations = 1 << 30;  // the time limit decides, as in the seed's protocol
    const planning::PlanResult r = entry.solve(problem, common, planning::PlannerConfig{}, termination);
    times.push_back(r.planning_time_s);
    if (!r.valid()) {
      row.last_failure = std::string(toString(r.status)) + ": " + r.reason;
      continue;
    }
    ++row.valid;
    row.max_t = std::max(row.max_t, r.max_closure_translation);
    row.max_r = std::max(row.max_r, r.max_closure_rotation);
    for (size_t k = 1; k < r.keyframes.size(); ++k) row.path += (r.keyframes[k] - r.keyframes[k - 1]).norm();
  }
  row.mean = std::accumulate(times.begin(), times.end(), 0.0) / static_cast<double>(times.size());
  double var = 0;
  for (const double t : times) var += (t - row.mean) * (t - row.mean);
  row.stddev = std::sqrt(var / static_cast<double>(times.size()));
  row.median = percentile(times, 0.5);
  row.p95 = percentile(times, 0.95);
  if (row.valid > 0) row.path /= row.valid;
  return row;
}

std::vector<std::string> splitNames(const std::string& csv) {
  std::vector<std::string> out;
  std::stringstream ss(csv);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

Runner setupBenchTrajopt(CLI::App& app) {
  struct Args {
    std::string protocol = "table1", json, planners, urdf = std::string(DUALPICK_MODELS_DIR) + "/centauro/centauro_upper_body.urdf";
    int runs = 50;
    double time_limit = 10.0;
  };
  auto a = std::make_shared<Args>();
  std::vector<std::string> names;
  for (const auto& p : protocols()) names.push_back(p.name);
  std::string planner_names;
  for (const auto& e : planning::planners()) planner_names += (planner_names.empty() ? "" : ",") + std::string(e.name);
  app.add_option("--protocol", a->protocol, "Protocol")->check(CLI::IsMember(names));
  app.add_option("--runs", a->runs, "Seeded runs per planner and case")->check(CLI::PositiveNumber);
  app.add_option("--time-limit", a->time_limit, "s per run")->check(CLI::PositiveNumber);
  app.add_option("--planners", a->planners, "Comma-separated planners (default: all of " + planner_names + ")");
  app.add_option("--json", a->json, "Write the results as JSON to this file");
  app.add_option("--urdf", a->urdf, "Robot URDF")->check(CLI::ExistingFile);
  return [a]() {
    std::vector<const planning::PlannerEntry*> selected;
    for (const auto& name : splitNames(a->planners)) selected.push_back(&planning::planner(name));  // throws naming it
    if (selected.empty())
      for (const auto& e : planning::planners()) selected.push_back(&e);
    const auto model = kinematics::RobotModel::fromUrdfFile(a->urdf);
    const Protocol* protocol = nullptr;
    for (const auto& p : protocols())
      if (a->protocol == p.name) protocol = &p;
    const ProtocolSetup setup = protocol->setup(model);
    spdlog::info("bench trajopt {}: {}; {} runs per planner, {} s limit", protocol->name, protocol->description,
                 a->runs, a->time_limit);

    nlohmann::json results = nlohmann::json::array();
    // The seed's Table I: planner, closure, success, runtime mean +- std; ours adds median, p95,
    // the densely measured closure deviation and the median's ratio to stomp_new's.
    std::printf("%-16s %-8s %8s %19s %10s %10s %11s %11s %9s\n", "planner", "closure", "success", "runtime s (mean±std)",
                "median s", "p95 s", "max t_dev m", "max o_dev", "/stomp_new");
    for (const auto& problem : setup.problems) {
      double reference = std::nan("");
      for (const auto* entry : selected) {
        if (!entry->handles(problem)) continue;
        const Row row = runPlanner(*entry, problem, a->runs, a->time_limit);
        if (row.planner == "stomp_new") reference = row.median;
        std::printf("%-16s %-8s %3d/%-4d %9.4f ± %-7.4f %10.4f %10.4f %11.1e %11.1e %9.2f\n", row.planner.c_str(),
                    row.closure ? "yes" : "no", row.valid, row.runs, row.mean, row.stddev, row.median, row.p95, row.max_t,
                    row.max_r, row.median / reference);
        if (row.valid < row.runs) spdlog::warn("{}: a failed run said: {}", row.planner, row.last_failure);
        results.push_back({{"planner", row.planner},
                           {"closure", row.closure},
                           {"runs", row.runs},
                           {"valid", row.valid},
                           {"runtime_s", {{"mean", row.mean}, {"std", row.stddev}, {"median", row.median}, {"p95", row.p95}}},
                           {"median_ratio_to_stomp_new", std::isfinite(reference) ? nlohmann::json(row.median / reference)
                                                                                  : nlohmann::json(nullptr)},
                           {"max_closure_translation_m", row.max_t},
                           {"max_closure_rotation_rad", row.max_r},
                           {"path_length_rad", row.path}});
      }
    }
    if (!a->json.empty())
      writeJson(a->json, {{"protocol", a->protocol}, {"runs", a->runs}, {"time_limit_s", a->time_limit}, {"results", results}});
    return 0;
  };
}

}  // namespace dualpick::eval
