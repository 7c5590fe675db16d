// dualpick bench auto-frame: each instance of a split written as a file might hold it (turned to
// one of the 24 axis-aligned frames, seeded per instance, and in another unit), then its frame
// found by shape::findFrame against the category's shape space. The baseline, in the same run:
// the same search with the latent held at zero (a rigid fit of the mean shape).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "commands/auto_frame.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/triangle_mesh.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {
namespace {

constexpr int kSurfaceSamples = 4000;

struct Tally {
  int n = 0, found = 0, correct = 0, refused_correct = 0, wrong_taken = 0, right_taken = 0;
  std::vector<double> confidence, fit, scale_error, seconds;
  nlohmann::json json() const {
    return {{"n", n},
            {"correct", correct},
            {"right_frames_taken", right_taken},
            {"found", found},
            {"wrong_frames_taken", wrong_taken},
            {"correct_but_refused", refused_correct},
            {"confidence_min", confidence.empty() ? 0.0 : *std::min_element(confidence.begin(), confidence.end())},
            {"confidence_median", percentile(confidence, 0.5)},
            {"fit_error_m_max", fit.empty() ? 0.0 : *std::max_element(fit.begin(), fit.end())},
            {"scale_error_max", scale_error.empty() ? 0.0 : *std::max_element(scale_error.begin(), scale_error.end())},
            {"seconds_median", percentile(seconds, 0.5)}};
  }
};

}  // namespace

Runner setupBenchAutoFrame(CLI::App& app) {
  struct Args {
    std::string category, split = "test", json, shape_space;
    double unit = 0.001;
    std::vector<double> scale_range;
    unsigned seed = 1;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--category", a->category, "Object category (objects list)")->required();
  app.add_option("--split", a->split, "train | test")->check(CLI::IsMember({"train", "test"}));
  app.add_option("--unit", a->unit, "Metres per unit of the written files (0.001: millimetres)")->check(CLI::PositiveNumber);
  app.add_option("--scale-range", a->scale_range, "MIN MAX: search the unit in this range (default: the unit is given)")
      ->expected(2);
  app.add_option("--seed", a->seed, "Seed of each instance's frame (instance i: seed + i) and surface samples");
  app.add_option("--shape-space", a->shape_space, "The category's model (default: models/shape_spaces/CATEGORY.json)");
  app.add_option("--json", a->json, "Write the per-instance results and the totals");

  return [a]() {
    const objects::Category& category = objects::category(a->category);
    const std::string model_path = shapeSpaceFile(category.name, a->shape_space);
    const shape::ShapeSpaceModel model = shape::loadShapeSpace(model_path);
    std::array<double, 2> range = {a->unit, a->unit};
    if (!a->scale_range.empty()) {
      if (!(a->scale_range[0] > 0.0) || !(a->scale_range[1] >= a->scale_range[0]))
        throw std::runtime_error("bench auto-frame: --scale-range must be 0 < MIN <= MAX");
      range = {a->scale_range[0], a->scale_range[1]};
    }
    const auto frames = shape::axisAlignedRotations();
    const auto instances = objects::generateSplit(category, objects::GenerateOptions{}, objects::splitFromString(a->split));
    Tally tally[2];  // shape space, rigid mean shape
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const objects::ObjectInstance& o = instances[i];
      std::mt19937 rng(a->seed + static_cast<unsigned>(i));
      const shape::AxisRotation& truth = frames[std::uniform_int_distribution<std::size_t>(0, frames.size() - 1)(rng)];
      const auto samples = objects::sampleSurface(o.surface, kSurfaceSamples, a->seed + static_cast<unsigned>(i));
      Eigen::MatrixXd P(samples.size(), 3);
      for (std::size_t k = 0; k < samples.size(); ++k) P.row(k) = (truth.rotation.transpose() * samples[k] / a->unit).transpose();
      nlohmann::json row = {{"instance", o.name}, {"truth", {{"up", truth.up}, {"forward", truth.forward}}}};
      for (int m = 0; m < 2; ++m) {
        shape::FrameSearchOptions fo;
        fo.scale_range = range;
        if (m == 1) fo.registration.max_latent_sigmas = 1e-9;  // the latent held at (about) zero
        const shape::FrameSearchResult r = shape::findFrame(model, P, fo);
        if (r.status == shape::FrameSearchStatus::kInvalidInput) throw std::runtime_error("bench auto-frame: " + r.reason);
        const bool correct = r.best.up == truth.up && r.best.forward == truth.forward;
        Tally& t = tally[m];
        ++t.n;
        t.correct += correct;
        t.found += r.ok();
        t.wrong_taken += r.ok() && !correct;
        t.right_taken += r.ok() && correct;
        t.refused_correct += !r.ok() && correct;
        t.confidence.push_back(r.confidence);
        t.fit.push_back(r.best.fit_error);
        t.scale_error.push_back(std::abs(r.best.scale / a->unit - 1.0));
        t.seconds.push_back(r.seconds);
        nlohmann::json j = toJson(r, 3);
        j["correct"] = correct;
        row[m == 0 ? "shape_space" : "rigid_mean_shape"] = j;
        spdlog::info("{} ({}/{}) {}: {} {}", o.name, truth.up, truth.forward, m == 0 ? "shape space" : "rigid mean shape",
                     correct ? "correct" : "WRONG", describe(r));
      }
      rows.push_back(row);
    }
    for (int m = 0; m < 2; ++m) {
      const Tally& t = tally[m];
      std::printf("%-17s frames right %d/%d, taken %d (wrong frames taken %d, right ones refused %d), confidence min %.2f "
                  "median %.2f, fit max %.1f mm, %.1f s median\n",
                  m == 0 ? "shape space" : "rigid mean shape", t.correct, t.n, t.found, t.wrong_taken, t.refused_correct,
                  t.json()["confidence_min"].get<double>(), t.json()["confidence_median"].get<double>(),
                  1e3 * t.json()["fit_error_m_max"].get<double>(), t.json()["seconds_median"].get<double>());
    }
    // What a user gets: the right frame, taken.
    const int base = tally[1].right_taken;
    char ratio[64];
    std::snprintf(ratio, sizeof ratio, "%.2f", base > 0 ? static_cast<double>(tally[0].right_taken) / base : 0.0);
    std::printf("right frames taken: shape space %d, rigid mean shape %d: ratio %s\n", tally[0].right_taken, base,
                base > 0 ? ratio : "inf (the baseline took none)");
    if (!a->json.empty()) {
      writeResult(a->json, {{"category", category.name},
                            {"split", a->split},
                            {"unit", a->unit},
                            {"scale_range", {range[0], range[1]}},
                            {"seed", a->seed},
                            {"shape_space", tally[0].json()},
                            {"rigid_mean_shape", tally[1].json()},
                            {"instances", rows}});
      spdlog::info("wrote {}", a->json);
    }
    return 0;
  };
}

}  // namespace dualpick::eval
