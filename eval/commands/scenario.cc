// loadScenario: YAML -> Scenario, strict (unknown keys are errors).
#include "commands/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <stdexcept>

#include "commands/trajopt_protocols.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/perception/labels.h"
#include "dualpick/core/planning/planners.h"

namespace dualpick::eval {
namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error("scenario '" + path_ + "': '" + key + "': " + what);
  }
  void checkKeys(const YAML::Node& node, const std::string& where, const std::set<std::string>& known) const {
    if (!node.IsMap()) fail(where.empty() ? "(document)" : where, "must be a mapping");
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) fail(where.empty() ? "(document)" : where, "has a key that is not a name");
      const std::string key = kv.first.Scalar();
      if (!known.count(key)) fail(where.empty() ? key : where + "." + key, "unknown key");
    }
  }
  template <typename T>
  void get(const YAML::Node& node, const std::string& key, const std::string& where, T& out) const {
    if (!node[key]) return;
    try {
      out = node[key].as<T>();
    } catch (const YAML::Exception&) {
      fail(where.empty() ? key : where + "." + key, "has the wrong type");
    }
  }

 private:
  std::string path_;
};

}  // namespace

Scenario loadScenario(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("scenario '" + path + "': " + e.what());
  }
  const Reader r(path);
  Scenario s;
  s.name = std::filesystem::path(path).stem().string();
  r.checkKeys(root, "", {"name", "category", "split", "instances", "shape_space", "sim_options", "x", "y", "yaw_offset",
                         "yaws", "yaw_noise", "settle_time", "oracle_grasps", "protocol", "max_attempts", "trials", "seed", "pick",
                         "task", "plan", "meshes", "placement", "distractors"});
  r.get(root, "name", "", s.name);
  r.get(root, "category", "", s.category);
  r.get(root, "split", "", s.split);
  r.get(root, "instances", "", s.instances);
  r.get(root, "shape_space", "", s.shape_space);
  r.get(root, "sim_options", "", s.sim_options);
  // Files the scenario names are relative to the scenario's folder (scenarios/worlds/...).
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (std::string* file : {&s.sim_options, &s.shape_space})
    if (!file->empty() && std::filesystem::path(*file).is_relative()) *file = (folder / *file).lexically_normal().string();
  if (const YAML::Node list = root["meshes"]) {
    if (!list.IsSequence()) r.fail("meshes", "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "meshes[" + std::to_string(i) + "]";
      r.checkKeys(list[i], where, {"file", "name", "scale", "up", "forward", "mass", "auto_frame", "scale_range", "frame_check"});
      ScenarioMesh m;
      r.get(list[i], "file", where, m.file);
      r.get(list[i], "name", where, m.name);
      r.get(list[i], "scale", where, m.scale);
      r.get(list[i], "up", where, m.up);
      r.get(list[i], "forward", where, m.forward);
      r.get(list[i], "mass", where, m.mass);
      r.get(list[i], "auto_frame", where, m.auto_frame);
      r.get(list[i], "frame_check", where, m.frame_check);
      if (m.auto_frame && list[i]["frame_check"]) r.fail(where + ".frame_check", "checks given axes: not with auto_frame");
      if (list[i]["scale_range"]) {
        std::vector<double> range;
        r.get(list[i], "scale_range", where, range);
        if (range.size() != 2 || !(range[0] > 0.0) || !(range[1] >= range[0]))
          r.fail(where + ".scale_range", "must be [min, max] with 0 < min <= max");
        if (!m.auto_frame) r.fail(where + ".scale_range", "needs auto_frame: true");
        if (list[i]["scale"]) r.fail(where + ".scale_range", "cannot be given with 'scale'");
        m.scale_range = {range[0], range[1]};
      }
      if (m.auto_frame && (list[i]["up"] || list[i]["forward"]))
        r.fail(where + ".auto_frame", "finds 'up' and 'forward': give either auto_frame or the axes");
      if (m.file.empty()) r.fail(where + ".file", "is missing");
      if (std::filesystem::path(m.file).is_relative()) m.file = (folder / m.file).lexically_normal().string();
      if (m.name.empty()) m.name = std::filesystem::path(m.file).stem().string();
      if (!(m.scale > 0.0)) r.fail(where + ".scale", "must be positive");
      if (!(m.mass > 0.0)) r.fail(where + ".mass", "must be positive (kg)");
      s.meshes.push_back(m);
    }
    if (!s.instances.empty()) r.fail("meshes", "names real meshes: 'instances' (of the generated split) cannot be given too");
  }
  r.get(root, "x", "", s.x);
  r.get(root, "y", "", s.y);
  r.get(root, "yaw_offset", "", s.yaw_offset);
  r.get(root, "yaws", "", s.yaws);
  if (const YAML::Node p = root["placement"]) {
    for (const char* fixed : {"x", "y", "yaw_offset", "yaws"})
      if (root[fixed]) r.fail(fixed, "cannot be given with 'placement' (the region places every trial)");
    r.checkKeys(p, "placement", {"x", "y", "yaw"});
    PlacementRegion region;
    const std::pair<const char*, std::array<double, 2>*> ranges[] = {{"x", &region.x}, {"y", &region.y}, {"yaw", &region.yaw}};
    for (const auto& [key, range] : ranges) {
      const std::string where = std::string("placement.") + key;
      if (!p[key]) r.fail(where, "is missing: [min, max]");
      std::vector<double> v;
      r.get(p, key, "placement", v);
      if (v.size() != 2) r.fail(where, "must be [min, max], has " + std::to_string(v.size()) + " values");
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && v[0] <= v[1])) r.fail(where, "must be [min, max] with min <= max");
      *range = {v[0], v[1]};
    }
    if (!(region.yaw[1] - region.yaw[0] <= 2.0 * M_PI + 1e-9)) r.fail("placement.yaw", "spans more than the whole circle");
    s.placement = region;
    s.yaws = {0.0};  // one cell per instance: the region turns it
  }
  if (const YAML::Node d = root["distractors"]) {
    r.checkKeys(d, "distractors", {"count", "kinds", "clearance", "max_gap"});
    DistractorOptions o;
    if (d["count"]) {
      std::vector<int> count;
      r.get(d, "count", "distractors", count);
      if (count.size() != 2) r.fail("distractors.count", "must be [min, max], has " + std::to_string(count.size()) + " values");
      if (!(count[0] >= 0 && count[0] <= count[1] && count[1] <= 6))
        r.fail("distractors.count", "must be [min, max] with 0 <= min <= max <= 6");
      o.count = {count[0], count[1]};
    }
    r.get(d, "kinds", "distractors", o.kinds);
    r.get(d, "clearance", "distractors", o.clearance);
    r.get(d, "max_gap", "distractors", o.max_gap);
    if (o.kinds.empty()) r.fail("distractors.kinds", "is empty");
    for (const std::string& kind : o.kinds) {
      if (kind == "box" || kind == "cylinder") continue;
      try {
        if (!objects::category(kind).generated())
          r.fail("distractors.kinds", "'" + kind + "' is a category trained from files: distractors are generated instances");
      } catch (const std::invalid_argument& e) {
        r.fail("distractors.kinds", "'" + kind + "' is neither 'box', 'cylinder' nor a category: " + e.what());
      }
      if (kind == s.category)
        r.fail("distractors.kinds", "'" + kind + "' is the category to pick: the trial would have two to choose from");
    }
    if (!(o.clearance >= 0.0 && o.clearance <= 0.3)) r.fail("distractors.clearance", "must be in [0, 0.3] m");
    if (!(o.max_gap >= o.clearance && o.max_gap <= 1.0)) r.fail("distractors.max_gap", "must be in [clearance, 1] m");
    s.distractors = o;
  }
  r.get(root, "yaw_noise", "", s.yaw_noise);
  r.get(root, "settle_time", "", s.settle_time);
  r.get(root, "oracle_grasps", "", s.oracle_grasps);
  r.get(root, "protocol", "", s.protocol);
  r.get(root, "max_attempts", "", s.max_attempts);
  r.get(root, "trials", "", s.trials);
  r.get(root, "seed", "", s.seed);
  r.get(root, "task", "", s.task);
  if (s.task != "pick" && s.task != "plan") r.fail("task", "must be 'pick' or 'plan', is '" + s.task + "'");
  if (const YAML::Node p = root["plan"]) {
    if (s.task != "plan") r.fail("plan", "needs task: plan");
    r.checkKeys(p, "plan", {"protocol", "planner", "time_limit_s", "execute"});
    r.get(p, "protocol", "plan", s.plan.protocol);
    r.get(p, "planner", "plan", s.plan.planner);
    r.get(p, "time_limit_s", "plan", s.plan.time_limit_s);
    r.get(p, "execute", "plan", s.plan.execute);
  }
  if (s.task == "plan") {
    try {
      (void)trajoptProtocol(s.plan.protocol);
    } catch (const std::invalid_argument& e) {
      r.fail("plan.protocol", e.what());
    }
    try {
      (void)planning::planner(s.plan.planner);
    } catch (const std::invalid_argument& e) {
      r.fail("plan.planner", e.what());
    }
    if (!(s.plan.time_limit_s > 0.0)) r.fail("plan.time_limit_s", "must be positive");
    if (s.plan.execute && s.plan.protocol != "bar")
      r.fail("plan.execute", "only the protocol 'bar' has something to execute (the bar on the wrists), not '" +
                                 s.plan.protocol + "'");
  }
  if (const YAML::Node p = root["pick"]) {
    pipeline::PickOptions& o = s.pick;
    r.checkKeys(p, "pick", {"detector", "planner", "planning_time_limit_s", "approach_speed", "posture", "force_limit",
                            "lift_height", "hold_time", "velocity_scale", "timing", "object_sphere_radius", "object_spheres", "cluster_gap", "weights",
                            "ik_collision_retries", "bar_rolls", "nominal_bar_radius", "press", "torso_yaws", "half_turn_check", "half_turn_fallback_ratio",
                            "free_space_margin", "free_space_weight", "unseen_weight"});
    r.get(p, "detector", "pick", o.detector);
    r.get(p, "planner", "pick", o.planner);
    r.get(p, "planning_time_limit_s", "pick", o.planning_time_limit_s);
    r.get(p, "approach_speed", "pick", o.approach_speed);
    r.get(p, "posture", "pick", o.posture);
    r.get(p, "force_limit", "pick", o.force_limit);
    r.get(p, "lift_height", "pick", o.lift_height);
    r.get(p, "hold_time", "pick", o.hold_time);
    r.get(p, "velocity_scale", "pick", o.planning.velocity_scale);
    if (p["timing"]) {
      std::string timing = planning::toString(o.planning.timing);
      r.get(p, "timing", "pick", timing);
      try {
        o.planning.timing = planning::timingFromString(timing);
      } catch (const std::invalid_argument& e) {
        r.fail("pick.timing", e.what());
      }
    }
    r.get(p, "object_sphere_radius", "pick", o.object_sphere_radius);
    r.get(p, "object_spheres", "pick", o.object_spheres);
    r.get(p, "cluster_gap", "pick", o.detection.cluster_gap);
    r.get(p, "weights", "pick", o.detection.weights);
    r.get(p, "ik_collision_retries", "pick", o.ik_collision_retries);
    r.get(p, "bar_rolls", "pick", o.bar_rolls);
    r.get(p, "torso_yaws", "pick", o.torso_yaws);
    r.get(p, "half_turn_check", "pick", o.half_turn_check);
    r.get(p, "half_turn_fallback_ratio", "pick", o.half_turn_fallback_ratio);
    if (!std::isfinite(o.half_turn_fallback_ratio)) r.fail("pick.half_turn_fallback_ratio", "must be a finite number");
    r.get(p, "free_space_margin", "pick", o.free_space.margin);
    o.free_space_pull_options.margin = o.free_space.margin;
    r.get(p, "free_space_weight", "pick", o.registration.free_space_weight);
    if (!(o.registration.free_space_weight >= 0.0 && std::isfinite(o.registration.free_space_weight)))
      r.fail("pick.free_space_weight", "must be a finite number >= 0");
    r.get(p, "unseen_weight", "pick", o.registration.unseen_weight);
    if (!(o.registration.unseen_weight >= 0.0 && std::isfinite(o.registration.unseen_weight)))
      r.fail("pick.unseen_weight", "must be a finite number >= 0");
    r.get(p, "nominal_bar_radius", "pick", o.nominal_bar_radius);
    if (p["press"]) {
      std::vector<double> press;
      r.get(p, "press", "pick", press);
      if (press.size() != 2) r.fail("pick.press", "must list two lengths (left, right hand), has " + std::to_string(press.size()));
      for (std::size_t hand = 0; hand < std::min<std::size_t>(press.size(), 2); ++hand) {
        if (!(press[hand] >= 0.0 && press[hand] <= 0.03)) r.fail("pick.press", "lengths must be within [0, 0.03] m");
        o.press[hand] = press[hand];
      }
    }
    try {
      (void)pipeline::detector(o.detector);
      (void)planning::planner(o.planner);
    } catch (const std::invalid_argument& e) {
      r.fail("pick", e.what());
    }
    if (!(o.force_limit > 0.0 && o.force_limit <= 1.0)) r.fail("pick.force_limit", "must be in (0, 1]");
    if (!(o.lift_height > 0.0)) r.fail("pick.lift_height", "must be positive");
    if (!(o.hold_time >= 0.0)) r.fail("pick.hold_time", "must be >= 0");
    if (!(o.approach_speed > 0.0 && o.approach_speed <= 1.0)) r.fail("pick.approach_speed", "must be in (0, 1]");
    if (o.ik_collision_retries < 0) r.fail("pick.ik_collision_retries", "must be >= 0");
    for (const double a : o.bar_rolls)
      if (!(std::abs(a) <= 1.0)) r.fail("pick.bar_rolls", "angles must be within [-1, 1] rad, has " + std::to_string(a));
    for (const double a : o.torso_yaws)
      if (!(std::abs(a) <= 1.5)) r.fail("pick.torso_yaws", "positions must be within [-1.5, 1.5] rad, has " + std::to_string(a));
    if (!(o.free_space.margin > 0.0 && o.free_space.margin <= 0.2)) r.fail("pick.free_space_margin", "must be in (0, 0.2] m");
    if (!(o.nominal_bar_radius >= 0.0 && o.nominal_bar_radius <= 0.05)) r.fail("pick.nominal_bar_radius", "must be in [0, 0.05] m");
  }
  if (s.task == "pick") {
    try {
      const objects::Category& c = objects::category(s.category);
      if (!c.generated() && s.meshes.empty())
        r.fail("meshes", "category '" + s.category + "' is trained from files and has no generator: list its instances as meshes");
      const auto& classes = perception::classNames();
      if (s.pick.detector == "network" && std::find(classes.begin(), classes.end(), s.category) == classes.end())
        r.fail("pick.detector", "the network segments no class '" + s.category + "': use the tabletop detector");
    } catch (const std::invalid_argument& e) {
      r.fail("category", e.what());
    }
  }
  if (s.protocol != "attempts" && s.protocol != "trials") r.fail("protocol", "must be 'attempts' or 'trials', is '" + s.protocol + "'");
  if (s.protocol == "attempts" && s.max_attempts < 1) r.fail("max_attempts", "must be >= 1");
  if (s.protocol == "trials" && s.trials < 1) r.fail("trials", "must be >= 1 with protocol 'trials'");
  if (s.yaws.empty()) r.fail("yaws", "is empty");
  if (s.placement && s.protocol != "trials")
    r.fail("placement", "draws a placement per trial: it needs protocol: trials (attempts repeat one placement)");
  if (s.distractors && s.task != "pick") r.fail("distractors", "needs task: pick");
  if (!s.meshes.empty() && s.oracle_grasps) r.fail("oracle_grasps", "real meshes have no ground-truth grasps");
  if (s.split != "train" && s.split != "test") r.fail("split", "must be 'train' or 'test', is '" + s.split + "'");
  if (!(s.settle_time >= 0.0)) r.fail("settle_time", "must be >= 0");
  return s;
}

Placement placementOf(const Scenario& s, int orientation, unsigned trial_seed) {
  if (!s.placement) return {s.x, s.y, s.yaw_offset + s.yaws.at(static_cast<std::size_t>(orientation))};
  // Its own stream of the trial's seed: the noise and the planners draw from theirs.
  std::seed_seq seq{trial_seed, 0x504c4143u};
  std::mt19937 rng(seq);
  const auto draw = [&](const std::array<double, 2>& range) {
    return range[0] == range[1] ? range[0] : std::uniform_real_distribution<double>(range[0], range[1])(rng);
  };
  Placement p;
  p.x = draw(s.placement->x);
  p.y = draw(s.placement->y);
  p.yaw = draw(s.placement->yaw);
  return p;
}

}  // namespace dualpick::eval
