// dualpick bench ral-table1 --category drill|spray_bottle: RA-L 2018's Table I. Leave-two-out
// cross-validation over the category's training instances: per fold a shape space is trained
// on the others, with the SVH's grasp knowledge learned in the floating hand (learned) or the
// canonical motion only moved to each training instance (baseline, in the same run). Each
// held-out instance is registered fully observed (its surface cloud) and as one partial Kinect
// view (the pick scenario's camera), its grasp transferred, and one deterministic floating-SVH
// trial decides grasped (held) and functional (the trigger pulled).
// The learning records are per training instance and fold-independent: each instance's motion
// is moved by the category's committed shape space (trained on all training instances' shapes,
// not on their grasps), sampled and executed once; each fold's regression then uses its own.
#include <spdlog/spdlog.h>

#include <chrono>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/grasp_learning_run.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/pipeline/pick_pipeline.h"
#include "dualpick/core/shape/registration.h"
#include "dualpick/sim/partial_cloud.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {
namespace {

using Clock = std::chrono::steady_clock;

// RA-L 2018 Table I (single SVH, leave-two-out): grasped and functional of n, full / partial.
struct RalRow {
  int n, full_grasp, full_functional, partial_grasp, partial_functional;
};
RalRow ralTable(const std::string& category) {
  if (category == "drill") return {12, 7, 4, 6, 3};
  if (category == "spray_bottle") return {14, 8, 3, 9, 6};
  throw std::runtime_error("bench ral-table1: RA-L's Table I has drills and spray bottles, not '" + category + "'");
}

struct Tally {
  int n = 0, grasped = 0, functional = 0;
  nlohmann::json json() const {
    return {{"n", n},
            {"grasp_rate", n ? double(grasped) / n : 0.0},
            {"functional_rate", n ? double(functional) / n : 0.0},
            {"grasped", grasped},
            {"functional", functional}};
  }
};

}  // namespace

Runner setupBenchRalTable1(CLI::App& app) {
  struct Args {
    std::string category = "drill";
    LearnOptions learn;
    int instances = 12;
    int folds = 0;  // 0: all

    std::string json;
    double yaw_error = 0.1;  // rad added to the true yaw as the registration's initial pose
  };
  auto a = std::make_shared<Args>();
  a->learn.left = false;  // RA-L's set-up: the SVH alone
  app.add_option("--category", a->category, "drill | spray_bottle")->check(CLI::IsMember({"drill", "spray_bottle"}));
  app.add_option("--instances", a->instances, "Training instances of the protocol (even; RA-L: 12 drills, 14 bottles)")
      ->check(CLI::Range(6, 24));
  app.add_option("--folds", a->folds, "Only the first N folds (a look; the table is over every fold)")
      ->check(CLI::PositiveNumber);
  app.add_option("--samples", a->learn.sampling.samples, "K motions sampled per training instance")->check(CLI::PositiveNumber);
  app.add_option("--jobs", a->learn.jobs, "Threads")->check(CLI::PositiveNumber);
  app.add_option("--seed", a->learn.seed, "Seed of the sampling and of the Kinect noise");
  app.add_option("--json", a->json, "Write the table as JSON");
  return [a]() {
    const Clock::time_point start = Clock::now();
    if (a->instances % 2) throw std::runtime_error("--instances " + std::to_string(a->instances) + ": leave-two-out needs an even count");
    const objects::Category& category = objects::category(a->category);
    const RalRow ral = ralTable(a->category);
    const std::string model_path = shapeSpaceFile(a->category);
    const std::string grasps_path = category.graspFile();
    const shape::ShapeSpaceModel full_model = shape::loadShapeSpace(model_path);
    const shape::CanonicalGrasps grasps = shape::loadCanonicalGrasps(grasps_path);
    objects::GenerateOptions generate;
    generate.train_count = a->instances;
    const auto instances = objects::generateSplit(category, generate, objects::Split::kTrain);

    // Learning, once per instance.
    std::vector<nlohmann::json> records;
    for (const auto& o : instances) {
      const auto it = std::find(full_model.training_instances.begin(), full_model.training_instances.end(), o.name);
      if (it == full_model.training_instances.end())
        throw std::runtime_error("model '" + model_path + "' was not trained on '" + o.name + "'");
      records.push_back(learnInstance(full_model, static_cast<std::size_t>(it - full_model.training_instances.begin()), o,
                                      grasps, a->learn));
    }
    const double learning_s = std::chrono::duration<double>(Clock::now() - start).count();
    // The surface clouds, once: training data of every fold and the fully observed views.
    std::vector<Eigen::MatrixXd> clouds;
    for (const auto& o : instances) clouds.push_back(toMatrix(objects::fullCloud(o.surface)));

    std::map<std::string, std::map<std::string, Tally>> tally;  // method -> view -> tally
    nlohmann::json cases = nlohmann::json::array();
    double training_s = 0.0, registration_s = 0.0;
    for (int fold = 0; 2 * fold < a->instances && (a->folds == 0 || fold < a->folds); ++fold) {
      for (const bool learned : {false, true}) {
        std::vector<shape::TrainingInstance> train;
        for (int i = 0; i < a->instances; ++i) {
          if (i / 2 == fold) continue;
          objects::ObjectInstance o = instances[static_cast<std::size_t>(i)];
          applyRecord(records[static_cast<std::size_t>(i)], o, learned, o.name);
          train.push_back(trainingInstance(o, clouds[static_cast<std::size_t>(i)]));
        }
        const Clock::time_point t0 = Clock::now();
        shape::ShapeSpaceOptions options;
        options.canonical_choice = shape::canonicalChoiceFromString(category.shape_space_canonical);
        const shape::TrainResult trained = shape::trainShapeSpace(category.name, train, options);
        if (!trained.ok()) throw std::runtime_error("bench ral-table1: fold " + std::to_string(fold) + ": " + trained.reason);
        const shape::ShapeSpaceModel& model = trained.model;
        training_s += std::chrono::duration<double>(Clock::now() - t0).count();
        const std::string method = learned ? "learned" : "baseline";
        for (int i = 2 * fold; i < 2 * fold + 2; ++i) {
          const objects::ObjectInstance& o = instances[static_cast<std::size_t>(i)];
          sim::PartialCloudOptions po;
          po.sim.kinect_noise.seed = a->learn.seed + static_cast<unsigned long long>(i);
          const sim::PartialCloud view = sim::partialCloud(o, po);
          if (view.status != sim::PartialCloudStatus::kOk)
            throw std::runtime_error("bench ral-table1: Kinect view of '" + o.name + "': " + view.reason);
          Eigen::Isometry3d T_initial = view.T_base_object;
          T_initial.linear() = T_initial.linear() * Eigen::AngleAxisd(a->yaw_error, Eigen::Vector3d::UnitZ()).toRotationMatrix();
          const Eigen::MatrixXd full = transformed(view.T_base_object, clouds[static_cast<std::size_t>(i)]);
          const Eigen::MatrixXd partial = transformed(view.T_base_object, toMatrix(view.points_object));
          sim::FloatingHandOptions fo;
          fo.hand = robot::Arm::kRight;
          const auto world = sim::FloatingHandWorld::compile(o, {}, fo);
          for (const bool is_partial : {false, true}) {
            const shape::RegistrationResult r = shape::registerView(
                model, is_partial ? partial : full, T_initial, pipeline::forCategory({}, a->category));
            registration_s += r.seconds;
            const std::string view_name = is_partial ? "partial" : "full";
            Tally& t = tally[method][view_name];
            ++t.n;
            nlohmann::json c = {{"fold", fold}, {"instance", o.name}, {"method", method}, {"view", view_name}};
            if (!r.ok()) {
              c["outcome"] = "registration failed";
              c["reason"] = r.reason;
              cases.push_back(c);
              continue;
            }
            const Eigen::Isometry3d T_object_base = view.T_base_object.inverse();
            sim::GraspMotion m;
            m.T_object_pregrasp = T_object_base * r.grasp_base.right_pregrasp;
            m.T_object_grasp = T_object_base * r.grasp_base.right_grasp;
            const shape::CanonicalHandMotion& h = grasps.variant(r.grasp_variant).right;
            m.posture = h.posture;
            setFunction(m, h.function, h.region);
            sim::FloatingHand hand(world);
            const sim::FloatingHandResult res = hand.execute(m);
            t.grasped += res.held;
            t.functional += res.functional;
            c["outcome"] = sim::toString(res.outcome);
            c["reason"] = res.reason;
            c["trigger_travel"] = res.trigger_travel;
            cases.push_back(c);
          }
        }
      }
      spdlog::info("fold {}: held out {} and {}", fold, instances[static_cast<std::size_t>(2 * fold)].name,
                   instances[static_cast<std::size_t>(2 * fold + 1)].name);
    }
    const double total_s = std::chrono::duration<double>(Clock::now() - start).count();

    const auto pct = [](int k, int n) { return fmt::format("{}/{} ({:.0f} %)", k, n, n ? 100.0 * k / n : 0.0); };
    std::printf("RA-L Table I, %s (leave-two-out, %d instances; one floating-SVH trial per case)\n", a->category.c_str(),
                a->instances);
    std::printf("%-22s %-16s %-16s %-16s %-16s\n", "", "grasp, full", "func., full", "grasp, partial", "func., partial");
    for (const char* method : {"learned", "baseline"}) {
      const Tally &f = tally[method]["full"], &p = tally[method]["partial"];
      std::printf("%-22s %-16s %-16s %-16s %-16s\n", method, pct(f.grasped, f.n).c_str(), pct(f.functional, f.n).c_str(),
                  pct(p.grasped, p.n).c_str(), pct(p.functional, p.n).c_str());
    }
    std::printf("%-22s %-16s %-16s %-16s %-16s\n", "RA-L 2018", pct(ral.full_grasp, ral.n).c_str(),
                pct(ral.full_functional, ral.n).c_str(), pct(ral.partial_grasp, ral.n).c_str(),
                pct(ral.partial_functional, ral.n).c_str());
    std::printf("%.0f s (learning %.0f s, shape spaces %.0f s, registration %.1f s)\n", total_s, learning_s, training_s,
                registration_s);
    if (!a->json.empty()) {
      nlohmann::json out = {{"category", a->category},
                            {"cases", tally["learned"]["full"].n + tally["learned"]["partial"].n},
                            {"folds", a->folds == 0 ? a->instances / 2 : std::min(a->folds, a->instances / 2)},
                            {"instances", a->instances},
                            {"samples", a->learn.sampling.samples},
                            {"seed", a->learn.seed},
                            {"time_s", {{"total", total_s}, {"learning", learning_s}, {"shape_spaces", training_s},
                                        {"registration", registration_s}}},
                            {"ral", {{"n", ral.n},
                                     {"full", {{"grasped", ral.full_grasp}, {"functional", ral.full_functional}}},
                                     {"partial", {{"grasped", ral.partial_grasp}, {"functional", ral.partial_functional}}}}},
                            {"per_case", cases},
                            {"learning", records}};
      for (const char* method : {"learned", "baseline"})
        out[method] = {{"full", tally[method]["full"].json()}, {"partial", tally[method]["partial"].json()}};
      writeResult(a->json, out);
    }
    return 0;
  };
}

}  // namespace dualpick::eval
