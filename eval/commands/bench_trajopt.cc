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
#include "commands/trajopt_protocols.h"
#include "dualpick/core/planning/planners.h"

namespace dualpick::eval {
namespace {

struct Row {
  std::string planner;
  bool closure = false;
  int runs = 0, valid = 0;
  double mean = 0, stddev = 0, median = 0, p95 = 0;
  // path: joint-space length; motion: the timed trajectory's s; rest: the same keyframes timed
  // rest to rest at the same limits; stops: interior keyframes the trajectory rests at.
  double max_t = 0, max_r = 0, path = 0, motion = 0, rest = 0, stops = 0;
  std::string last_failure;
};

Row runPlanner(const planning::PlannerEntry& entry, const planning::DualArmProblem& problem, int runs, double time_limit) {
  Row row;
  row.planner = entry.name;
  row.closure = problem.closure;
  row.runs = runs;
  std::vector<double> times;
  const Eigen::VectorXd velocity_limits = planning::DualArmCosts(problem).velocityLimits();  // the planners' own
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
    row.motion += r.trajectory.duration();
    planning::PlanningOptions rest = common;
    rest.timing = planning::Timing::kRestToRest;
    row.rest += planning::timePlan(problem.joints, r.keyframes, velocity_limits, rest).duration();
    row.stops += static_cast<double>(r.trajectory_stops);
  }
  row.mean = std::accumulate(times.begin(), times.end(), 0.0) / static_cast<double>(times.size());
  double var = 0;
  for (const double t : times) var += (t - row.mean) * (t - row.mean);
  row.stddev = std::sqrt(var / static_cast<double>(times.size()));
  row.median = percentile(times, 0.5);
  row.p95 = percentile(times, 0.95);
  if (row.valid > 0) {
    row.path /= row.valid;
    row.motion /= row.valid;
    row.rest /= row.valid;
    row.stops /= row.valid;
  }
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
  for (const auto& p : trajoptProtocols()) names.push_back(p.name);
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
    const TrajoptProtocol* protocol = &trajoptProtocol(a->protocol);
    const ProtocolSetup setup = protocol->setup(model);
    spdlog::info("bench trajopt {}: {}; {} runs per planner, {} s limit", protocol->name, protocol->description,
                 a->runs, a->time_limit);

    nlohmann::json results = nlohmann::json::array();
    // The seed's Table I: planner, closure, success, runtime mean +- std; ours adds median, p95,
    // the densely measured closure deviation, the median's ratio to stomp_new's, and the mean
    // joint-space path length and timed duration of the valid answers.
    std::printf("%-20s %-8s %8s %19s %10s %10s %11s %11s %9s %8s %8s %8s %6s\n", "planner", "closure", "success",
                "runtime s (mean±std)", "median s", "p95 s", "max t_dev m", "max o_dev", "/stomp_new", "path rad",
                "motion s", "rest s", "stops");
    for (const auto& [problem_name, problem] : setup.problems) {
      double reference = std::nan("");
      for (const auto* entry : selected) {
        if (!entry->handles(problem)) continue;
        const Row row = runPlanner(*entry, problem, a->runs, a->time_limit);
        if (row.planner == "stomp_new") reference = row.median;
        std::printf("%-20s %-8s %3d/%-4d %9.4f ± %-7.4f %10.4f %10.4f %11.1e %11.1e %9.2f %8.2f %8.2f %8.2f %6.1f\n",
                    row.planner.c_str(), row.closure ? "yes" : "no", row.valid, row.runs, row.mean, row.stddev,
                    row.median, row.p95, row.max_t, row.max_r, row.median / reference, row.path, row.motion, row.rest,
                    row.stops);
        if (row.valid < row.runs) spdlog::warn("{}: a failed run said: {}", row.planner, row.last_failure);
        nlohmann::json settings;
        for (const auto& [key, value] : entry->settings(planning::PlannerConfig{})) settings[key] = value;
        results.push_back({{"planner", row.planner},
                           {"settings", settings},
                           {"closure", row.closure},
                           {"runs", row.runs},
                           {"valid", row.valid},
                           {"runtime_s", {{"mean", row.mean}, {"std", row.stddev}, {"median", row.median}, {"p95", row.p95}}},
                           {"median_ratio_to_stomp_new", std::isfinite(reference) ? nlohmann::json(row.median / reference)
                                                                                  : nlohmann::json(nullptr)},
                           {"max_closure_translation_m", row.max_t},
                           {"max_closure_rotation_rad", row.max_r},
                           {"path_length_rad", row.path},
                           {"motion_s", row.motion},
                           {"rest_to_rest_motion_s", row.rest},
                           {"motion_ratio_to_rest_to_rest", row.rest > 0.0 ? nlohmann::json(row.motion / row.rest)
                                                                          : nlohmann::json(nullptr)},
                           {"trajectory_stops", row.stops}});
      }
    }
    if (!a->json.empty())
      writeResult(a->json, {{"protocol", a->protocol},
                            {"runs", a->runs},
                            {"time_limit_s", a->time_limit},
                            {"timing", planning::toString(planning::PlanningOptions{}.timing)},
                            {"common_settings", [] {
                               nlohmann::json j;
                               for (const auto& [key, value] : planning::settingsOf(planning::PlanningOptions{})) j[key] = value;
                               return j;
                             }()},
                            {"results", results}});
    return 0;
  };
}

}  // namespace dualpick::eval
