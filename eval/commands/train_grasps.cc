// dualpick train grasps --category C: sampled grasp learning in simulation (RA-L 2018 §III-D).
// For every training instance of the category's shape space and each hand: the category's
// canonical motion (models/grasps/C.yaml) moved to the instance by its field (warpGrasp, as the
// transfer does), K motions sampled around it, executed in the floating hand, the best
// functional one kept (none: the transferred motion stays, and the report says so). The learned
// control poses then replace the instances' own and the shape space is trained anew on them
// (Eq. 11 into canonical space, the regression per variant), written as the category's model.
// --init writes the canonical motion file once from the family's design of one instance per
// variant (the canonical instance where it is of that variant), moved into canonical space.
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/grasp_learning_run.h"
#include "commands/shape_space_from_files.h"
#include "commands/shape_space_training.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/shape/grasp_file.h"
#include "dualpick/sim/grasp_learning.h"
#include "dualpick/sim/sim_options.h"
#include "run/files.h"

namespace dualpick::eval {
namespace {

using Clock = std::chrono::steady_clock;
// The canonical motion file from the model's own canonical grasps (the family's design moved
// into canonical space by training).
shape::CanonicalGrasps initialGrasps(const shape::ShapeSpaceModel& m, const std::vector<objects::ObjectInstance>& instances) {
  shape::CanonicalGrasps g;
  g.category = m.category;
  g.canonical_instance = m.canonical_instance;
  for (const auto& regression : m.grasp_regressions) {
    std::size_t j = instances.size();
    for (std::size_t i = 0; i < instances.size(); ++i)
      if (m.grasp_variants[i] == regression.variant && (j == instances.size() || m.training_instances[i] == m.canonical_instance))
        j = i;
    const objects::ObjectInstance& o = instances[j];
    const shape::AnchoredGrasp& c = m.canonical_grasps[j];
    const shape::ControlPoses hands = shape::handPoses(c);
    shape::CanonicalVariant v;
    v.name = regression.variant;
    v.designed_on = o.name;
    for (const bool right : {false, true}) {
      const objects::HandGrasp& design = right ? o.right : o.left;
      shape::CanonicalHandMotion& h = right ? v.right : v.left;
      h.region = design.region;
      h.T_canonical_pregrasp = right ? hands.right_pregrasp : hands.left_pregrasp;
      h.T_canonical_grasp = right ? hands.right_grasp : hands.left_grasp;
      h.anchor = (right ? c.anchors.right_grasp : c.anchors.left_grasp).translation();
      h.function = designedFunction(o, design, right);
      h.posture = h.function == shape::GraspFunction::kTrigger ? "pistol" : design.posture;
    }
    g.variants.push_back(v);
  }
  return g;
}

}  // namespace

Runner setupTrainGrasps(CLI::App& app) {
  struct Args {
    std::string category, grasps, model, out;
    sim::GraspSamplingOptions sampling;
    int jobs = 2;
    unsigned long long seed = 2018;
    bool resume = false, init = false, retrain = true;
    int instances = 0;
    std::string select = "nearest";
    double mass = 0.0;  // kg, a category from files' instances
  };
  auto a = std::make_shared<Args>();
  const std::string names = categoryNames();
  app.add_option("--category", a->category, names)->required();
  app.add_option("--grasps", a->grasps, "Canonical motion file (default: models/grasps/CATEGORY.yaml)");
  app.add_option("--model", a->model, "Shape-space model read for the fields and written with the learned grasps "
                                       "(default: models/shape_spaces/CATEGORY.json)");
  app.add_option("--out", a->out, "Report folder: report.json, report.md, pictures/, instances/ (default: "
                                  "build/learning/CATEGORY)");
  app.add_option("--samples", a->sampling.samples, "K motions per instance and hand (the transferred one first)")
      ->check(CLI::PositiveNumber);
  app.add_option("--jobs", a->jobs, "Threads")->check(CLI::PositiveNumber);
  app.add_option("--seed", a->seed, "Seed of the sampling (instance i, hand h: seed + 2 i + h)");
  app.add_option("--select", a->select, "Which functional sample is kept: nearest (to the transferred motion) | "
                                        "score (least slip, most trigger travel)")
      ->check(CLI::IsMember({"nearest", "score"}));
  app.add_option("--instances", a->instances, "Learn on the first N training instances only (a look; needs --no-retrain)")
      ->check(CLI::PositiveNumber);
  app.add_flag("!--no-retrain", a->retrain, "Learn and report, but do not train and write the shape space");
  app.add_option("--mass", a->mass, "kg of each instance of a category from files (its meshes carry none)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--resume", a->resume, "Keep the instances already learned in --out (instances/NAME.json)");
  app.add_flag("--init", a->init, "Write the canonical motion file from the family's design of one instance per "
                                  "variant, and stop (refuses to overwrite)");
  return [a]() {
    const Clock::time_point start = Clock::now();
    const objects::Category& category = objects::category(a->category);
    if (a->grasps.empty()) a->grasps = category.graspFile();
    a->model = shapeSpaceFile(a->category, a->model);
    if (a->out.empty()) a->out = "build/learning/" + a->category;
    const shape::ShapeSpaceModel model = shape::loadShapeSpace(a->model);
    std::vector<objects::ObjectInstance> instances;
    shape::ShapeSpaceOptions retrain_options;  // a category from files: as it was trained
    if (category.generated()) {
      if (a->mass > 0.0) throw std::runtime_error("--mass: the family's instances have their own masses");
      objects::GenerateOptions generate;
      generate.train_count = static_cast<int>(model.training_instances.size());
      instances = objects::generateSplit(category, generate, objects::Split::kTrain);
      for (std::size_t i = 0; i < instances.size(); ++i)
        if (instances[i].name != model.training_instances[i])
          throw std::runtime_error("model '" + a->model + "': training instance " + std::to_string(i) + " is '" +
                                   model.training_instances[i] + "', the family generates '" + instances[i].name + "'");
    } else {
      if (a->init) throw std::runtime_error("--init: category '" + a->category + "' is trained from files, whose grasp file is given");
      if (!(a->mass > 0.0)) throw std::runtime_error("--mass: category '" + a->category + "' is trained from files: give its instances' mass");
      const std::string record_path = trainingRecordPath(a->model);
      const FileTrainingRecord record = readTrainingRecord(record_path);
      instances = trainingMeshInstances(record, record_path, model, shape::loadCanonicalGrasps(a->grasps), a->mass);
      retrain_options = record.shape;
    }
    if (a->init) {
      if (std::filesystem::exists(a->grasps))
        throw std::runtime_error("--init: '" + a->grasps + "' exists; remove it to write it anew");
      const shape::CanonicalGrasps g = initialGrasps(model, instances);
      makeDirectories(std::filesystem::path(a->grasps).parent_path().string());
      writeFileAtomically(a->grasps, canonicalGraspsYaml(g, "Canonical grasping motions of the " + a->category +
                                                               " category: palm frames (x palm normal, z fingers) in the\n"
                                                               "canonical instance's frame, written by `dualpick train grasps --init` from the family's design\n"
                                                               "of the instance named per variant. Every instance's grasp is learned from these."));
      spdlog::info("wrote {} ({} variants)", a->grasps, g.variants.size());
      return 0;
    }
    if (a->instances > 0 && a->retrain)
      throw std::runtime_error("--instances " + std::to_string(a->instances) +
                               ": the shape space needs every training instance; add --no-retrain");
    const shape::CanonicalGrasps grasps = shape::loadCanonicalGrasps(a->grasps);
    if (grasps.category != a->category || grasps.canonical_instance != model.canonical_instance)
      throw std::runtime_error("grasp file '" + a->grasps + "': category '" + grasps.category + "', canonical '" +
                               grasps.canonical_instance + "'; the model '" + a->model + "' is " + model.category +
                               " with canonical '" + model.canonical_instance + "'");
    for (const auto& o : instances)
      if (o.name == model.canonical_instance) shape::checkAgainst(grasps, o, "grasp file '" + a->grasps + "'");
    for (const auto& r : model.grasp_regressions) {
      try {
        grasps.variant(r.variant);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error("grasp file '" + a->grasps + "': " + e.what());
      }
    }
    makeDirectories(a->out + "/instances");
    makeDirectories(a->out + "/pictures");
    LearnOptions learn_options;
    learn_options.sampling = a->sampling;
    learn_options.jobs = a->jobs;
    learn_options.seed = a->seed;
    learn_options.select = a->select;
    learn_options.pictures = a->out + "/pictures";

    nlohmann::json rows = nlohmann::json::array();
    std::array<std::array<int, sim::kGraspOutcomeCount>, 2> totals{};
    std::array<int, 2> learned_count{};
    double sim_total = 0.0;
    const std::size_t learn = a->instances > 0 ? std::min<std::size_t>(instances.size(), a->instances) : instances.size();
    for (std::size_t i = 0; i < learn; ++i) {
      objects::ObjectInstance& o = instances[i];
      const std::string record = a->out + "/instances/" + o.name + ".json";
      nlohmann::json row;
      if (a->resume && std::filesystem::exists(record)) {
        std::ifstream in(record);
        try {
          row = nlohmann::json::parse(in);
        } catch (const nlohmann::json::exception& e) {
          throw std::runtime_error("learning record '" + record + "': " + e.what());
        }
        spdlog::info("{}: kept from {}", o.name, record);
      } else {
        const Clock::time_point t0 = Clock::now();
        row = learnInstance(model, i, o, grasps, learn_options);
        row["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
        writeFileAtomically(record, row.dump(1) + "\n");
      }
      applyRecord(row, o, true, record);
      for (const bool right : {false, true}) {
        const nlohmann::json& h = row.at(right ? "right" : "left");
        auto& t = totals[right ? 1 : 0];
        t[0] += h.at("collided").get<int>();
        t[1] += h.at("not_lifted").get<int>();
        t[2] += h.at("slipped").get<int>();
        t[4] += h.at("functional").get<int>();
        t[3] += h.at("held").get<int>() - h.at("functional").get<int>();
        learned_count[right ? 1 : 0] += h.at("learned").get<bool>() ? 1 : 0;
        sim_total += h.at("sim_s").get<double>();
      }
      rows.push_back(row);
    }
    const double learning_s = std::chrono::duration<double>(Clock::now() - start).count();

    if (a->retrain) {
      shape::ShapeSpaceOptions options = retrain_options;
      options.canonical_choice = shape::canonicalChoiceFromString(category.shape_space_canonical);
      std::string variant;  // a category from files: its one variant, its grasp file's canonical
      if (!category.generated()) {
        options.canonical = model.canonical_instance;
        variant = grasps.variants.front().name;
      }
      const TrainedShapeSpace trained = trainShapeSpaceOn(category, instances, options, variant);
      if (trained.result.model.canonical_instance != model.canonical_instance)
        throw std::runtime_error("train grasps: retraining chose canonical '" + trained.result.model.canonical_instance +
                                 "', not the grasp file's '" + model.canonical_instance + "'");
      shape::saveShapeSpace(trained.result.model, a->model);
    }
    const double total_s = std::chrono::duration<double>(Clock::now() - start).count();

    nlohmann::json summary = nlohmann::json::object();
    std::string md = "# Grasps learned in the floating hand: " + a->category + "\n\n" +
                     "`dualpick train grasps --category " + a->category + " --samples " +
                     std::to_string(a->sampling.samples) + " --seed " + std::to_string(a->seed) + "`\n\n" +
                     "| instance | variant | left: held / functional of sampled | left learned | right: held / "
                     "functional of sampled | right learned |\n| --- | --- | --- | --- | --- | --- |\n";
    for (const auto& row : rows) {
      md += "| " + row.at("instance").get<std::string>() + " | " + row.at("variant").get<std::string>();
      for (const char* hand : {"left", "right"}) {
        const auto& h = row.at(hand);
        md += " | " + std::to_string(h.at("held").get<int>()) + " / " + std::to_string(h.at("functional").get<int>()) +
              " of " + std::to_string(h.at("sampled").get<int>()) + " | " +
              (h.at("learned").get<bool>() ? "sample " + std::to_string(h.at("best_sample").get<int>())
                                           : "none functional (transferred kept)");
      }
      md += " |\n";
    }
    md += "\n";
    for (const int hand : {0, 1}) {
      const auto& t = totals[static_cast<std::size_t>(hand)];
      const int sampled = t[0] + t[1] + t[2] + t[3] + t[4];
      const std::string name = hand ? "right" : "left";
      summary[name] = {{"motions", sampled},
                       {"collided_rate", sampled ? double(t[0]) / sampled : 0.0},
                       {"held_rate", sampled ? double(t[3] + t[4]) / sampled : 0.0},
                       {"functional_rate", sampled ? double(t[4]) / sampled : 0.0},
                       {"instances", rows.size()},
                       {"instances_learned", learned_count[static_cast<std::size_t>(hand)]}};
      md += "- " + name + " hand: " + std::to_string(learned_count[static_cast<std::size_t>(hand)]) + "/" +
            std::to_string(rows.size()) + " instances learned a functional grasp; of " + std::to_string(sampled) +
            " motions " + fmt::format("{:.1f} % collided, {:.1f} % held, {:.1f} % functional", 100.0 * t[0] / std::max(sampled, 1),
                                      100.0 * (t[3] + t[4]) / std::max(sampled, 1), 100.0 * t[4] / std::max(sampled, 1)) +
            "\n";
    }
    md += fmt::format("- {:.0f} s learning ({:.0f} s simulated), {:.0f} s in all with the shape space, on {} threads\n\n",
                      learning_s, sim_total, total_s, a->jobs);
    for (const auto& row : rows)
      for (const char* hand : {"left", "right"})
        md += "![" + row.at("instance").get<std::string>() + " " + hand + "](pictures/" +
              row.at("instance").get<std::string>() + "_" + hand + ".png)\n";
    writeFileAtomically(a->out + "/report.md", md);
    writeResult(a->out + "/report.json", {{"category", a->category},
                                          {"grasps", a->grasps},
                                          {"model", a->retrain ? a->model : ""},
                                          {"samples", a->sampling.samples},
                                          {"max_translation", a->sampling.max_translation},
                                          {"max_rotation", a->sampling.max_rotation},
                                          {"seed", a->seed},
                                          {"select", a->select},
                                          {"summary", summary},
                                          {"instances", rows},
                                          {"time_s", {{"learning", learning_s}, {"total", total_s}, {"simulated", sim_total}}},
                                          {"jobs", a->jobs}});
    spdlog::info("learned: left {}/{}, right {}/{} instances; {:.0f} s; wrote {}{}/report.md", learned_count[0],
                 rows.size(), learned_count[1], rows.size(), total_s, a->retrain ? a->model + " and " : "", a->out);
    return 0;
  };
}

}  // namespace dualpick::eval
