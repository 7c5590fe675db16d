// dualpick train shape-space: trains a category's shape space (RA-L 2018, shape_space.h) and
// writes the versioned model file.
// A generated family: objects::generateSplit(category, {seed}, kTrain), each instance's surface
// ray cast into a full cloud (objects::fullCloud, default options: 42 views, 5 mm voxels), its
// control poses from the instance's HandGrasp (object frame).
// A category from the user's files (--meshes DIR | --clouds PATTERN, --grasps FILE): see
// shape_space_from_files.h.
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <stdexcept>

#include "commands/commands.h"
#include "commands/common.h"
#include "run/files.h"
#include "dualpick/core/model_paths.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/shape/shape_space.h"
#include "commands/shape_space_from_files.h"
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
    FileTrainingOptions files;
  };
  auto a = std::make_shared<Args>();
  a->generate.train_count = 0;  // 0: the category's shape_space_instances
  const std::string names = categoryNames();
  app.add_option("--category", a->category, names + ", or a new category's name with --meshes/--clouds")->required();
  app.add_option("--out", a->out, "Model file to write (JSON, e.g. models/shape_spaces/NAME.json)")->required();
  auto* seed = app.add_option("--seed", a->generate.seed, "The family's seed of the training instances (as objects generate)");
  auto* choice = app.add_option("--canonical-choice", a->canonical_choice,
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
  auto* count = app.add_option("--train-count", a->generate.train_count, "Training instances of the family to train on (default: the category's)")
      ->check(CLI::Range(3, 1000));
  auto* meshes = app.add_option("--meshes", a->files.meshes, "A new category from a folder of meshes (OBJ, STL, PLY, DAE)");
  auto* clouds = app.add_option("--clouds", a->files.clouds, "... or from full point clouds: 'DIR/*.pcd' (PCD or PLY files)");
  meshes->excludes(clouds);
  for (CLI::Option* family : {seed, choice, count}) {  // a category from files: its inputs, its grasp file's canonical
    family->excludes(meshes);
    family->excludes(clouds);
  }
  app.add_option("--grasps", a->files.grasps, "The new category's canonical motion file (models/grasps/NAME.yaml format)");
  app.add_option("--canonical", a->files.canonical, "The canonical instance's file (default: the grasp file's canonical_instance)");
  app.add_option("--scale", a->files.import.scale, "Metres per file unit of the files (0.001 for millimetres)")->check(CLI::PositiveNumber);
  app.add_option("--up", a->files.import.up_axis, "The files' up axis (x, y, z, -x, -y, -z)");
  app.add_option("--forward", a->files.import.forward_axis, "The files' axis that becomes +x");
  app.add_flag("--keep-origin", a->files.keep_origin,
               "Keep the files' origin (on the resting plane) instead of centring each on its bottom");
  app.add_option("--voxel", a->files.cloud_voxel, "m, voxel leaf the given clouds are down-sampled to")->check(CLI::PositiveNumber);

  return [a]() {
    TrainedShapeSpace t;
    namespace fs = std::filesystem;
    std::string category_name = a->category;
    const bool from_files = !a->files.meshes.empty() || !a->files.clouds.empty();
    std::string record_path;
    std::vector<std::string> files;
    if (from_files) {
      // The category is found from its file's name (objects::categoriesFromFiles).
      if (fs::path(a->out).stem().string() != a->category || fs::path(a->out).extension() != ".json")
        throw std::runtime_error("--out '" + a->out + "': a category trained from files is found as shape_spaces/" +
                                 a->category + ".json");
      record_path = trainingRecordPath(a->out);  // throws unless in a shape_spaces folder
      a->files.category = a->category;
      a->files.shape = a->options;
      FileTraining f = trainShapeSpaceFromFiles(a->files);
      t = std::move(f.trained);
      files = std::move(f.files);
    } else {
      if (!a->files.grasps.empty() || !a->files.canonical.empty())
        throw std::runtime_error("train shape-space: --grasps and --canonical go with --meshes or --clouds");
      const objects::Category& category = objects::category(a->category);  // throws listing the names
      if (!category.generated())
        throw std::runtime_error("train shape-space: category '" + a->category + "' is " + category.description +
                                 ": give its files again with --meshes or --clouds");
      if (a->generate.train_count == 0) a->generate.train_count = category.shape_space_instances;
      a->options.canonical_choice = shape::canonicalChoiceFromString(
          a->canonical_choice.empty() ? category.shape_space_canonical : a->canonical_choice);
      const std::vector<objects::ObjectInstance> split =
          objects::generateSplit(category, a->generate, objects::Split::kTrain);
      t = trainShapeSpaceOn(category, split, a->options);
    }
    const std::vector<shape::TrainingInstance>& data = t.data;
    const shape::TrainResult& r = t.result;
    const double data_seconds = t.data_seconds;
    const shape::ShapeSpaceModel& m = r.model;

    const std::filesystem::path parent = std::filesystem::path(a->out).parent_path();
    if (!parent.empty()) makeDirectories(parent.string());
    shape::saveShapeSpace(m, a->out);
    if (from_files) {
      writeTrainingRecord(record_path, a->files, files);
      spdlog::info("wrote {} (what train grasps imports)", record_path);
      // The category's folder holds its grasp file too (objects::Category::graspFile).
      const fs::path grasps = fs::path(record_path).parent_path().parent_path() / "grasps" / (a->category + ".yaml");
      std::error_code ec;
      if (!fs::equivalent(a->files.grasps, grasps, ec)) {
        makeDirectories(grasps.parent_path().string());
        std::ifstream in(a->files.grasps, std::ios::binary);
        writeFileAtomically(grasps.string(), std::string(std::istreambuf_iterator<char>(in), {}));
        spdlog::info("wrote {}", grasps.string());
      }
    }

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
    spdlog::info("{}: {} training instances, canonical {} ({} points, beta {:.4f} m)", category_name, data.size(),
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
    if (from_files) {
      const fs::path folder = fs::absolute(a->out).parent_path();
      bool found = false;
      for (const std::string& dir : categoryDirectories()) {
        std::error_code ec;
        found = found || fs::equivalent(folder, fs::path(dir) / "shape_spaces", ec);
      }
      if (found)
        spdlog::info("category '{}' is found from it (dualpick objects list)", a->category);
      else if (folder.filename() == "shape_spaces")
        spdlog::warn("category '{}' is found with DUALPICK_CATEGORIES={} (':'-separated folders)", a->category,
                     folder.parent_path().string());
      else
        spdlog::warn("category '{}' is found once {} lies in FOLDER/shape_spaces/ with FOLDER in $DUALPICK_CATEGORIES",
                     a->category, a->out);
    }
    return 0;
  };
}

}  // namespace

TrainedShapeSpace trainShapeSpaceOn(const objects::Category& category, const std::vector<objects::ObjectInstance>& split,
                                    shape::ShapeSpaceOptions options, const std::string& variant) {
  const Clock::time_point start = Clock::now();
  TrainedShapeSpace t;
  for (const auto& o : split) {
    const Clock::time_point t0 = Clock::now();
    t.data.push_back(trainingInstance(o, toMatrix(objects::fullCloud(o.surface))));
    if (!variant.empty()) t.data.back().grasp_variant = variant;
    spdlog::info("{}: full cloud {} points ({:.2f} s)", o.name, t.data.back().cloud.rows(),
                 std::chrono::duration<double>(Clock::now() - t0).count());
  }
  t.data_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const auto& data = t.data;
  options.progress = cpdProgressLog(data.size());
  t.result = shape::trainShapeSpace(category.name, t.data, options);
  if (!t.result.ok()) throw std::runtime_error("train shape-space: " + t.result.reason);
  return t;
}

std::function<void(int, const std::string&, double)> cpdProgressLog(std::size_t count) {
  return [count](int i, const std::string& name, double seconds) {
    if (seconds > 0.0)
      spdlog::info("[{}/{}] {}: CPD {:.2f} s", i + 1, count, name, seconds);
    else
      spdlog::info("[{}/{}] {}: canonical (W = 0)", i + 1, count, name);
  };
}

shape::AnchoredGrasp onTrainingInstance(const shape::ShapeSpaceModel& model, std::size_t i, const shape::AnchoredGrasp& grasp) {
  return shape::warpGrasp(model.field(model.training_latents.row(static_cast<Eigen::Index>(i)).transpose()), grasp,
                          model.rotation_radius);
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
