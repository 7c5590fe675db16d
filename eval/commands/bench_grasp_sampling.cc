// dualpick bench grasp-sampling --category C: RA-L §III-D's sampling step on the floating hand.
// For each instance of a split and each hand, K motions around the family's own grasp of that
// hand (the oracle: the first motion is the grasp itself, the others perturbed as RA-L samples)
// are executed in sim::FloatingHand and counted by outcome (collided, not lifted, slipped, held,
// functional). It measures how the designed grasps and their neighbourhood hold physically:
// what the sampled grasp learning has to start from.
#include <spdlog/spdlog.h>

#include <chrono>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/grasp_learning_run.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/sim/grasp_learning.h"
#include "dualpick/sim/image_io.h"

namespace dualpick::eval {
Runner setupBenchGraspSampling(CLI::App& app) {
  struct Args {
    std::string category;
    std::string split = "train";
    std::string hand = "both";
    int instances = 0;
    sim::GraspSamplingOptions sampling;
    int jobs = 2;
    unsigned long long seed = 2018;
    std::string json, pictures;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--category", a->category, "Object category (objects list)")->required();
  app.add_option("--split", a->split, "train | test")->check(CLI::IsMember({"train", "test"}));
  app.add_option("--hand", a->hand, "left | right | both")->check(CLI::IsMember({"left", "right", "both"}));
  app.add_option("--instances", a->instances, "Only the first N instances of the split")->check(CLI::PositiveNumber);
  app.add_option("--samples", a->sampling.samples, "K motions per instance and hand (the grasp itself first)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-translation", a->sampling.max_translation, "m per component (RA-L: 0.04)");
  app.add_option("--max-rotation", a->sampling.max_rotation, "rad (RA-L: 0.2)");
  app.add_option("--jobs", a->jobs, "Threads")->check(CLI::PositiveNumber);
  app.add_option("--seed", a->seed, "Seed of the sampling (instance i, hand h: seed + 2 i + h)");
  app.add_option("--json", a->json, "Write the per-instance counts as JSON");
  app.add_option("--pictures", a->pictures, "Write DIR/<instance>_<hand>.png: the best held grasp at the end of its hold");
  return [a]() {
    const auto wall = std::chrono::steady_clock::now();
    const objects::Category& category = objects::category(a->category);
    objects::GenerateOptions generate;
    const objects::Split split = objects::splitFromString(a->split);
    const int count = a->instances > 0 ? a->instances : (split == objects::Split::kTrain ? generate.train_count : generate.test_count);
    if (!a->pictures.empty()) makeDirectories(a->pictures);
    nlohmann::json rows = nlohmann::json::array();
    std::map<std::string, std::array<int, sim::kGraspOutcomeCount>> totals;
    std::map<std::string, int> instances_held, instances_functional;
    for (int i = 0; i < count; ++i) {
      const objects::ObjectInstance o = objects::generateInstance(category, generate, split, i);
      for (const bool right : {false, true}) {
        const std::string hand = right ? "right" : "left";
        if (a->hand != "both" && a->hand != hand) continue;
        const objects::HandGrasp& g = right ? o.right : o.left;
        sim::FloatingHandOptions fo;
        fo.hand = right ? robot::Arm::kRight : robot::Arm::kLeft;
        const auto world = sim::FloatingHandWorld::compile(o, {}, fo);
        sim::GraspMotion around;
        around.T_object_pregrasp = g.T_object_pregrasp;
        around.T_object_grasp = g.T_object_grasp;
        around.posture = g.posture;
        setFunction(around, designedFunction(o, g, right), g.region);
        const auto motions = sim::sampleMotions(around, objects::graspAnchor(g), a->sampling, a->seed + 2 * i + (right ? 1 : 0));
        const auto results = sim::executeMotions(world, motions, a->jobs);
        std::array<int, sim::kGraspOutcomeCount> n{};
        int best_held = -1;
        double sim_s = 0.0;
        for (size_t k = 0; k < results.size(); ++k) {
          ++n[static_cast<size_t>(results[k].outcome)];
          sim_s += results[k].sim_time;
          if (results[k].held && (best_held < 0 || results[k].score() > results[static_cast<size_t>(best_held)].score()))
            best_held = static_cast<int>(k);
        }
        const int best = sim::bestFunctional(results);
        const int held = n[3] + n[4];
        auto& t = totals[hand];
        for (int k = 0; k < sim::kGraspOutcomeCount; ++k) t[static_cast<size_t>(k)] += n[static_cast<size_t>(k)];
        instances_held[hand] += held > 0;
        instances_functional[hand] += n[4] > 0;
        const int shown = best >= 0 ? best : best_held;
        if (!a->pictures.empty() && shown >= 0) {
          sim::FloatingHand replay(world);
          replay.execute(motions[static_cast<size_t>(shown)]);
          sim::writePngRgb(a->pictures + "/" + o.name + "_" + hand + ".png", 480, 360, replay.render(480, 360));
        }
        spdlog::info("{} {} hand on '{}': {} sampled, {} collided, {} not lifted, {} slipped, {} held, {} functional; "
                     "the grasp itself: {}{}{}",
                     o.name, hand, g.region, results.size(), n[0], n[1], n[2], held, n[4], sim::toString(results[0].outcome),
                     results[0].reason.empty() ? "" : ": ", results[0].reason);
        nlohmann::json row = {{"instance", o.name},
                              {"hand", hand},
                              {"region", g.region},
                              {"function", around.trigger ? "trigger" : around.region.empty() ? "none" : "region"},
                              {"sampled", results.size()},
                              {"collided", n[0]},
                              {"not_lifted", n[1]},
                              {"slipped", n[2]},
                              {"held", held},
                              {"functional", n[4]},
                              {"grasp_itself", sim::toString(results[0].outcome)},
                              {"best_score", best >= 0 ? results[static_cast<size_t>(best)].score() : 0.0},
                              {"sim_s", sim_s}};
        rows.push_back(row);
      }
    }
    nlohmann::json summary = nlohmann::json::object();
    for (const auto& [hand, t] : totals) {
      const int sampled = t[0] + t[1] + t[2] + t[3] + t[4];
      spdlog::info("{} hand: {} motions: {:.1f} % collided, {:.1f} % held, {:.1f} % functional; instances with a held "
                   "grasp {}/{}, with a functional one {}/{}",
                   hand, sampled, 100.0 * t[0] / sampled, 100.0 * (t[3] + t[4]) / sampled, 100.0 * t[4] / sampled,
                   instances_held[hand], count, instances_functional[hand], count);
      summary[hand] = {{"motions", sampled},
                       {"collided_rate", double(t[0]) / sampled},
                       {"held_rate", double(t[3] + t[4]) / sampled},
                       {"functional_rate", double(t[4]) / sampled},
                       {"instances", count},
                       {"instances_held", instances_held[hand]},
                       {"instances_functional", instances_functional[hand]}};
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
    spdlog::info("{:.1f} s on {} threads", seconds, a->jobs);
    if (!a->json.empty())
      writeResult(a->json, {{"category", a->category},
                            {"split", a->split},
                            {"samples", a->sampling.samples},
                            {"max_translation", a->sampling.max_translation},
                            {"max_rotation", a->sampling.max_rotation},
                            {"seed", a->seed},
                            {"source", "the family's own grasps (oracle)"},
                            {"summary", summary},
                            {"instances", rows},
                            {"time_s", seconds},
                            {"jobs", a->jobs}});
    return 0;
  };
}

}  // namespace dualpick::eval
