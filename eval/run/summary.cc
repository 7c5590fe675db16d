#include "run/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace dualpick::eval {

using nlohmann::json;

const std::vector<std::string>& componentNames() {
  static const std::vector<std::string> names = {"segmentation", "pose", "grasp", "trajectory", "pipeline"};
  return names;
}

std::string yawKey(double yaw) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f", std::abs(yaw) < 0.005 ? 0.0 : yaw);  // no "-0.00"
  return buf;
}

namespace {

// The record stages of each component (the first is the one that marks it reached).
const std::map<std::string, std::vector<std::string>>& componentStages() {
  static const std::map<std::string, std::vector<std::string>> m = {{"segmentation", {"segmentation"}},
                                                                     {"pose", {"cloud", "pose"}},
                                                                     {"grasp", {"grasp", "ik"}},
                                                                     {"trajectory", {"trajectory"}}};
  return m;
}

json rate(int k, int n) { return n > 0 ? json(static_cast<double>(k) / n) : json(nullptr); }

struct Counts {
  int trials = 0, successes = 0, functional = 0;
  void add(const TrialRecord& r) {
    ++trials;
    successes += r.success;
    functional += r.functional_success;
  }
  void into(json& j) const {
    j["trials"] = trials;
    j["successes"] = successes;
    j["functional_successes"] = functional;
    j["success_rate"] = rate(successes, trials);
    j["functional_success_rate"] = rate(functional, trials);
  }
};

json componentJson(const std::string& name, const std::vector<TrialRecord>& records) {
  std::vector<double> t;
  int reached = 0, passed = 0;
  for (const auto& r : records) {
    const auto it = r.times_s.find(name);
    if (it != r.times_s.end() && std::isfinite(it->second)) t.push_back(it->second);
    if (name == "pipeline") {
      ++reached;
      passed += r.success;
      continue;
    }
    const auto& stages = componentStages().at(name);
    if (!r.stages.count(stages.front())) continue;
    ++reached;
    passed += std::all_of(stages.begin(), stages.end(), [&](const std::string& s) {
      const auto st = r.stages.find(s);
      return st != r.stages.end() && st->second.ok;
    });
  }
  json j;
  j["n"] = t.size();
  j["reached"] = reached;
  j["passed"] = passed;
  j["success_rate"] = rate(passed, static_cast<int>(records.size()));
  if (t.empty()) {
    j["mean_s"] = nullptr;
    j["std_s"] = nullptr;
    return j;
  }
  double mean = 0;
  for (const double x : t) mean += x;
  mean /= static_cast<double>(t.size());
  double ss = 0;
  for (const double x : t) ss += (x - mean) * (x - mean);
  j["mean_s"] = mean;
  j["std_s"] = t.size() > 1 ? std::sqrt(ss / static_cast<double>(t.size() - 1)) : 0.0;
  return j;
}

json median(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Simulated against wall-clock time, over the trials that simulated (a robot's trials do not).
json speedJson(const std::vector<TrialRecord>& records) {
  double sim = 0.0, wall = 0.0;
  std::vector<double> factors, pipeline;
  for (const auto& r : records) {
    if (r.sim_time_s > 0.0 && r.wall_s > 0.0) {
      sim += r.sim_time_s;
      wall += r.wall_s;
      factors.push_back(r.sim_time_s / r.wall_s);
    }
    const auto p = r.times_s.find("pipeline");
    if (p != r.times_s.end() && std::isfinite(p->second)) pipeline.push_back(p->second);
  }
  return {{"sim_s", sim},
          {"wall_s", wall},
          {"realtime_factor", wall > 0.0 ? json(sim / wall) : json(nullptr)},
          {"realtime_factor_median", median(factors)},
          {"pipeline_s_median", median(pipeline)}};
}

}  // namespace

json summarise(const std::string& scenario, std::vector<TrialRecord> records) {
  std::sort(records.begin(), records.end(), [](const TrialRecord& a, const TrialRecord& b) { return a.trial < b.trial; });
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (i > 0 && records[i].trial == records[i - 1].trial)
      throw std::invalid_argument("trial " + std::to_string(records[i].trial) + " appears twice");
    if (records[i].scenario != scenario)
      throw std::invalid_argument("trial " + std::to_string(records[i].trial) + " is of scenario '" +
                                  records[i].scenario + "', not '" + scenario + "'");
  }
  Counts all;
  int first_n = 0, first_ok = 0;
  std::map<std::string, Counts> per;
  std::map<std::string, int> failures;
  std::map<std::string, std::map<int, std::vector<const TrialRecord*>>> groups;  // instance, orientation
  json per_instance = json::object();
  for (const auto& r : records) {
    all.add(r);
    per[r.instance].add(r);
    if (!r.success) ++failures[r.failed_stage];
    if (r.attempt == 1) {
      ++first_n;
      first_ok += r.success;
    }
    json& inst = per_instance[r.instance];
    if (!inst.contains("category")) inst["category"] = r.category;
    if (!inst.contains("orientations")) inst["orientations"] = json::object();
    if (r.orientation >= 0) groups[r.instance][r.orientation].push_back(&r);
  }
  // One entry per orientation index, keyed by the yaw of its first trial (records carry the
  // scenario's nominal yaw; a noisy actual yaw would otherwise split the group).
  for (const auto& [name, by_index] : groups)
    for (const auto& [index, trials] : by_index) {
      json o = {{"orientation", index}, {"attempts", trials.size()}, {"attempts_until_success", nullptr},
                {"first_attempt_success", false}};
      for (const TrialRecord* r : trials) {
        if (r->success && (o["attempts_until_success"].is_null() || o["attempts_until_success"].get<int>() > r->attempt))
          o["attempts_until_success"] = r->attempt;
        if (r->attempt == 1 && r->success) o["first_attempt_success"] = true;
      }
      json& orientations = per_instance[name]["orientations"];
      const std::string key = yawKey(trials.front()->yaw);
      if (orientations.contains(key))
        throw std::invalid_argument("instance '" + name + "': orientations " + orientations[key]["orientation"].dump() +
                                    " and " + std::to_string(index) + " both have yaw " + key);
      orientations[key] = o;
    }
  for (const auto& [name, c] : per) c.into(per_instance[name]);

  json s;
  s["scenario"] = scenario;
  all.into(s);
  s["first_attempt_success_rate"] = rate(first_ok, first_n);
  s["failures"] = failures;
  s["per_instance"] = per_instance;
  json components = json::object();
  for (const auto& c : componentNames()) components[c] = componentJson(c, records);
  s["components"] = components;
  s["speed"] = speedJson(records);
  return s;
}

}  // namespace dualpick::eval
