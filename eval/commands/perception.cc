// dualpick perception make-data: synthetic labelled scenes for the segmentation network
// (sim::SceneGenerator): the training split's instances of every category at random poses on the
// table among distractors, random colours, cloths and lights, the simulated Kinect's noise.
// Scene i uses seed (--seed) + i; a scene whose target is hardly visible is redrawn with the
// seed + 1000003 k. The benchmark draws from another seed range and the test split.
#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <memory>
#include <stdexcept>

#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/perception/dataset.h"
#include "dualpick/sim/scene_generator.h"

namespace dualpick::eval {

// The instances of every category of one split (shared with bench perception).
std::vector<objects::ObjectInstance> sceneTargets(objects::Split split, unsigned long long family_seed) {
  std::vector<objects::ObjectInstance> all;
  objects::GenerateOptions g;
  g.seed = family_seed;
  for (const char* name : {"watering_can", "drill"}) {
    for (auto& o : objects::generateSplit(objects::category(name), g, split)) all.push_back(std::move(o));
  }
  return all;
}

// Scene `index` of a seed range: retries with other seeds until the target is visible.
sim::GeneratedScene drawScene(const sim::SceneGenerator& generator, unsigned long long seed, int index) {
  constexpr unsigned long long kRetryStride = 1000003ULL;
  constexpr int kMaxTries = 20;
  sim::GeneratedScene scene;
  for (int k = 0; k < kMaxTries; ++k) {
    scene = generator.generate(seed + static_cast<unsigned long long>(index) + kRetryStride * static_cast<unsigned long long>(k));
    if (scene.ok()) return scene;
  }
  throw std::runtime_error("scene " + std::to_string(index) + ": no visible target in " + std::to_string(kMaxTries) +
                           " tries (" + scene.reason + ")");
}

namespace {

Runner setupMakeData(CLI::App& app) {
  struct Args {
    int frames = 400;
    std::string out, split = "train", sim;
    unsigned long long seed = 1, family_seed = 2018;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--frames", a->frames, "Scenes to write")->check(CLI::Range(1, 1000000));
  app.add_option("--out", a->out, "Directory for NNNNNN_{rgb,depth,label}.png + NNNNNN.json")->required();
  app.add_option("--split", a->split, "Instances: train|test")->check(CLI::IsMember({"train", "test"}));
  app.add_option("--seed", a->seed, "Scene i is drawn with seed + i");
  app.add_option("--family-seed", a->family_seed, "The categories' family seed (as objects generate)");
  app.add_option("--sim", a->sim, "SimOptions YAML (world, Kinect)");
  return [a]() {
    const auto start = std::chrono::steady_clock::now();
    sim::SceneGeneratorOptions options;
    options.sim = simOptionsFrom(a->sim);
    const sim::SceneGenerator generator(sceneTargets(objects::splitFromString(a->split), a->family_seed), options);
    makeDirectories(a->out);
    for (int i = 0; i < a->frames; ++i) {
      const sim::GeneratedScene scene = drawScene(generator, a->seed, i);
      perception::saveLabelledFrame(scene.sample, a->out, i);
      if ((i + 1) % 20 == 0 || i + 1 == a->frames)
        spdlog::info("[{}/{}] {} ({} px, {} distractors), {:.1f} s", i + 1, a->frames, scene.sample.truth.instance,
                     scene.target_pixels, scene.sample.truth.distractors,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return 0;
  };
}

}  // namespace

Runner setupPerception(CLI::App& app) {
  app.require_subcommand(1);
  auto runners = std::make_shared<std::map<CLI::App*, Runner>>();
  CLI::App* sub = app.add_subcommand("make-data", "Synthetic labelled RGB-D scenes for the segmentation network");
  (*runners)[sub] = setupMakeData(*sub);
  return [runners]() {
    for (const auto& [s, run] : *runners)
      if (s->parsed()) return run();
    return 1;
  };
}

}  // namespace dualpick::eval
