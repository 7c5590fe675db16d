// dualpick bench reach --category C: where on the table the robot can work. Over a grid of
// object placements (x, y on the table top, yaw), each instance is put there and settled, and
// the loop's IK stage (solveGraspIk: both pre-grasps, grasps and the lift, collision-free) is
// asked for its true grasps; with --execute the grasp is then executed from the pre-grasps
// (approach, close, closure lift, hold) and checked. In the same run the baseline: the IK
// for the targets as given, the torso where it is (the IK's first attempt), the ratio printed. Writes a
// heat map (one panel per yaw) and a JSON of every cell.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/trial_world.h"
#include "dualpick/sim/pick_check.h"
#include "run/plot.h"

namespace dualpick::eval {
namespace {

// min, max, step -> the grid's values (max included when on the step).
std::vector<double> gridValues(const std::vector<double>& range, const std::string& option) {
  if (range.size() != 3 || !(range[2] > 0.0) || !(range[0] <= range[1]))
    throw std::invalid_argument(option + ": expected MIN MAX STEP with MIN <= MAX and STEP > 0");
  std::vector<double> v;
  for (int k = 0; range[0] + k * range[2] <= range[1] + 1e-9; ++k) v.push_back(range[0] + k * range[2]);
  return v;
}

// An IK failure without its numbers: "<pose>: <hand>: in collision | no configuration".
std::string failureKind(const std::string& failure) {
  const std::size_t first = failure.find(": ");
  const std::size_t second = first == std::string::npos ? first : failure.find(": ", first + 2);
  const std::string where = second == std::string::npos ? failure : failure.substr(0, second);
  return where + (failure.find("in collision") != std::string::npos ? ": in collision" : ": no configuration");
}

struct CellResult {
  Placement placement;
  int n = 0;
  int reachable = 0;           // IK with the scenario's bar rolls
  int reachable_baseline = 0;  // IK for the targets as given
  int executed = 0, succeeded = 0;
  std::map<std::string, int> failures;  // IK failure -> instances
};

Rgb shade(double fraction) {  // red (0) -> yellow -> green (1)
  const double f = std::clamp(fraction, 0.0, 1.0);
  return {static_cast<std::uint8_t>(f < 0.5 ? 220 : 220 - 180 * (f - 0.5) * 2), static_cast<std::uint8_t>(f < 0.5 ? 60 + 300 * f : 210),
          60};
}

// One panel per yaw; in a panel the robot looks up the image (world x up), world +y to the left.
Canvas heatMap(const std::vector<CellResult>& cells, const std::vector<double>& xs, const std::vector<double>& ys,
               const std::vector<double>& yaws, const std::string& title, bool executed) {
  constexpr int kCell = 22, kMargin = 40, kGap = 30, kPerRow = 4;
  const int ph = static_cast<int>(xs.size()) * kCell;
  const int pw = std::max(static_cast<int>(ys.size()) * kCell, Canvas::textWidth("yaw +0.00") + 10);
  const int rows = (static_cast<int>(yaws.size()) + kPerRow - 1) / kPerRow;
  const int cols = std::min<int>(kPerRow, static_cast<int>(yaws.size()));
  char axes[160];
  std::snprintf(axes, sizeof axes, "world x %.2f-%.2f m up, y %.2f-%.2f m right to left", xs.front(), xs.back(), ys.front(),
                ys.back());
  const int width = std::max({kMargin + cols * (pw + kGap), Canvas::textWidth(title) + 20, Canvas::textWidth(axes) + 20});
  Canvas c(width, 2 * kMargin + rows * (ph + kGap + 20) + 20);
  c.text(10, 10, title, {0, 0, 0});
  c.text(10, c.height() - 20, axes, {80, 80, 80});
  for (std::size_t w = 0; w < yaws.size(); ++w) {
    const int px = kMargin + static_cast<int>(w % kPerRow) * (pw + kGap);
    const int py = 2 * kMargin + static_cast<int>(w / kPerRow) * (ph + kGap + 20);
    char label[48];
    std::snprintf(label, sizeof label, "yaw %+.2f", yaws[w]);
    c.text(px, py - 16, label, {0, 0, 0});
    for (std::size_t i = 0; i < xs.size(); ++i)
      for (std::size_t j = 0; j < ys.size(); ++j) {
        const CellResult& r = cells[(i * ys.size() + j) * yaws.size() + w];
        const int x0 = px + static_cast<int>(ys.size() - 1 - j) * kCell, y0 = py + static_cast<int>(xs.size() - 1 - i) * kCell;
        c.fill(x0, y0, x0 + kCell - 1, y0 + kCell - 1, shade(r.n ? double(r.reachable) / r.n : 0.0));
        if (executed && r.executed > 0)  // the executed picks' share, inside
          c.fill(x0 + 6, y0 + 6, x0 + kCell - 7, y0 + kCell - 7, shade(double(r.succeeded) / r.executed));
      }
  }
  return c;
}

}  // namespace

Runner setupBenchReach(CLI::App& app) {
  struct Args {
    std::string category, scenario;
    int instances = 2;
    std::vector<double> x = {0.75, 1.10, 0.05}, y = {-0.30, 0.30, 0.10}, yaws;
    bool execute = false;
    int jobs = 2;
    std::string json, png;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--category", a->category, "Object category (objects list)")->required();
  app.add_option("--scenario", a->scenario,
                 "Scenario whose world (sim_options), split, instances and pick options are used (default: the "
                 "defaults, the test split)")
      ->check(CLI::ExistingFile);
  app.add_option("--instances", a->instances, "The first N instances (of the scenario's, or of the test split)")
      ->check(CLI::PositiveNumber);
  app.add_option("--x", a->x, "MIN MAX STEP of the world x (m)")->expected(3);
  app.add_option("--y", a->y, "MIN MAX STEP of the world y (m)")->expected(3);
  app.add_option("--yaws", a->yaws, "Object yaws in the world (rad; default the eight multiples of pi/4)");
  app.add_flag("--execute", a->execute, "Also execute each reachable cell's grasp from its pre-grasps (slow)");
  app.add_option("--jobs", a->jobs, "Threads")->check(CLI::PositiveNumber);
  app.add_option("--json", a->json, "Write every cell as JSON");
  app.add_option("--png", a->png, "Write the heat map (one panel per yaw)");
  return [a]() {
    const auto wall = std::chrono::steady_clock::now();
    Scenario s;
    if (!a->scenario.empty()) {
      s = loadScenario(a->scenario);
      if (s.task != "pick" || s.category != a->category)
        throw std::runtime_error("--scenario '" + a->scenario + "': a pick scenario of category '" + s.category +
                                 "', not of --category '" + a->category + "'");
      if (!s.meshes.empty())
        throw std::runtime_error("--scenario '" + a->scenario + "': real meshes have no true grasps to reach");
    }
    s.category = a->category;
    const std::vector<double> xs = gridValues(a->x, "--x"), ys = gridValues(a->y, "--y");
    std::vector<double> yaws = a->yaws;
    if (yaws.empty())
      for (int k = 0; k < 8; ++k) yaws.push_back(-M_PI + k * M_PI / 4);
    const sim::SimOptions so = simOptionsFrom(s.sim_options);
    std::vector<objects::ObjectInstance> instances = scenarioInstances(s, a->scenario.empty() ? "(defaults)" : a->scenario);
    if (static_cast<int>(instances.size()) > a->instances) instances.resize(static_cast<std::size_t>(a->instances));
    // Every grid point must be a valid placement of the world.
    Scenario bounds = s;
    bounds.placement = PlacementRegion{{xs.front(), xs.back()}, {ys.front(), ys.back()}, {yaws.front(), yaws.back()}};
    checkPlacements(bounds, so, "--x/--y");
    const kinematics::RobotModel model = kinematics::RobotModel::fromUrdfFile(sim::resolveModelPath(so.urdf));
    WorldCache worlds(s, so);

    std::vector<CellResult> cells;
    for (const double x : xs)
      for (const double y : ys)
        for (const double yaw : yaws) cells.push_back({{x, y, yaw}, 0, 0, 0, 0, 0, {}});
    std::vector<int> items(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) items[k] = static_cast<int>(k);
    std::mutex log;
    runParallel(items, a->jobs, [&](int k) {
      CellResult& c = cells[static_cast<std::size_t>(k)];
      for (const auto& o : instances) {
        TrialWorld w = makeTrialWorld(worlds, o, c.placement, s.seed + static_cast<unsigned>(k));
        const pipeline::GraspConfigurations ik = trueGraspIk(model, w, o);
        ++c.n;
        if (!ik.failure.empty()) {
          ++c.failures[failureKind(ik.failure)];
          continue;
        }
        ++c.reachable;
        // The IK tries the targets as given, the torso where it is, first: the baseline.
        c.reachable_baseline += ik.roll == std::array<double, 2>{0.0, 0.0} && ik.torso_turn == 0.0 ? 1 : 0;
        if (!a->execute) continue;
        if (ik.torso_turn != 0.0) {
          const auto torso = model.joints()[static_cast<std::size_t>(model.jointIndex(w.pick.torso_joint))].q_index;
          w.robot->teleport({w.pick.torso_joint}, ik.q_start.segment(torso, 1));
        }
        w.robot->teleport(pipeline::plannedJoints(), ik.q_pregrasp);
        w.robot->step(100);
        pipeline::PickResult r;
        r.q_pregrasp = ik.q_pregrasp;
        r.q_grasp = ik.q_grasp;
        pipeline::executeGrasp(*w.robot, model, w.pick, r);
        ++c.executed;
        c.succeeded += r.completed && sim::checkPick(*w.robot, kTargetBody, o, w.rest_z).success ? 1 : 0;
      }
      const std::lock_guard<std::mutex> lock(log);
      spdlog::debug("({:.2f}, {:.2f}) yaw {:+.2f}: IK {}/{} (without turns {}), executed {}/{}", c.placement.x,
                    c.placement.y, c.placement.yaw, c.reachable, c.n, c.reachable_baseline, c.succeeded, c.executed);
    });

    int n = 0, reachable = 0, baseline = 0, executed = 0, succeeded = 0;
    std::map<std::string, int> failures;
    nlohmann::json rows = nlohmann::json::array();
    for (const CellResult& c : cells) {
      n += c.n;
      reachable += c.reachable;
      baseline += c.reachable_baseline;
      executed += c.executed;
      succeeded += c.succeeded;
      for (const auto& [f, k] : c.failures) failures[f] += k;
      nlohmann::json row = {{"x", c.placement.x}, {"y", c.placement.y}, {"yaw", c.placement.yaw}, {"instances", c.n},
                            {"ik_reachable", c.reachable}, {"ik_reachable_without_turns", c.reachable_baseline},
                            {"ik_failures", c.failures}};
      if (a->execute) row["executed"] = {{"n", c.executed}, {"succeeded", c.succeeded}};
      rows.push_back(row);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
    spdlog::info("bench reach, {}: {} placements x {} instances ({} x, {} y, {} yaws) in {:.0f} s", a->category,
                 cells.size(), instances.size(), xs.size(), ys.size(), yaws.size(), seconds);
    spdlog::info("collision-free IK for pre-grasps, grasps and lift: {}/{} ({:.0f} %); without turning the hands about "
                 "their bars or the torso (baseline) {}/{}: ratio {:.2f}",
                 reachable, n, 100.0 * reachable / std::max(n, 1), baseline, n, double(reachable) / std::max(baseline, 1));
    for (const auto& [f, k] : failures) spdlog::info("  IK failed at {}: {}", f, k);
    for (std::size_t w = 0; w < yaws.size(); ++w) {
      int nw = 0, rw = 0;
      for (std::size_t k = w; k < cells.size(); k += yaws.size()) nw += cells[k].n, rw += cells[k].reachable;
      spdlog::info("  yaw {:+.2f}: {}/{} reachable", yaws[w], rw, nw);
    }
    if (a->execute) spdlog::info("executed from the pre-grasps: {}/{} succeeded", succeeded, executed);
    if (!a->png.empty()) {
      writePng(a->png, heatMap(cells, xs, ys, yaws, a->category + ": share of instances with collision-free IK", a->execute));
      spdlog::info("wrote {}", a->png);
    }
    if (!a->json.empty()) {
      nlohmann::json names = nlohmann::json::array();
      for (const auto& o : instances) names.push_back(o.name);
      writeResult(a->json, {{"category", a->category},
                            {"scenario", a->scenario},
                            {"instances", names},
                            {"grid", {{"x", xs}, {"y", ys}, {"yaw", yaws}}},
                            {"n", n},
                            {"ik_reachable", reachable},
                            {"ik_reachable_without_turns", baseline},
                            {"ik_failures", failures},
                            {"executed", a->execute ? nlohmann::json{{"n", executed}, {"succeeded", succeeded}} : nlohmann::json()},
                            {"cells", rows},
                            {"time_s", seconds}});
      spdlog::info("wrote {}", a->json);
    }
    return 0;
  };
}

}  // namespace dualpick::eval
