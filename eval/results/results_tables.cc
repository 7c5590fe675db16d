#include "results/results_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "run/provenance.h"

namespace dualpick::eval {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A result file and the fields the tables read from it; a missing field is an error that names
// the file and the field's path.
class ResultFile {
 public:
  ResultFile(const std::string& results_dir, const std::string& relative) : name_("results/" + relative) {
    const fs::path path = fs::path(results_dir) / relative;
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(name_ + ": cannot read '" + path.string() + "'");
    try {
      in >> json_;
    } catch (const json::exception& e) {
      throw std::invalid_argument(name_ + ": not JSON (" + e.what() + ")");
    }
    provenance_ = provenanceFromJson(at({"provenance"}), name_);
  }

  const json& at(std::initializer_list<const char*> keys) const { return at(json_, keys); }
  // A field of `node` (a part of this file), named from the file's root in errors.
  const json& at(const json& node, std::initializer_list<const char*> keys) const {
    const json* j = &node;
    for (const char* k : keys) {
      if (!j->is_object() || !j->contains(k))
        throw std::invalid_argument(name_ + ": field '" + dotted(keys, k) + "' is missing");
      j = &(*j)[k];
    }
    return *j;
  }
  // A number; null (a rate with nothing to divide by) reads as NaN.
  double number(std::initializer_list<const char*> keys) const { return number(json_, keys); }
  double number(const json& node, std::initializer_list<const char*> keys) const {
    const json& j = at(node, keys);
    if (j.is_null()) return kNaN;
    if (!j.is_number()) throw std::invalid_argument(name_ + ": field '" + dotted(keys) + "' is not a number");
    return j.get<double>();
  }
  const std::string& name() const { return name_; }
  const Provenance& provenance() const { return provenance_; }
  // "- `results/x.json`: `dualpick ...` (commit abc, 2026-12-24)"
  std::string sourceLine() const {
    return "- `" + name_ + "`: `" + provenance_.command + "` (commit " + provenance_.commit + ", " +
           provenance_.date.substr(0, 10) + ")\n";
  }

 private:
  // "a.b.c": the keys up to and including `last` (all of them when null).
  static std::string dotted(std::initializer_list<const char*> keys, const char* last = nullptr) {
    std::string where;
    for (const char* k : keys) {
      where += (where.empty() ? "" : ".") + std::string(k);
      if (k == last) break;
    }
    return where;
  }

  std::string name_;
  json json_;
  Provenance provenance_;
};

std::string format(const char* fmt, double v) {
  if (!std::isfinite(v)) return "—";
  char text[64];
  std::snprintf(text, sizeof text, fmt, v);
  return text;
}
std::string percent(double rate) { return format("%.0f %%", 100.0 * rate); }
std::string ofN(double rate, double n) {  // "23/24 (96 %)"
  if (!std::isfinite(rate) || !std::isfinite(n)) return "—";
  return format("%.0f", rate * n) + "/" + format("%.0f", n) + " (" + percent(rate) + ")";
}
std::string mm(double m) { return format("%.1f mm", 1e3 * m); }
std::string rad(double r) { return format("%.3f rad", r); }
std::string ms(double s) { return format(s < 0.01 ? "%.2f ms" : "%.0f ms", 1e3 * s); }
std::string us(double s) { return format("%.1f us", 1e6 * s); }
std::string seconds(double s) {
  if (std::isfinite(s) && s < 0.1) return ms(s);
  return format(s < 10 ? "%.2f s" : "%.1f s", s);
}
std::string times(double ratio) { return format(ratio < 100 ? "%.1fx" : "%.0fx", ratio); }

// The files a table read, listed under it in the order it read them (a deque: the references
// add() returns stay valid).
class Sources {
 public:
  const ResultFile& add(ResultFile f) {
    files_.push_back(std::move(f));
    return files_.back();
  }
  std::string markdown() const {
    std::string s = "\n";
    for (const auto& f : files_) s += f.sourceLine();
    return s;
  }

 private:
  std::deque<ResultFile> files_;
};

std::vector<std::string> subdirectoriesWith(const std::string& results_dir, const std::string& dir,
                                            const std::string& file) {
  std::vector<std::string> names;
  const fs::path root = fs::path(results_dir) / dir;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw std::invalid_argument("results/" + dir + ": no such directory in '" + results_dir + "'");
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory() && fs::exists(e.path() / file)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) throw std::invalid_argument("results/" + dir + ": no subdirectory holds a " + file);
  return names;
}

// ---- picks: every scenario batch under results/picks/<scenario>/summary.json ----
std::string picksTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  md << "| scenario | trials succeeded | functional | first attempt | real time (median trial) | perception to "
        "trajectory (median) |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& name : subdirectoriesWith(results_dir, "picks", "summary.json")) {
    const ResultFile& s = sources.add(ResultFile(results_dir, "picks/" + name + "/summary.json"));
    const double n = s.number({"trials"});
    md << "| `" << name << "` | " << ofN(s.number({"success_rate"}), n)
       << " | " << ofN(s.number({"functional_success_rate"}), n) << " | "
       << percent(s.number({"first_attempt_success_rate"})) << " | "
       << times(s.number({"speed", "realtime_factor_median"})) << " | "
       << seconds(s.number({"speed", "pipeline_s_median"})) << " |\n";
  }
  return md.str() + sources.markdown();
}

const json* plannerRow(const ResultFile& f, const std::string& planner, bool closure) {
  for (const auto& r : f.at({"results"}))
    if (r.at("planner") == planner && r.at("closure") == closure) return &r;
  return nullptr;
}
std::string plannerCell(const ResultFile& f, const json* r) {
  if (!r) return "—";
  const double runs = f.number(*r, {"runs"});
  return format("%.0f", f.number(*r, {"valid"})) + "/" + format("%.0f", runs) + ", " +
         seconds(f.number(*r, {"runtime_s", "median"}));
}

// The best of the other planners in a protocol's case: valid first, then fast.
const json* bestPeer(const ResultFile& f, bool closure) {
  const json* best = nullptr;
  for (const auto& r : f.at({"results"})) {
    if (r.at("planner") == "stomp_new" || r.at("closure") != closure) continue;
    auto key = [&](const json& x) {
      return std::make_pair(-f.number(x, {"valid"}), f.number(x, {"runtime_s", "median"}));
    };
    if (!best || key(r) < key(*best)) best = &r;
  }
  return best;
}

struct TrajoptCase {
  const char* file;
  bool closure;
  const char* label;
  const char* paper_key;  // seed_papers.json: stomp_new.<key>, or nullptr
};
constexpr TrajoptCase kTrajoptCases[] = {
    {"trajopt/table1.json", false, "both hands lifted 0.30 m (Table I)", "table1_no_closure"},
    {"trajopt/table1.json", true, "the same with the closure constraint", "table1_closure"},
    {"trajopt/reach.json", false, "reach from below the table to above it", nullptr},
    {"trajopt/bar.json", true, "bar lift: closure and palms kept down", nullptr},
};

// ---- benchmarks: one headline row per benchmark, ours against the baseline of the same run ----
std::string benchmarksTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  const ResultFile& paper = sources.add(ResultFile(results_dir, "reference/seed_papers.json"));
  md << "| benchmark | dualpick | baseline, same run | speed-up over the baseline | reference (seed papers) |\n"
     << "| --- | --- | --- | --- | --- |\n";

  const ResultFile& sim = sources.add(ResultFile(results_dir, "foundation/bench_sim.json"));
  md << "| physics, robot at the table (`bench sim`) | " << times(sim.number({"realtime_factor"}))
     << " real time | the 2018 URDF auto-converted: "
     << (sim.at({}).contains("baseline") ? times(sim.number({"baseline", "realtime_factor"})) : "—") << " | "
     << (sim.at({}).contains("speedup_vs_baseline") ? times(sim.number({"speedup_vs_baseline"})) : "—")
     << " | |\n";
  md << "| Kinect v2 frame, colour and depth (`bench sim`) | " << format("%.0f ms", sim.number({"kinect_frame_ms"}))
     << " | | | |\n";

  const ResultFile& ik = sources.add(ResultFile(results_dir, "foundation/bench_ik.json"));
  for (const char* arm : {"left", "right"}) {
    const json& a = ik.at({"arms", arm});
    md << "| IK, random reachable poses, " << arm << " arm (`bench ik`) | "
       << percent(ik.number(a, {"ours", "success_rate"})) << ", " << ms(1e-3 * ik.number(a, {"ours", "mean_ms"}))
       << " | KDL NR_JL: " << percent(ik.number(a, {"kdl", "success_rate"})) << ", "
       << ms(1e-3 * ik.number(a, {"kdl", "mean_ms"})) << " | " << times(1.0 / ik.number(a, {"mean_time_ratio_ours_over_kdl"}))
       << " | KDL: "
       << percent(paper.number({"kdl_ik", "success_rate"})) << ", " << ms(paper.number({"kdl_ik", "mean_s"}))
       << " |\n";
  }

  const ResultFile& col = sources.add(ResultFile(results_dir, "collision/bench_collision.json"));
  md << "| distance query, robot against table and object (`bench collision`) | "
     << us(col.number({"ours_s_per_query"})) << " | FCL broad phase: " << us(col.number({"fcl_s_per_query"}))
     << " | " << format("%.2fx", col.number({"ratio_fcl_over_ours"})) << " | |\n";

  std::map<std::string, const ResultFile*> trajopt;
  for (const auto& c : kTrajoptCases)
    if (!trajopt.count(c.file)) trajopt[c.file] = &sources.add(ResultFile(results_dir, c.file));
  for (const auto& c : kTrajoptCases) {
    const ResultFile& f = *trajopt[c.file];
    const json* ours = plannerRow(f, "stomp_new", c.closure);
    const json* peer = bestPeer(f, c.closure);
    std::string paper_cell;
    if (c.paper_key)
      paper_cell = "STOMP-New " + percent(paper.number({"stomp_new", c.paper_key, "success_rate"})) + ", " +
                   seconds(paper.number({"stomp_new", c.paper_key, "mean_s"})) + " (mean)";
    md << "| " << c.label << " (`bench trajopt`) | " << plannerCell(f, ours) << " | "
       << (peer ? peer->at("planner").get<std::string>() + ": " + plannerCell(f, peer) : "—") << " | "
       << (peer ? times(f.number(*peer, {"median_ratio_to_stomp_new"})) : "—") << " | " << paper_cell << " |\n";
  }

  for (const char* category : {"watering_can", "drill"}) {
    const ResultFile& g = sources.add(ResultFile(results_dir, std::string("grasp_transfer/") + category + ".json"));
    md << "| " << category << " grasp transfer, partial views within 1 cm / 0.1 rad, cross-validation (`bench "
       << "grasp-transfer`) | " << percent(g.number({"summary", "partial", "within_1cm_0.1rad"})) << ", median "
       << mm(g.number({"summary", "partial", "control_pose_error_m", "median"})) << ", "
       << seconds(g.number({"summary", "partial", "time_s", "median"})) << " | plain CPD: "
       << percent(g.number({"summary", "baseline_cpd_partial", "within_1cm_0.1rad"})) << ", median "
       << mm(g.number({"summary", "baseline_cpd_partial", "control_pose_error_m", "median"})) << ", "
       << seconds(g.number({"summary", "baseline_cpd_partial", "time_s", "median"})) << " | "
       << times(g.number({"summary", "baseline_cpd_partial", "time_s", "median"}) /
                g.number({"summary", "partial", "time_s", "median"}))
       << " | RA-L inference " << seconds(paper.number({"ral", "inference_s"})) << " |\n";
  }

  const ResultFile& p = sources.add(ResultFile(results_dir, "perception/bench_perception.json"));
  md << "| perception on held-out scenes (`bench perception`) | detected " << percent(p.number({"detection_rate"}))
     << ", IoU cans " << format("%.3f", p.number({"iou", "watering_can"})) << " / drills "
     << format("%.3f", p.number({"iou", "drill"})) << ", yaw flipped " << percent(p.number({"yaw_flip_rate"}))
     << " | principal axes: yaw flipped " << percent(p.number({"principal_axes_baseline", "yaw_flip_rate"}))
     << " | | |\n";
  // The same where the table scenarios put their objects (bench perception --scenario).
  for (const auto& [scenario, category] : {std::pair{"watering_can_table", "watering_can"}, std::pair{"drill_table", "drill"}}) {
    const ResultFile& r = sources.add(ResultFile(results_dir, std::string("perception/") + scenario + ".json"));
    md << "| perception over `" << scenario << "`'s placement region (`bench perception --scenario`) | detected "
       << percent(r.number({"detection_rate"})) << ", IoU " << format("%.3f", r.number({"iou", category}))
       << ", yaw flipped " << percent(r.number({"yaw_flip_rate"})) << " | principal axes: yaw flipped "
       << percent(r.number({"principal_axes_baseline", "yaw_flip_rate"})) << " | | |\n";
  }
  md << "| segmentation, one 512x424 frame, one thread (`bench perception`) | "
     << ms(1e-3 * p.number({"times_ms", "segmentation"})) << " | | | "
     << seconds(paper.number({"pipeline_s", "segmentation"})) << " (their machine) |\n";
  return md.str() + sources.markdown();
}

// ---- trajopt: every planner on every protocol ----
std::string trajoptTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  md << "| protocol | planner | valid | runtime median (p95) | ratio to STOMP-New | closure deviation, worst |\n"
     << "| --- | --- | --- | --- | --- | --- |\n";
  for (const char* protocol : {"table1", "reach", "bar"}) {
    const ResultFile& f = sources.add(ResultFile(results_dir, std::string("trajopt/") + protocol + ".json"));
    for (const auto& r : f.at({"results"})) {
      const bool closure = r.at("closure").get<bool>();
      md << "| " << protocol << (closure ? ", closure" : "") << " | " << r.at("planner").get<std::string>() << " | "
         << format("%.0f", f.number(r, {"valid"})) << "/" << format("%.0f", f.number(r, {"runs"})) << " | "
         << seconds(f.number(r, {"runtime_s", "median"})) << " (" << seconds(f.number(r, {"runtime_s", "p95"}))
         << ") | " << times(f.number(r, {"median_ratio_to_stomp_new"})) << " | "
         << (closure && f.number(r, {"valid"}) > 0 ? mm(f.number(r, {"max_closure_translation_m"})) + ", " +
                                                          rad(f.number(r, {"max_closure_rotation_rad"}))
                                                    : "")
         << " |\n";
    }
  }
  return md.str() + sources.markdown();
}

// ---- grasp_transfer: both categories, cross-validation and test split ----
std::string graspTransferTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  md << "| category | cases | n | control poses, median (p90) | rotation, median | within 1 cm / 0.1 rad | "
        "variant right | chamfer, median | time, median |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  const std::pair<const char*, const char*> sets[] = {
      {"partial", "cross-validation, partial view"},       {"full", "cross-validation, full cloud"},
      {"baseline_cpd_partial", "plain CPD, partial view"}, {"test_partial", "test split, partial view"},
      {"test_full", "test split, full cloud"},             {"test_baseline_cpd_partial", "test split, plain CPD"}};
  for (const char* category : {"watering_can", "drill"}) {
    const ResultFile& g = sources.add(ResultFile(results_dir, std::string("grasp_transfer/") + category + ".json"));
    const json& summary = g.at({"summary"});
    for (const auto& [key, label] : sets) {
      if (!summary.contains(key)) continue;
      const json& s = summary[key];
      md << "| " << category << " | " << label << " | " << format("%.0f", g.number(s, {"n"})) << " | "
         << mm(g.number(s, {"control_pose_error_m", "median"})) << " ("
         << mm(g.number(s, {"control_pose_error_m", "p90"})) << ") | "
         << rad(g.number(s, {"control_pose_error_rad", "median"})) << " | "
         << percent(g.number(s, {"within_1cm_0.1rad"})) << " | " << percent(g.number(s, {"grasp_variant_correct"}))
         << " | " << mm(g.number(s, {"chamfer_m", "median"})) << " | " << seconds(g.number(s, {"time_s", "median"}))
         << " |\n";
    }
  }
  return md.str() + sources.markdown();
}

// ---- perception: per category and per real mesh ----
std::string perceptionTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  const ResultFile& p = sources.add(ResultFile(results_dir, "perception/bench_perception.json"));
  md << "| scenes | frames | detected | IoU | origin error, median (p90) | yaw error, median | yaw flipped | "
        "principal axes: yaw flipped | true labels: origin, yaw |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  auto row = [&](const json& r) {
    std::string iou;
    for (const auto& [category, value] : p.at(r, {"iou"}).items())
      iou += (iou.empty() ? "" : ", ") + format("%.3f", value.is_number() ? value.get<double>() : kNaN);
    md << "| " << p.at(r, {"name"}).get<std::string>() << " | " << format("%.0f", p.number(r, {"frames"})) << " | "
       << percent(p.number(r, {"detection_rate"})) << " | " << iou << " | "
       << mm(p.number(r, {"pose_error_m", "median"})) << " (" << mm(p.number(r, {"pose_error_m", "p90"})) << ") | "
       << rad(p.number(r, {"yaw_error_rad", "median"})) << " | " << percent(p.number(r, {"yaw_flip_rate"})) << " | "
       << percent(p.number(r, {"principal_axes_baseline", "yaw_flip_rate"})) << " | "
       << mm(p.number(r, {"oracle_labels", "pose_error_m", "median"})) << ", "
       << rad(p.number(r, {"oracle_labels", "yaw_error_rad", "median"})) << " |\n";
  };
  row(p.at({}));
  for (const auto& r : p.at({"by_category"})) row(r);
  for (const auto& r : p.at({"real_meshes"})) row(r);
  md << "\nTimes per frame, median, " << format("%.0f", p.number({"threads"}))
     << " libtorch thread: segmentation " << ms(1e-3 * p.number({"times_ms", "segmentation"})) << " (the seed's "
     << ms(1e-3 * p.number({"seed_segmentation_ms"})) << "), cloud " << ms(1e-3 * p.number({"times_ms", "cloud"}))
     << ", pose " << ms(1e-3 * p.number({"times_ms", "pose"})) << ".\n";
  return md.str() + sources.markdown();
}

// ---- grasp learning: RA-L's Table I and the floating hand's sampling ----
std::string graspLearningTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  md << "| category | method | grasped, full | functional, full | grasped, partial | functional, partial |\n"
     << "| --- | --- | --- | --- | --- | --- |\n";
  for (const char* category : {"spray_bottle", "drill"}) {
    const ResultFile& f =
        sources.add(ResultFile(results_dir, std::string("grasp_learning/ral_table1_") + category + ".json"));
    for (const char* method : {"learned", "baseline"}) {
      md << "| " << category << " | " << method;
      for (const char* view : {"full", "partial"}) {
        const double n = f.number({method, view, "n"});
        md << " | " << ofN(f.number({method, view, "grasp_rate"}), n) << " | "
           << ofN(f.number({method, view, "functional_rate"}), n);
      }
      md << " |\n";
    }
    const double n = f.number({"ral", "n"});
    md << "| " << category << " | RA-L 2018";
    for (const char* view : {"full", "partial"})
      md << " | " << ofN(f.number({"ral", view, "grasped"}) / n, n) << " | "
         << ofN(f.number({"ral", view, "functional"}) / n, n);
    md << " |\n";
  }
  md << "\nMotions sampled about the families' own grasps (`bench grasp-sampling`; a hand on a part without a "
        "functional region, as the bottles' body, is held at best):\n\n"
     << "| category | hand | motions | collided | held | functional | instances with a functional motion |\n"
     << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const char* category : {"watering_can", "drill", "spray_bottle"}) {
    const ResultFile& f = sources.add(ResultFile(results_dir, std::string("grasp_learning/sampling_") + category + ".json"));
    for (const char* hand : {"left", "right"}) {
      const json& h = f.at({"summary", hand});
      md << "| " << category << " | " << hand << " | " << format("%.0f", f.number(h, {"motions"})) << " | "
         << percent(f.number(h, {"collided_rate"})) << " | " << percent(f.number(h, {"held_rate"})) << " | "
         << percent(f.number(h, {"functional_rate"})) << " | " << format("%.0f", f.number(h, {"instances_functional"}))
         << "/" << format("%.0f", f.number(h, {"instances"})) << " |\n";
    }
  }
  return md.str() + sources.markdown();
}

// ---- user_category: a category trained from files, picked (scripts/user_category.sh) ----
std::string userCategoryTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  const ResultFile& f = sources.add(ResultFile(results_dir, "user_category/summary.json"));
  md << "| case | first attempt | per test mesh |\n| --- | --- | --- |\n";
  const std::pair<const char*, const char*> cases[] = {
      {"user_can_transferred", "`user_can` from 12 meshes, the canonical motion moved by each field"},
      {"user_can_learned", "`user_can`, its grasps learned in the floating hand (`train grasps`)"},
      {"watering_can", "the built-in family on the same meshes"}};
  for (const auto& [key, label] : cases) {
    const double cells = f.number({key, "cells"});
    std::string per_mesh;
    for (const auto& [name, m] : f.at({key, "per_instance"}).items())
      per_mesh += (per_mesh.empty() ? "" : ", ") + format("%.0f", f.number(m, {"first_attempt_successes"})) + "/" +
                  format("%.0f", f.number(m, {"cells"}));
    md << "| " << label << " | " << ofN(f.number({key, "first_attempt_successes"}) / cells, cells) << " | " << per_mesh
       << " |\n";
  }
  md << "\nTraining " << format("%.0f s", f.number({"train_shape_space_s"})) << ", learning the grasps "
     << format("%.0f s", f.number({"train_grasps_s"})) << " (" << format("%.0f", f.number({"jobs"})) << " jobs).\n";
  return md.str() + sources.markdown();
}

// ---- reach: where on the table the arms reach the true grasps (bench reach) ----
std::string reachTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  md << "| category | world (scenario) | placements x instances | reached | without bar or torso turns | "
        "reached per object yaw (rad: count, of n / yaws each) |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const char* category : {"watering_can", "drill"}) {
    const ResultFile& f = sources.add(ResultFile(results_dir, std::string("reach/") + category + ".json"));
    const double n = f.number({"n"});
    std::map<double, std::pair<double, double>> by_yaw;  // yaw -> (reached, tried)
    const json& cells = f.at({"cells"});
    if (!cells.is_array()) throw std::invalid_argument(std::string("results/reach/") + category + ".json: field 'cells' is not a list");
    for (const json& c : cells) {
      auto& [reached, tried] = by_yaw[f.number(c, {"yaw"})];
      reached += f.number(c, {"ik_reachable"});
      tried += f.number(c, {"instances"});
    }
    std::string yaws;
    for (const auto& [yaw, counts] : by_yaw)
      if (counts.first > 0) yaws += (yaws.empty() ? "" : ", ") + format("%+.2f: ", yaw) + format("%.0f", counts.first);
    const std::string scenario = f.at({"scenario"}).is_string() ? f.at({"scenario"}).get<std::string>() : "";
    md << "| " << category << " | " << (scenario.empty() ? "defaults" : "`" + fs::path(scenario).filename().string() + "`")
       << " | " << format("%.0f", n / std::max<double>(1.0, static_cast<double>(f.at({"instances"}).size()))) << " x "
       << f.at({"instances"}).size() << " | " << ofN(f.number({"ik_reachable"}) / n, n) << " | "
       << ofN(f.number({"ik_reachable_without_turns"}) / n, n) << " | " << (yaws.empty() ? "none" : yaws) << " |\n";
  }
  return md.str() + sources.markdown();
}

// ---- foundation: simulation, IK and collision benchmarks ----
std::string foundationTable(const std::string& results_dir) {
  std::ostringstream md;
  Sources sources;
  const ResultFile& sim = sources.add(ResultFile(results_dir, "foundation/bench_sim.json"));
  md << "| benchmark | measure | dualpick | baseline, same run |\n| --- | --- | --- | --- |\n";
  const bool has_baseline = sim.at({}).contains("baseline");
  md << "| `bench sim` | physics steps/s (dt " << format("%.3f s", sim.number({"timestep"})) << ") | "
     << format("%.0f", sim.number({"steps_per_second"})) << " | "
     << (has_baseline ? format("%.0f", sim.number({"baseline", "steps_per_second"})) + " (the 2018 URDF auto-converted)"
                      : "—")
     << " |\n";
  md << "| `bench sim` | real-time factor | " << times(sim.number({"realtime_factor"})) << " | "
     << (has_baseline ? times(sim.number({"baseline", "realtime_factor"})) : "—") << " |\n";
  md << "| `bench sim` | Kinect v2 frame | " << format("%.0f ms", sim.number({"kinect_frame_ms"})) << " | |\n";
  const ResultFile& ik = sources.add(ResultFile(results_dir, "foundation/bench_ik.json"));
  for (const char* arm : {"left", "right"}) {
    const json& a = ik.at({"arms", arm});
    for (const auto& [key, label] : {std::pair{"ours", "with restarts"}, std::pair{"ours_no_restart", "no restart"}})
      md << "| `bench ik` | " << arm << " arm, " << label << ": success, mean time | "
         << percent(ik.number(a, {key, "success_rate"})) << ", " << ms(1e-3 * ik.number(a, {key, "mean_ms"}))
         << " | KDL NR_JL: " << percent(ik.number(a, {"kdl", "success_rate"})) << ", "
         << ms(1e-3 * ik.number(a, {"kdl", "mean_ms"})) << " |\n";
  }
  const ResultFile& demo = sources.add(ResultFile(results_dir, "foundation/demo_summary.json"));
  double worst = 0.0, rms = 0.0, final_error = 0.0;
  int moves = 0, reached = 0;
  for (const auto& m : demo.at({"motions"})) {
    ++moves;
    reached += m.at("ok").get<bool>();
    worst = std::max(worst, demo.number(m, {"max_tracking_error_rad"}));
    rms = std::max(rms, demo.number(m, {"rms_tracking_error_rad"}));
    final_error = std::max(final_error, demo.number(m, {"final_error_rad"}));
  }
  md << "| `demo` | dual-arm motions reached; tracking error, worst max / rms / final | " << reached << "/" << moves
     << "; " << rad(worst) << " / " << rad(rms) << " / " << format("%.1e rad", final_error) << " | |\n";
  const ResultFile& col = sources.add(ResultFile(results_dir, "collision/bench_collision.json"));
  md << "| `bench collision` | robot against obstacles, per query | " << us(col.number({"ours_s_per_query"}))
     << " | FCL DynamicAABBTree: " << us(col.number({"fcl_s_per_query"})) << " |\n";
  md << "| `bench collision` | with the self pairs, per query | " << us(col.number({"with_self_pairs_s_per_query"}))
     << " | |\n";
  md << "| `bench collision` | distances agreeing within 0.1 mm | " << format("%.0f", col.number({"agree"})) << "/"
     << format("%.0f", col.number({"compared"})) << " | |\n";
  return md.str() + sources.markdown();
}

// ---- reproduce: how long scripts/reproduce.sh took, step by step ----
std::string minutes(double s) { return format("%.0f min", s / 60.0); }

std::string reproduceTimeLine(const std::string& results_dir) {
  const ResultFile f(results_dir, "reproduce.json");
  const Provenance& p = f.provenance();
  double watering_can = kNaN;
  for (const auto& step : f.at({"steps"}))
    if (step.at("name") == "run_watering_can_sim") watering_can = f.number(step, {"seconds"});
  return "The last run of `" + p.command + "` (commit " + p.commit + ", " + p.date.substr(0, 10) + ") took " +
         minutes(f.number({"total_s"})) + " with " + format("%.0f", f.number({"jobs"})) +
         " jobs on " + f.at({"machine"}).get<std::string>() + "; its main-job step, `watering_can_sim`, took " +
         format("%.0f s", watering_can) + ". `docs/results.md` lists every step's time (`results/reproduce.json`).\n";
}

std::string reproduceTable(const std::string& results_dir) {
  const ResultFile f(results_dir, "reproduce.json");
  std::ostringstream md;
  md << "| step | time |\n| --- | --- |\n";
  for (const auto& step : f.at({"steps"}))
    md << "| " << step.at("name").get<std::string>() << " | " << format("%.0f s", f.number(step, {"seconds"})) << " |\n";
  md << "| **all steps** | **" << minutes(f.number({"total_s"})) << "** |\n\nOn " << f.at({"machine"}).get<std::string>()
     << ", " << format("%.0f", f.number({"jobs"})) << " jobs.\n\n" << f.sourceLine();
  return md.str();
}

const std::string kOpen = "<!-- results:";
const std::string kClose = "<!-- /results:";
const std::string kEnd = " -->";

const ResultsTable& tableNamed(const std::string& name, const std::string& where) {
  for (const auto& t : resultsTables())
    if (name == t.name) return t;
  std::string names;
  for (const auto& t : resultsTables()) names += std::string(names.empty() ? "" : ", ") + t.name;
  throw std::invalid_argument(where + ": unknown results table '" + name + "' (tables: " + names + ")");
}

// A marker line's table name, or "" when the line is not that marker.
std::string markerName(const std::string& line, const std::string& marker) {
  if (line.rfind(marker, 0) != 0 || line.size() < marker.size() + kEnd.size() ||
      line.compare(line.size() - kEnd.size(), kEnd.size(), kEnd) != 0)
    return "";
  return line.substr(marker.size(), line.size() - marker.size() - kEnd.size());
}

struct Block {
  std::string name;
  std::size_t begin_line, end_line;  // the marker lines
};

std::vector<Block> parseBlocks(const std::vector<std::string>& lines, const std::string& file) {
  std::vector<Block> blocks;
  bool open = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string where = file + ":" + std::to_string(i + 1);
    if (const std::string name = markerName(lines[i], kOpen); !name.empty()) {
      if (open) throw std::invalid_argument(where + ": results block '" + name + "' opened inside '" + blocks.back().name + "'");
      tableNamed(name, where);
      blocks.push_back({name, i, 0});
      open = true;
    } else if (const std::string closing = markerName(lines[i], kClose); !closing.empty()) {
      if (!open || closing != blocks.back().name)
        throw std::invalid_argument(where + ": '" + lines[i] + "' closes no open results block");
      blocks.back().end_line = i;
      open = false;
    }
  }
  if (open)
    throw std::invalid_argument(file + ":" + std::to_string(blocks.back().begin_line + 1) + ": results block '" +
                                blocks.back().name + "' is never closed");
  return blocks;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

const std::vector<ResultsTable>& resultsTables() {
  static const std::vector<ResultsTable> list = {
      {"picks", "every pick and planning scenario's batch (results/picks/*/summary.json)", &picksTable},
      {"benchmarks", "one headline row per benchmark against its same-run baseline and the seed papers",
       &benchmarksTable},
      {"trajopt", "every planner on the table1, reach and bar protocols (results/trajopt/)", &trajoptTable},
      {"grasp_transfer", "grasp transfer per category, cross-validation and test split (results/grasp_transfer/)",
       &graspTransferTable},
      {"perception", "detection, IoU, pose and times on held-out and real-mesh scenes (results/perception/)",
       &perceptionTable},
      {"grasp_learning", "RA-L's Table I and the floating hand's sampled grasps per category (results/grasp_learning/)",
       &graspLearningTable},
      {"reach", "where on the table the arms reach the true grasps, per category and yaw (results/reach/)",
       &reachTable},
      {"user_category", "a category trained from the cans' meshes, picked on held-out meshes (results/user_category/)",
       &userCategoryTable},
      {"foundation", "simulation, IK, collision and demo (results/foundation/, results/collision/)",
       &foundationTable},
      {"reproduce_time", "one line: how long the last scripts/reproduce.sh took (results/reproduce.json)",
       &reproduceTimeLine},
      {"reproduce", "every step of the last scripts/reproduce.sh and its time (results/reproduce.json)",
       &reproduceTable},
  };
  return list;
}

std::vector<std::string> resultsBlocks(const std::string& text, const std::string& file) {
  std::vector<std::string> names;
  for (const auto& b : parseBlocks(splitLines(text), file)) names.push_back(b.name);
  return names;
}

std::string fillResultsBlocks(const std::string& text, const std::string& file, const std::string& results_dir) {
  const std::vector<std::string> lines = splitLines(text);
  const std::vector<Block> blocks = parseBlocks(lines, file);
  std::string out;
  std::size_t next = 0;
  for (const auto& b : blocks) {
    for (; next <= b.begin_line; ++next) out += lines[next] + "\n";
    out += tableNamed(b.name, file).make(results_dir);
    next = b.end_line;
  }
  for (; next < lines.size(); ++next) out += lines[next] + "\n";
  return out;
}

}  // namespace dualpick::eval
