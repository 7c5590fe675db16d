// dualpick train shape-space: trains a category's shape space (RA-L 2018, shape_space.h) on the
// category's generated training split and writes the versioned model file.
// Training data: objects::generateSplit(category, {seed}, kTrain), each instance's surface ray
// cast into a full cloud (objects::fullCloud, default options: 42 views, 5 mm voxels), its
// control poses from the instance's HandGrasp (object frame).
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/shape/shape_space.h"
#include "commands/shape_space_training.h"

namespace dualpick::eval {
namespace {

using Clock = std::chrono::steady_clock;

Runner setupShapeSpace(CLI::App& app) {
  struct Args {
    std::string category, out;
    objects::GenerateOptions generate;
    shape::ShapeSpaceOptions options;
    std::string canonical_choice;  // empty: the category's
  };
  auto a = std::make_shared<Args>();
  a->generate.train_count = 0;  // 0: the category's shape_space_instances
  const std::string names = categoryNames();
  app.add_option("--category", a->category, names)->required();
  app.add_option("--out", a->out, "Model file to write (JSON, e.g. models/shape_spaces/NAME.json)")->required();
  app.add_option("--seed", a->generate.seed, "The family's seed of the training instances (as objects generate)");
  app.add_option("--canonical-choice", a->canonical_choice,
                 "How the canonical instance is chosen: symmetric_chamfer (medoid) | coverage (covers the others best); "
                 "default: the category's")
      ->check(CLI::IsMember({"symmetric_chamfer", "coverage"}));
  app.add_option("--canonical-points", a->options.canonical_points, "Points of the down-sampled canonical cloud")
      ->check(CLI::Range(4, 100000));
  app.add_option("--variance-fraction", a->options.variance_fraction, "Share of the variance the latent space keeps")
      ->check(CLI::Range(0.5, 1.0));
  app.add_option("--regression-ridge", a->options.regression_ridge,
                 "Ridge on the grasp regression's slopes, as a fraction of trace(X^T X) / q")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--train-count", a->generate.train_count, "Training instances of the family to train on (default: the category's)")
      ->check(CLI::Range(3, 1000));

  return [a]() {
    const objects::Category& category = objects::category(a->category);  // throws listing the names
    if (a->generate.train_count == 0) a->generate.train_count = category.shape_space_instances;
    a->options.canonical_choice = shape::canonicalChoiceFromString(
        a->canonical_choice.empty() ? category.shape_space_canonical : a->canonical_choice);
    const std::vector<objects::ObjectInstance> split =
        objects::generateSplit(category, a->generate, objects::Split::kTrain);
    const TrainedShapeSpace t = trainShapeSpaceOn(category, split, a->options);
    const std::vector<shape::TrainingInstance>& data = t.data;
    const shape::TrainResult& r = t.result;
    const double data_seconds = t.data_seconds;
    const shape::ShapeSpaceModel& m = r.model;

    const std::filesystem::path parent = std::filesystem::path(a->out).parent_path();
    if (!parent.empty()) makeDirectories(parent.string());
    shape::saveShapeSpace(m, a->out);

    double cpd_total = 0.0, cpd_max = 0.0, inverse_m = 0.0, inverse_rad = 0.0;
    int cpd_count = 0;
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (r.cpd_seconds[i] > 0.0) {
        cpd_total += r.cpd_seconds[i];
        cpd_max = std::max(cpd_max, r.cpd_seconds[i]);
        ++cpd_count;
      }
      inverse_m = std::max(inverse_m, r.inverse_error_m[i]);
      inverse_rad = std::max(inverse_rad, r.inverse_error_rad[i]);
    }
    std::string ratios;
    for (int k = 0; k < m.latentDimension(); ++k) ratios += fmt::format("{}{:.3f}", k ? " " : "", m.explained_ratio[k]);
    spdlog::info("{}: {} training instances, canonical {} ({} points, beta {:.4f} m)", category.name, data.size(),
                 m.canonical_instance, m.canonical.rows(), m.beta);
    spdlog::info("latent dimension {}, explained variance {:.4f} (per component: {})", m.latentDimension(),
                 m.explained_ratio.sum(), ratios);
    spdlog::info("CPD per instance: mean {:.2f} s, max {:.2f} s; training {:.1f} s, with the clouds {:.1f} s",
                 cpd_count ? cpd_total / cpd_count : 0.0, cpd_max, r.seconds, r.seconds + data_seconds);
    spdlog::info("control poses into canonical space: warp(inverse) residual at most {:.2e} m, {:.2e} rad", inverse_m,
                 inverse_rad);
    for (const shape::GraspRegression& g : m.grasp_regressions) {
      std::string per_instance;
      for (std::size_t i = 0; i < data.size(); ++i)
        if (m.grasp_variants[i] == g.variant)
          per_instance += fmt::format(" {}:{:.2f}/{:.2f}", data[i].name, r.bar_fractions[i][0], r.bar_fractions[i][1]);
      spdlog::info("variant {}: the hands along their bars (left/right) {:.3f}/{:.3f};{}", g.variant, g.bar_fraction[0],
                   g.bar_fraction[1], per_instance);
    }
    spdlog::info("wrote {} ({} bytes)", a->out, std::filesystem::file_size(a->out));
    return 0;
  };
}

}  // namespace

TrainedShapeSpace trainShapeSpaceOn(const objects::Category& category, const std::vector<objects::ObjectInstance>& split,
                                    shape::ShapeSpaceOptions options) {
  const Clock::time_point start = Clock::now();
  TrainedShapeSpace t;
  for (const auto& o : split) {
    const Clock::time_point t0 = Clock::now();
    t.data.push_back(trainingInstance(o, toMatrix(objects::fullCloud(o.surface))));
    spdlog::info("{}: full cloud {} points ({:.2f} s)", o.name, t.data.back().cloud.rows(),
                 std::chrono::duration<double>(Clock::now() - t0).count());
  }
  t.data_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const auto& data = t.data;
  options.progress = [&data](int i, const std::string& name, double seconds) {
    if (seconds > 0.0)
      spdlog::info("[{}/{}] {}: CPD {:.2f} s", i + 1, data.size(), name, seconds);
    else
      spdlog::info("[{}/{}] {}: canonical (W = 0)", i + 1, data.size(), name);
  };
  t.result = shape::trainShapeSpace(category.name, t.data, options);
  if (!t.result.ok()) throw std::runtime_error("train shape-space: " + t.result.reason);
  return t;
}

Runner setupTrainSegmentation(CLI::App& app);  // train_segmentation.cc
Runner setupTrainGrasps(CLI::App& app);        // train_grasps.cc

Runner setupTrain(CLI::App& app) {
  app.require_subcommand(1);
  auto runners = std::make_shared<std::map<CLI::App*, Runner>>();
  CLI::App* sub = app.add_subcommand("shape-space", "Train a category's shape space (CPD, PCA-EM, grasp regression)");
  (*runners)[sub] = setupShapeSpace(*sub);
  CLI::App* grasps = app.add_subcommand(
      "grasps", "Learn a category's grasps in the floating hand from its canonical motions (RA-L III-D)");
  (*runners)[grasps] = setupTrainGrasps(*grasps);
  CLI::App* seg = app.add_subcommand("segmentation", "Train the segmentation network on make-data scenes");
  (*runners)[seg] = setupTrainSegmentation(*seg);
  return [runners]() {
    for (const auto& [s, run] : *runners)
      if (s->parsed()) return run();
    return 1;
  };
}

}  // namespace dualpick::eval
