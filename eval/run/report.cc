#include "run/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "run/files.h"
#include "run/provenance.h"
#include "run/summary.h"

namespace dualpick::eval {

using nlohmann::json;

namespace {

std::string percent(const json& rate) {
  if (!rate.is_number()) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100.0 * rate.get<double>());
  return buf;
}

std::string seconds(const json& c) {
  if (!c["mean_s"].is_number()) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f ± %.3f", c["mean_s"].get<double>(), c["std_s"].get<double>());
  return buf;
}

std::string count(const json& inst, const char* k) {
  return std::to_string(inst[k].get<int>()) + "/" + std::to_string(inst["trials"].get<int>());
}


// The seed's Table I for planning batches (task plan): per problem the success rate and the
// planner's time, mean ± std as the seed prints it.
void writeTableI(std::ostringstream& md, const std::vector<TrialRecord>& records) {
  std::map<std::string, std::vector<const TrialRecord*>> problems;
  for (const auto& r : records) problems[r.instance].push_back(&r);
  md << "## Success and runtime per problem (Table I)\n\n"
     << "Runtime: the planner's time per run (all runs, failed ones at the time they stopped); closure deviation: "
        "the largest over the valid runs, measured densely.\n\n"
     << "| problem | success | runtime (s), mean ± std | median (s) | max closure deviation (m / rad) |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& [name, list] : problems) {
    std::vector<double> t;
    int ok = 0;
    double dev_t = 0.0, dev_r = 0.0;
    for (const TrialRecord* r : list) {
      const auto it = r->times_s.find("trajectory");
      t.push_back(it == r->times_s.end() ? 0.0 : it->second);
      if (!r->success) continue;
      ++ok;
      dev_t = std::max(dev_t, r->extra.value("max_closure_translation_m", 0.0));
      dev_r = std::max(dev_r, r->extra.value("max_closure_rotation_rad", 0.0));
    }
    const double mean = std::accumulate(t.begin(), t.end(), 0.0) / static_cast<double>(t.size());
    double var = 0.0;
    for (const double x : t) var += (x - mean) * (x - mean);
    std::vector<double> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %d/%zu (%.0f %%) | %.3f ± %.3f | %.3f | %.1e / %.1e |\n", name.c_str(), ok,
                  list.size(), 100.0 * ok / static_cast<double>(list.size()), mean,
                  std::sqrt(var / static_cast<double>(t.size())),
                  0.5 * (sorted[(sorted.size() - 1) / 2] + sorted[sorted.size() / 2]), dev_t, dev_r);
    md << line;
  }
}

// The seed's Table 2: per instance the attempt that first succeeded at each yaw. Its columns are the orientations, in the scenario's order (orientation index).
void writeTable2(std::ostringstream& md, const json& s) {
  std::map<int, std::string> columns;
  for (const auto& [name, inst] : s["per_instance"].items())
    for (const auto& [key, o] : inst["orientations"].items()) columns.emplace(o["orientation"].get<int>(), key);
  md << "## Attempts until success per orientation (Table 2)\n\n"
     << "Cells: the attempt that first succeeded for that yaw (rad), or `-` (n) when none of its n attempts did.\n\n"
     << "| instance |";
  for (const auto& [idx, key] : columns) md << " yaw " << key << " |";
  md << " success rate of attempts | first attempt success | functional |\n|---|";
  for (std::size_t i = 0; i < columns.size(); ++i) md << "---|";
  md << "---|---|---|\n";
  for (const auto& [name, inst] : s["per_instance"].items()) {
    md << "| " << name << " |";
    int first_n = 0, first_ok = 0;
    for (const auto& [idx, key] : columns) {
      const json& orientations = inst["orientations"];
      if (!orientations.contains(key)) {
        md << " |";
        continue;
      }
      const json& o = orientations[key];
      ++first_n;
      first_ok += o["first_attempt_success"].get<bool>();
      if (o["attempts_until_success"].is_null())
        md << " - (" << o["attempts"] << ") |";
      else
        md << " " << o["attempts_until_success"] << " |";
    }
    md << " " << percent(inst["success_rate"]) << " (" << count(inst, "successes") << ") | "
       << (first_n ? std::to_string(first_ok) + "/" + std::to_string(first_n) : std::string("n/a")) << " | "
       << percent(inst["functional_success_rate"]) << " (" << count(inst, "functional_successes") << ") |\n";
  }
}

}  // namespace

std::string reportMarkdown(const std::string& scenario_name, const std::vector<TrialRecord>& records,
                           const json& s) {
  std::ostringstream md;
  md << "# " << scenario_name << "\n\n"
     << s["trials"].get<int>() << " trials: success " << percent(s["success_rate"]) << " (" << s["successes"]
     << "), functional " << percent(s["functional_success_rate"]) << " (" << s["functional_successes"]
     << "), first attempt " << percent(s["first_attempt_success_rate"]) << ".\n\n";
  if (s.contains("provenance")) {
    const Provenance p = provenanceFromJson(s["provenance"], "summary");
    md << "Made by `" << p.command << "` at commit " << p.commit << " on " << p.date << ".\n\n";
  }

  // Planning batches (task plan: category "plan:PROTOCOL") have problems, not yaws and attempts.
  const bool plan = !records.empty() && std::all_of(records.begin(), records.end(), [](const TrialRecord& r) {
    return r.category.rfind("plan:", 0) == 0;
  });
  if (plan)
    writeTableI(md, records);
  else
    writeTable2(md, s);

  md << "\n## Runtime and success per component (Table 3)\n\n"
     << "Success rate: the fraction of all trials that reached the component and passed it.\n\n"
     << "| component | time (s), mean ± std | n | success rate |\n|---|---|---|---|\n";
  for (const auto& name : componentNames()) {
    const json& c = s["components"][name];
    md << "| " << name << " | " << seconds(c) << " | " << c["n"] << " | " << percent(c["success_rate"]) << " ("
       << c["passed"] << "/" << s["trials"] << ") |\n";
  }

  md << "\n## Failures per stage\n\n| stage | failures | first reason |\n|---|---|---|\n";
  std::map<std::string, std::string> first_reason;
  for (const auto& r : records)
    if (!r.success && !first_reason.count(r.failed_stage)) first_reason[r.failed_stage] = r.reason;
  for (const auto& stage : trialStageNames())
    if (s["failures"].contains(stage))
      md << "| " << stage << " | " << s["failures"][stage] << " | " << first_reason[stage] << " |\n";
  if (s["failures"].empty()) md << "| (none) | 0 | |\n";

  md << "\n## Plots\n\n![success rate per instance](success_per_instance.png)\n\n"
     << "![runtime per component](runtime_per_component.png)\n";
  if (hasPlacementMap(records)) md << "\n![success per placement](success_map.png)\n";
  return md.str();
}

Canvas successPlot(const json& s) {
  std::vector<Bar> bars;
  for (const auto& [name, inst] : s["per_instance"].items()) {
    Bar b;
    b.label = name;
    b.value = inst["success_rate"].is_number() ? 100.0 * inst["success_rate"].get<double>() : NAN;
    b.value_text = percent(inst["success_rate"]);
    bars.push_back(b);
  }
  BarChartOptions o;
  o.title = "success rate per instance: " + s["scenario"].get<std::string>();
  o.axis_label = "success rate of attempts (%)";
  o.max_value = 100;
  return barChart(bars, o);
}

Canvas runtimePlot(const json& s) {
  std::vector<Bar> bars;
  for (const auto& name : componentNames()) {
    const json& c = s["components"][name];
    Bar b;
    b.label = name;
    b.value = c["mean_s"].is_number() ? c["mean_s"].get<double>() : NAN;
    b.whisker = c["std_s"].is_number() ? c["std_s"].get<double>() : 0.0;
    if (std::isfinite(b.value)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f +- %.2f s", b.value, b.whisker);
      b.value_text = buf;
    }
    bars.push_back(b);
  }
  BarChartOptions o;
  o.title = "runtime per component: " + s["scenario"].get<std::string>();
  o.axis_label = "seconds (mean, whiskers: std)";
  o.bar_colour = {214, 120, 50};
  return barChart(bars, o);
}

namespace {
bool placementOf(const TrialRecord& r, double& x, double& y) {
  const json& p = r.extra.is_object() && r.extra.contains("placement") ? r.extra["placement"] : json();
  if (!p.is_object() || !p.contains("x") || !p.contains("y") || !p["x"].is_number() || !p["y"].is_number()) return false;
  x = p["x"].get<double>();
  y = p["y"].get<double>();
  return true;
}
}  // namespace

bool hasPlacementMap(const std::vector<TrialRecord>& records) {
  std::set<std::pair<double, double>> places;
  double x = 0.0, y = 0.0;
  for (const auto& r : records)
    if (placementOf(r, x, y)) places.insert({x, y});
  return places.size() > 1;
}

Canvas successMap(const std::vector<TrialRecord>& records, const std::string& title) {
  constexpr int kSize = 420, kMargin = 50, kDot = 4;
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9, x = 0.0, y = 0.0;
  for (const auto& r : records)
    if (placementOf(r, x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  const double span = std::max({x1 - x0, y1 - y0, 0.05}) * 1.1;  // m over kSize pixels, square
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  std::vector<std::string> stages;
  for (const auto& r : records)
    if (!r.success && std::find(stages.begin(), stages.end(), r.failed_stage) == stages.end()) stages.push_back(r.failed_stage);
  Canvas c(kSize + 2 * kMargin, kSize + 2 * kMargin + 20 * static_cast<int>(stages.size() + 2));
  c.text(10, 10, title, {0, 0, 0});
  c.fill(kMargin, kMargin, kMargin + kSize, kMargin + kSize, {235, 225, 205});  // the table top
  for (const auto& r : records) {
    if (!placementOf(r, x, y)) continue;
    const int px = kMargin + static_cast<int>(std::lround((0.5 - (y - cy) / span) * kSize));
    const int py = kMargin + static_cast<int>(std::lround((0.5 - (x - cx) / span) * kSize));
    const Rgb colour = r.functional_success ? Rgb{40, 160, 60} : r.success ? Rgb{150, 210, 120} : Rgb{210, 50, 50};
    c.fill(px - kDot, py - kDot, px + kDot + 1, py + kDot + 1, colour);
    if (!r.success) {
      const auto k = std::find(stages.begin(), stages.end(), r.failed_stage) - stages.begin();
      c.text(px + kDot + 2, py - 5, std::to_string(k + 1), {120, 20, 20}, 2);
    }
  }
  char axes[160];
  std::snprintf(axes, sizeof axes, "world x %.2f-%.2f m up, y %.2f-%.2f m right to left", cx - 0.5 * span, cx + 0.5 * span,
                cy - 0.5 * span, cy + 0.5 * span);
  int ly = kMargin + kSize + 12;
  c.text(10, ly, axes, {80, 80, 80});
  c.text(10, ly += 20, "green: functional, light green: success, red: failed at", {80, 80, 80});
  for (std::size_t k = 0; k < stages.size(); ++k) c.text(30, ly += 20, std::to_string(k + 1) + ": " + stages[k], {120, 20, 20});
  return c;
}

void writeReport(const std::string& dir, const std::string& scenario_name, const std::vector<TrialRecord>& records,
                 const json& summary) {
  const std::filesystem::path d(dir);
  writePng((d / "success_per_instance.png").string(), successPlot(summary));
  writePng((d / "runtime_per_component.png").string(), runtimePlot(summary));
  if (hasPlacementMap(records)) writePng((d / "success_map.png").string(), successMap(records, "success per placement: " + scenario_name));
  writeFileAtomically((d / "report.md").string(), reportMarkdown(scenario_name, records, summary));
}

}  // namespace dualpick::eval
