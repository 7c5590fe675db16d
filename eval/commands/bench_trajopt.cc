// dualpick bench trajopt: the dual-arm trajectory optimisation protocols of the seed (table1
// lift with and without closure, reach from below the table), many seeded runs each, as JSON and
// as a table in the seed's Table I format. Peers (STOMP, OMPL) join the same loop later.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/reference_problems.h"
#include "dualpick/core/collision/collision_checker.h"
#include "dualpick/core/planning/checker_distance.h"
#include "dualpick/core/planning/stomp_new.h"

namespace dualpick::eval {
namespace {

struct Case {
  std::string planner;
  bool closure;
  std::function<planning::DualArmProblem()> problem;
};

struct Protocol {
  const char* name;
  const char* description;
  std::vector<Case> (*cases)(const kinematics::RobotModel& model, std::shared_ptr<planning::ObstacleDistance>& obstacles);
};

planning::DualArmProblem baseProblem(const kinematics::RobotModel& model, const Eigen::VectorXd& start,
                                     const Eigen::VectorXd& goal, bool closure) {
  planning::DualArmProblem p;
  p.model = &model;
  p.start = start;
  p.goal = goal;
  p.fixed_q = model.zeroConfiguration();
  p.closure = closure;
  return p;
}

std::vector<Case> table1Cases(const kinematics::RobotModel& model, std::shared_ptr<planning::ObstacleDistance>&) {
  std::vector<Case> cases;
  for (const bool closure : {false, true})
    cases.push_back({"stomp_new", closure, [&model, closure] { return baseProblem(model, table1Start(), table1Goal(), closure); }});
  return cases;
}

std::vector<Case> reachCases(const kinematics::RobotModel& model, std::shared_ptr<planning::ObstacleDistance>& obstacles) {
  // The table of sim::SimOptions (top 0.80 m above the floor, x 0.55-1.35 m, y +-0.7 m) in the
  // root (world) frame; the arms start below its surface.
  collision::Environment env;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.95, 0.0, 0.78);
  env.addBox("table_top", T, Eigen::Vector3d(0.80, 1.40, 0.04));
  // Distances beyond the obstacle cost's safety margin do not matter: a short cap lets the
  // checker skip far pairs by their bounding spheres.
  collision::CollisionOptions co;
  co.max_distance = 2.0 * planning::CostOptions{}.d_safe;
  obstacles = std::make_shared<planning::CheckerDistance>(collision::CollisionChecker(model, env, co));
  planning::ObstacleDistance* o = obstacles.get();
  return {{"stomp_new", false, [&model, o] {
             auto p = baseProblem(model, simHome(), table1Start(), false);
             p.obstacles = o;
             return p;
           }}};
}

const std::vector<Protocol>& protocols() {
  static const std::vector<Protocol> list = {
      {"table1", "obstacle-free lift of both hands by 0.30 m, with and without closure (the seed's Fig. 5)", &table1Cases},
      {"reach", "from below the table to both hands above it (the seed's Fig. 7)", &reachCases},
  };
  return list;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = static_cast<size_t>(std::ceil(idx));
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

Runner setupBenchTrajopt(CLI::App& app) {
  struct Args {
    std::string protocol = "table1", json, urdf = std::string(DUALPICK_MODELS_DIR) + "/centauro/centauro_upper_body.urdf";
    int runs = 50;
    double time_limit = 10.0;
  };
  auto a = std::make_shared<Args>();
  std::vector<std::string> names;
  for (const auto& p : protocols()) names.push_back(p.name);
  app.add_option("--protocol", a->protocol, "Protocol")->check(CLI::IsMember(names));
  app.add_option("--runs", a->runs, "Seeded runs per planner and case")->check(CLI::PositiveNumber);
  app.add_option("--time-limit", a->time_limit, "s per run")->check(CLI::PositiveNumber);
  app.add_option("--json", a->json, "Write the results as JSON to this file");
  app.add_option("--urdf", a->urdf, "Robot URDF")->check(CLI::ExistingFile);
  return [a]() {
    const auto model = kinematics::RobotModel::fromUrdfFile(a->urdf);
    const Protocol* protocol = nullptr;
    for (const auto& p : protocols())
      if (a->protocol == p.name) protocol = &p;
    std::shared_ptr<planning::ObstacleDistance> obstacles;
    const std::vector<Case> cases = protocol->cases(model, obstacles);

    nlohmann::json results = nlohmann::json::array();
    std::printf("%-18s %-8s %6s %10s %10s %10s %10s %14s\n", "planner", "closure", "valid", "mean s", "std s", "median s",
                "p95 s", "max closure");
    std::map<bool, double> reference_median;  // stomp_new's, per closure setting
    for (const auto& c : cases) {
      std::vector<double> times;
      int valid = 0;
      double max_t = 0, max_r = 0, path = 0;
      std::string last_reason;
      for (int run = 0; run < a->runs; ++run) {
        planning::StompNewOptions options;
        options.seed = static_cast<unsigned>(run + 1);
        options.time_limit_s = a->time_limit;
        const planning::PlanResult r = planning::solve(c.problem(), options);
        times.push_back(r.planning_time_s);
        if (!r.valid()) {
          last_reason = r.reason;
          continue;
        }
        ++valid;
        max_t = std::max(max_t, r.max_closure_translation);
        max_r = std::max(max_r, r.max_closure_rotation);
        for (size_t k = 1; k < r.keyframes.size(); ++k) path += (r.keyframes[k] - r.keyframes[k - 1]).norm();
      }
      const double mean = std::accumulate(times.begin(), times.end(), 0.0) / static_cast<double>(times.size());
      double var = 0;
      for (const double t : times) var += (t - mean) * (t - mean);
      const double stddev = std::sqrt(var / static_cast<double>(times.size()));
      const double median = percentile(times, 0.5);
      if (c.planner == "stomp_new" && !reference_median.count(c.closure)) reference_median[c.closure] = median;
      std::printf("%-18s %-8s %3d/%-3d %10.4f %10.4f %10.4f %10.4f %7.1e m %5.1e rad  (median / stomp_new %.2f)\n",
                  c.planner.c_str(), c.closure ? "yes" : "no", valid, a->runs, mean, stddev, median, percentile(times, 0.95),
                  max_t, max_r, median / reference_median[c.closure]);
      if (valid < a->runs && !last_reason.empty()) spdlog::warn("{}: a failed run said: {}", c.planner, last_reason);
      results.push_back({{"planner", c.planner},
                         {"closure", c.closure},
                         {"runs", a->runs},
                         {"valid", valid},
                         {"runtime_s", {{"mean", mean}, {"std", stddev}, {"median", median}, {"p95", percentile(times, 0.95)}}},
                         {"max_closure_translation_m", max_t},
                         {"max_closure_rotation_rad", max_r},
                         {"path_length_rad", valid ? path / valid : 0.0}});
    }
    if (!a->json.empty()) writeJson(a->json, {{"protocol", a->protocol}, {"results", results}});
    return 0;
  };
}

}  // namespace dualpick::eval
