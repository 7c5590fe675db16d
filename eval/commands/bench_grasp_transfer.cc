// dualpick bench grasp-transfer: the RA-L protocol for category-level grasp transfer. Leave-two-
// out cross-validation over the training split (each fold trains a shape space on the other
// instances), every held-out instance fully observed and as one simulated Kinect v2 view with
// noise, the initial pose's yaw perturbed uniformly by +-yaw_noise (D6.4 §4.2); then the test
// split against a model of the whole training split. Baseline in the same run: plain non-rigid
// CPD of the canonical cloud to the observed view, the canonical instance's grasp warped by
// that field. Errors per case: the worst of the four control poses (both hands' pre-grasp and
// grasp) against the instance's ground truth, and the chamfer distance of the reconstruction.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/scenario.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/perception/free_space.h"
#include "dualpick/core/shape/gaussian_kernel.h"
#include "dualpick/core/pipeline/pick_pipeline.h"
#include "dualpick/core/shape/registration.h"
#include "dualpick/core/shape/shape_space.h"
#include "dualpick/sim/partial_cloud.h"

namespace dualpick::eval {
namespace {

shape::ControlPoses groundTruth(const objects::ObjectInstance& o) {
  return {o.left.T_object_pregrasp, o.left.T_object_grasp, o.right.T_object_pregrasp, o.right.T_object_grasp};
}

shape::ControlPoses moved(const Eigen::Isometry3d& T, const shape::ControlPoses& p) {
  return {T * p.left_pregrasp, T * p.left_grasp, T * p.right_pregrasp, T * p.right_grasp};
}

// Worst position and rotation error over the four control poses (or over the two grasps only:
// on the surface, where the field is fitted, unlike the pre-grasps ~10 cm off it).
std::pair<double, double> poseErrors(const shape::ControlPoses& a, const shape::ControlPoses& b,
                                     bool grasps_only = false) {
  double dp = 0.0, dr = 0.0;
  const std::pair<const Eigen::Isometry3d*, const Eigen::Isometry3d*> pairs[] = {
      {&a.left_grasp, &b.left_grasp}, {&a.right_grasp, &b.right_grasp},
      {&a.left_pregrasp, &b.left_pregrasp}, {&a.right_pregrasp, &b.right_pregrasp}};
  for (int k = 0; k < (grasps_only ? 2 : 4); ++k) {
    const auto& [x, y] = pairs[k];
    dp = std::max(dp, (x->translation() - y->translation()).norm());
    dr = std::max(dr, Eigen::AngleAxisd(x->linear().transpose() * y->linear()).angle());
  }
  return {dp, dr};
}

// The largest component of the two grasps' position errors along their bars (the true palm
// frame's y) and across them: the bar refinement moves the hands across, the field decides along.
std::pair<double, double> alongAcrossErrors(const shape::ControlPoses& estimate, const shape::ControlPoses& truth) {
  double along = 0.0, across = 0.0;
  for (const auto& [e, t] : {std::make_pair(&estimate.left_grasp, &truth.left_grasp),
                             std::make_pair(&estimate.right_grasp, &truth.right_grasp)}) {
    const Eigen::Vector3d d = e->translation() - t->translation();
    const double a = d.dot(t->linear().col(1));
    along = std::max(along, std::abs(a));
    across = std::max(across, std::sqrt(std::max(0.0, d.squaredNorm() - a * a)));
  }
  return {along, across};
}

// Symmetric mean nearest-neighbour distance.
double chamfer(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::MatrixXd D2 = shape::squaredDistances(A, B);
  return 0.5 * (D2.rowwise().minCoeff().cwiseSqrt().mean() + D2.colwise().minCoeff().cwiseSqrt().mean());
}

// "left: refined, along found (moved); right: no bar (why)" and the like.
std::string barsSummary(const shape::RegistrationResult& r) {
  std::string out;
  for (const auto& [hand, b] : {std::make_pair("left", &r.left_bar), std::make_pair("right", &r.right_bar)}) {
    out += std::string(out.empty() ? "" : "; ") + hand + ": " + shape::toString(b->status);
    if (b->refined()) {
      out += " (radius " + std::to_string(b->radius) + " m)";
      out += std::string(", along ") + shape::toString(b->extent) + (b->movedAlong() ? " (moved)" : "");
      if (!b->extent_reason.empty()) out += " (" + b->extent_reason + ")";
    }
    if (!b->refined() && b->status != shape::BarRefinementStatus::kDisabled) out += " (" + b->reason + ")";
  }
  return out;
}

// The two grasps' rotation errors split by axis of the true palm frame: the largest |component|
// of the error's rotation vector about the palm normal (x), the bar (y) and the fingers (z). A
// turn about the bar rolls the hand round it; about x or z it tilts the hand off the bar's line.
Eigen::Vector3d rotationErrorAxes(const shape::ControlPoses& estimate, const shape::ControlPoses& truth) {
  Eigen::Vector3d worst = Eigen::Vector3d::Zero();
  for (const auto& [e, t] : {std::make_pair(&estimate.left_grasp, &truth.left_grasp),
                             std::make_pair(&estimate.right_grasp, &truth.right_grasp)}) {
    const Eigen::AngleAxisd d(t->linear().transpose() * e->linear());
    worst = worst.cwiseMax((d.angle() * d.axis()).cwiseAbs());
  }
  return worst;
}

struct Case {
  std::string group, instance;
  double time_s = 0.0, error_m = 0.0, error_rad = 0.0, chamfer_m = 0.0;
  double grasp_error_m = 0.0, grasp_error_rad = 0.0;  // the two grasps only
  double along_bar_m = 0.0, across_bar_m = 0.0;          // the two grasps, alongAcrossErrors
  Eigen::Vector3d rotation_axes = Eigen::Vector3d::Zero();  // rad, rotationErrorAxes
  double object_error_m = 0.0, object_error_rad = 0.0;  // the registered object pose against the true one
  std::string status;
  bool variant_correct = true;  // the registration chose the instance's own grasp variant
  std::string bars;             // what the bar refinement did per hand (registration only)
  // Per hand (left, right): observed points within kSeenRadius of the true palm contact (a hand
  // whose part the view does not show can only be placed by the shape space), and how far the
  // predicted contact is from the true one.
  std::array<int, 2> seen_points = {0, 0};
  std::array<double, 2> contact_error_m = {0.0, 0.0};
  // Per hand: the grasp's position error in the true grasp frame (x palm normal, y along the
  // bar, z fingers), m.
  std::array<Eigen::Vector3d, 2> grasp_error_in_hand_m = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

constexpr double kSeenRadius = 0.02;  // m, about a bar's section plus the Kinect noise
constexpr int kMinSeenPoints = 5;     // observed points about a true contact that put its part in view

// A partial view's visibility class: whether the view shows the part each hand takes.
std::string visibility(const Case& c) {
  return c.seen_points[0] >= kMinSeenPoints && c.seen_points[1] >= kMinSeenPoints ? "hands_parts_in_view" : "a_hands_part_hidden";
}

struct Observation {
  Eigen::MatrixXd full_base, partial_base;
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();  // true (settled)
  shape::ViewEvidence evidence;  // the partial view's free space, as the pick registers it
};

struct Args {
  std::string category = "watering_can", json;
  double yaw_noise = 0.2;
  unsigned seed = 1;
  int folds = 0;  // 0: all leave-two-out folds
  int train_count = 0;  // 0: the category's shape_space_instances
  double variance_fraction = shape::ShapeSpaceOptions{}.variance_fraction;
  std::string canonical_choice;  // empty: the category's (as train shape-space)
  double regression_ridge = shape::ShapeSpaceOptions{}.regression_ridge;
  bool test_only = false;
  bool baseline = true;
  shape::RegistrationOptions registration;
  std::string scenario;  // views placed as this pick scenario places its objects
  std::string assets = DUALPICK_ASSETS_DIR;
  int real_views = 3;  // per real mesh (0: none)
  int views_per_instance = 1;  // partial views of each held-out instance, the yaws cycled
  std::string views_dir;  // when set: every partial view written there as PCD (base frame)
};

// Where the views are taken: the object's origin in the world, its yaws (cycled) and the world.
// Without a scenario the object turns through eight yaws round the circle: the Kinect sees it
// from a ring of directions.
struct ViewPlacement {
  Eigen::Vector3d position_world = sim::PartialCloudOptions{}.position_world;
  double yaw_offset = 0.0;
  std::vector<double> yaws = {0.0, M_PI / 4, M_PI / 2, 3 * M_PI / 4, M_PI, -3 * M_PI / 4, -M_PI / 2, -M_PI / 4};
  sim::SimOptions sim;
};

ViewPlacement placementOf(const Args& a) {
  ViewPlacement p;
  if (a.scenario.empty()) return p;
  const Scenario s = loadScenario(a.scenario);
  if (s.task != "pick" || s.category != a.category)
    throw std::runtime_error("--scenario '" + a.scenario + "': a pick scenario of category '" + s.category +
                             "' (task '" + s.task + "'), not of --category '" + a.category + "'");
  if (s.placement)
    throw std::runtime_error("--scenario '" + a.scenario + "': draws its placements from a region; the views here need "
                             "a scenario with a fixed placement (x, y, yaw_offset, yaws)");
  p.sim = simOptionsFrom(s.sim_options);
  p.position_world = Eigen::Vector3d(s.x, s.y, p.sim.table.height);
  p.yaw_offset = s.yaw_offset;
  p.yaws = s.yaws;
  return p;
}

Observation observe(const objects::ObjectInstance& o, const Eigen::MatrixXd& full_object, const ViewPlacement& place,
                    double yaw, unsigned seed) {
  sim::PartialCloudOptions po;
  po.position_world = place.position_world;
  po.sim = place.sim;
  po.yaw = place.yaw_offset + yaw;
  po.sim.kinect_noise.seed = seed;
  const sim::PartialCloud view = sim::partialCloud(o, po);
  if (view.status != sim::PartialCloudStatus::kOk)
    throw std::runtime_error("bench grasp-transfer: Kinect view of '" + o.name + "': " + view.reason);
  Observation obs;
  obs.T_base_object = view.T_base_object;
  obs.full_base = transformed(view.T_base_object, full_object);
  obs.partial_base = transformed(view.T_base_object, toMatrix(view.points_object));
  // As the pick registers a view; each acts where its weight (--free-space-weight, --unseen-weight) is > 0.
  obs.evidence.free_space = perception::freeSpacePull(view.frame);
  obs.evidence.unseen = perception::unseenRays(view.frame, view.depthless_pixels);
  return obs;
}

void writeView(const std::string& dir, const std::string& name, const Eigen::MatrixXd& points) {
  std::filesystem::create_directories(dir);
  std::vector<Eigen::Vector3d> list;
  for (Eigen::Index i = 0; i < points.rows(); ++i) list.emplace_back(points.row(i).transpose());
  objects::writePcd((std::filesystem::path(dir) / (name + ".pcd")).string(), list);
}

void evaluate(const shape::ShapeSpaceModel& model, const objects::ObjectInstance& o, const Observation& obs,
              double yaw_error, const std::string& prefix, bool baseline, const shape::RegistrationOptions& options,
              std::vector<Case>& out) {
  Eigen::Isometry3d T_initial = obs.T_base_object;
  T_initial.linear() = T_initial.linear() * Eigen::AngleAxisd(yaw_error, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const shape::ControlPoses truth = moved(obs.T_base_object, groundTruth(o));
  for (const bool partial : {false, true}) {
    const Eigen::MatrixXd& view = partial ? obs.partial_base : obs.full_base;
    const shape::RegistrationResult r =
        shape::registerView(model, view, T_initial, options, partial ? obs.evidence : shape::ViewEvidence{});
    Case c;
    c.group = prefix + (partial ? "partial" : "full");
    c.instance = o.name;
    c.status = r.ok() ? shape::toString(r.status) : r.reason;
    c.time_s = r.seconds;
    c.variant_correct = r.grasp_variant == trainingInstance(o, {}).grasp_variant;
    std::tie(c.error_m, c.error_rad) = poseErrors(r.grasp_base, truth);
    std::tie(c.grasp_error_m, c.grasp_error_rad) = poseErrors(r.grasp_base, truth, true);
    std::tie(c.along_bar_m, c.across_bar_m) = alongAcrossErrors(r.grasp_base, truth);
    c.rotation_axes = rotationErrorAxes(r.grasp_base, truth);
    c.bars = barsSummary(r);
    const std::array<std::pair<const Eigen::Isometry3d*, const Eigen::Isometry3d*>, 2> grasps = {
        std::make_pair(&truth.left_grasp, &r.grasp_base.left_grasp),
        std::make_pair(&truth.right_grasp, &r.grasp_base.right_grasp)};
    for (std::size_t k = 0; k < 2; ++k) {
      const Eigen::Vector3d true_contact = *grasps[k].first * r.palm_contact[k];
      c.seen_points[k] = static_cast<int>(
          ((view.rowwise() - true_contact.transpose()).rowwise().squaredNorm().array() <= kSeenRadius * kSeenRadius)
              .count());
      c.contact_error_m[k] = (*grasps[k].second * r.palm_contact[k] - true_contact).norm();
      c.grasp_error_in_hand_m[k] =
          grasps[k].first->linear().transpose() * (grasps[k].second->translation() - grasps[k].first->translation());
    }
    c.chamfer_m = chamfer(r.shape_base, obs.full_base);
    c.object_error_m = (r.T_base_object.translation() - obs.T_base_object.translation()).norm();
    c.object_error_rad = Eigen::AngleAxisd(r.T_base_object.linear().transpose() * obs.T_base_object.linear()).angle();
    out.push_back(c);
  }
  if (!baseline) return;
  // Plain non-rigid CPD of the canonical cloud onto the partial view (initial object frame).
  const Eigen::MatrixXd observed_object = transformed(T_initial.inverse(), obs.partial_base);
  const shape::NonRigidCpdResult cpd = shape::nonRigidCpd(observed_object, model.canonical);
  Case c;
  c.group = prefix + "baseline_cpd_partial";
  c.instance = o.name;
  c.status = cpd.ok() ? shape::toString(cpd.status) : cpd.reason;
  c.time_s = cpd.seconds;
  if (cpd.ok()) {
    const auto it = std::find(model.training_instances.begin(), model.training_instances.end(), model.canonical_instance);
    const auto canonical = static_cast<size_t>(it - model.training_instances.begin());
    const shape::AnchoredGrasp& g = model.canonical_grasps[canonical];
    c.variant_correct = model.grasp_variants[canonical] == trainingInstance(o, {}).grasp_variant;
    const shape::ControlPoses warped = shape::handPoses(shape::warpGrasp(cpd.field, g, model.rotation_radius));
    std::tie(c.error_m, c.error_rad) = poseErrors(moved(T_initial, warped), truth);
    std::tie(c.grasp_error_m, c.grasp_error_rad) = poseErrors(moved(T_initial, warped), truth, true);
    std::tie(c.along_bar_m, c.across_bar_m) = alongAcrossErrors(moved(T_initial, warped), truth);
    c.chamfer_m = chamfer(transformed(T_initial, cpd.moved), obs.full_base);
  } else {
    c.error_m = c.error_rad = c.chamfer_m = c.grasp_error_m = c.grasp_error_rad = std::nan("");
    c.along_bar_m = c.across_bar_m = std::nan("");
  }
  out.push_back(c);
}

// A real mesh has no ground-truth grasps: its rows give the reconstruction's chamfer, the time,
// how far the partial view's control poses are from the full view's (the view's effect alone),
// and how often each hand's bar was refined across and along.
struct RealCase {
  std::string mesh;
  double full_time_s = 0.0, partial_time_s = 0.0, full_chamfer_m = 0.0, partial_chamfer_m = 0.0;
  double disagreement_m = 0.0, disagreement_rad = 0.0;
  int bars_across = 0, bars_along = 0;  // of the two hands, partial view
  std::string variant;
};

RealCase evaluateReal(const shape::ShapeSpaceModel& model, const std::string& mesh, const Observation& obs, double yaw_error,
                      const shape::RegistrationOptions& options) {
  Eigen::Isometry3d T_initial = obs.T_base_object;
  T_initial.linear() = T_initial.linear() * Eigen::AngleAxisd(yaw_error, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const shape::RegistrationResult full = shape::registerView(model, obs.full_base, T_initial, options);
  const shape::RegistrationResult partial = shape::registerView(model, obs.partial_base, T_initial, options, obs.evidence);
  RealCase c;
  c.mesh = mesh;
  c.full_time_s = full.seconds;
  c.partial_time_s = partial.seconds;
  c.full_chamfer_m = chamfer(full.shape_base, obs.full_base);
  c.partial_chamfer_m = chamfer(partial.shape_base, obs.full_base);
  std::tie(c.disagreement_m, c.disagreement_rad) = poseErrors(partial.grasp_base, full.grasp_base);
  for (const shape::BarRefinement* b : {&partial.left_bar, &partial.right_bar}) {
    c.bars_across += b->refined() ? 1 : 0;
    c.bars_along += b->movedAlong() ? 1 : 0;
  }
  c.variant = partial.grasp_variant;
  return c;
}

// The cases by a key, in the key's order.
template <class T, class Key>
std::map<std::string, std::vector<const T*>> groupBy(const std::vector<T>& cases, Key key) {
  std::map<std::string, std::vector<const T*>> groups;
  for (const T& c : cases) groups[key(c)].push_back(&c);
  return groups;
}

// One field of every case.
template <class T>
std::vector<double> column(const std::vector<const T*>& list, double T::*field) {
  std::vector<double> v;
  for (const T* c : list) v.push_back(c->*field);
  return v;
}

nlohmann::json summariseReal(const std::vector<RealCase>& cases) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, list] : groupBy(cases, [](const RealCase& c) { return c.mesh; })) {
    const auto tf = column(list, &RealCase::full_time_s), tp = column(list, &RealCase::partial_time_s);
    const auto cf = column(list, &RealCase::full_chamfer_m), cp = column(list, &RealCase::partial_chamfer_m);
    const auto dm = column(list, &RealCase::disagreement_m), dr = column(list, &RealCase::disagreement_rad);
    int across = 0, along = 0;
    for (const RealCase* c : list) {
      across += c->bars_across;
      along += c->bars_along;
    }
    const double hands = 2.0 * static_cast<double>(list.size());
    out[name] = {{"n", list.size()},
                 {"full", {{"time_s", {{"median", percentile(tf, 0.5)}}}, {"chamfer_m", {{"median", percentile(cf, 0.5)}}}}},
                 {"partial", {{"time_s", {{"median", percentile(tp, 0.5)}, {"p95", percentile(tp, 0.95)}}},
                              {"chamfer_m", {{"median", percentile(cp, 0.5)}}}}},
                 {"partial_vs_full_control_poses_m", {{"median", percentile(dm, 0.5)}, {"max", percentile(dm, 1.0)}}},
                 {"partial_vs_full_control_poses_rad", {{"median", percentile(dr, 0.5)}, {"max", percentile(dr, 1.0)}}},
                 {"bars_refined_across", across / hands},
                 {"bars_moved_along", along / hands}};
    std::printf("%-28s %4zu partial %.3f s, chamfer full %.1f / partial %.1f mm, partial vs full %.1f mm / %.3f rad, "
                "bars across %.0f%% along %.0f%%\n",
                ("real " + name).c_str(), list.size(), percentile(tp, 0.5), 1e3 * percentile(cf, 0.5),
                1e3 * percentile(cp, 0.5), 1e3 * percentile(dm, 0.5), percentile(dr, 0.5), 100.0 * across / hands,
                100.0 * along / hands);
  }
  return out;
}

nlohmann::json summarise(const std::vector<Case>& cases) {
  nlohmann::json s = nlohmann::json::object();
  // Every group, and its partial views split by whether they show the part each hand takes.
  std::vector<Case> split;
  for (const Case& c : cases)
    if (c.group.size() >= 7 && c.group.compare(c.group.size() - 7, 7, "partial") == 0 && c.group.find("baseline") == std::string::npos) {
      split.push_back(c);
      split.back().group += "/" + visibility(c);
    }
  std::vector<Case> all = cases;
  all.insert(all.end(), split.begin(), split.end());
  for (const auto& [name, list] : groupBy(all, [](const Case& c) { return c.group; })) {
    const auto t = column(list, &Case::time_s), em = column(list, &Case::error_m), er = column(list, &Case::error_rad);
    const auto ch = column(list, &Case::chamfer_m), gm = column(list, &Case::grasp_error_m);
    const auto gr = column(list, &Case::grasp_error_rad), al = column(list, &Case::along_bar_m);
    const auto ac = column(list, &Case::across_bar_m);
    int within = 0, variant_correct = 0;
    for (const Case* c : list) {
      variant_correct += c->variant_correct ? 1 : 0;
      within += (c->error_m <= 0.01 && c->error_rad <= 0.1) ? 1 : 0;
    }
    s[name] = {{"n", list.size()},
               {"time_s", {{"median", percentile(t, 0.5)}, {"p95", percentile(t, 0.95)}}},
               {"control_pose_error_m", {{"median", percentile(em, 0.5)}, {"p90", percentile(em, 0.9)}}},
               {"control_pose_error_rad", {{"median", percentile(er, 0.5)}, {"p90", percentile(er, 0.9)}}},
               {"chamfer_m", {{"median", percentile(ch, 0.5)}}},
               {"grasp_only_error_m", {{"median", percentile(gm, 0.5)}, {"p90", percentile(gm, 0.9)}}},
               {"grasp_only_error_rad", {{"median", percentile(gr, 0.5)}, {"p90", percentile(gr, 0.9)}}},
               {"grasp_along_bar_m", {{"median", percentile(al, 0.5)}, {"p90", percentile(al, 0.9)}}},
               {"grasp_across_bar_m", {{"median", percentile(ac, 0.5)}, {"p90", percentile(ac, 0.9)}}},
               {"within_1cm_0.1rad", static_cast<double>(within) / static_cast<double>(list.size())},
               {"grasp_variant_correct", static_cast<double>(variant_correct) / static_cast<double>(list.size())}};
  }
  return s;
}

std::vector<shape::TrainingInstance> trainingSet(const std::vector<objects::ObjectInstance>& instances,
                                                 const std::vector<Eigen::MatrixXd>& clouds,
                                                 const std::vector<size_t>& indices) {
  std::vector<shape::TrainingInstance> set;
  for (const size_t i : indices) set.push_back(trainingInstance(instances[i], clouds[i]));
  return set;
}

}  // namespace

Runner setupBenchGraspTransfer(CLI::App& app) {
  auto a = std::make_shared<Args>();
  std::vector<std::string> names;
  for (const auto& c : objects::categories()) names.push_back(c.name);
  app.add_option("--category", a->category, "Object category")->check(CLI::IsMember(names));
  app.add_option("--json", a->json, "Write cases and summary as JSON to this file");
  app.add_option("--yaw-noise", a->yaw_noise, "rad, uniform noise on the initial yaw")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", a->seed, "Seed of the yaw noise and the Kinect noise");
  app.add_option("--folds", a->folds, "Cross-validation folds to run (0: all)")->check(CLI::NonNegativeNumber);
  app.add_flag("!--no-baseline", a->baseline, "Skip the CPD-only baseline");
  app.add_flag("!--no-bar-along", a->registration.bars.along, "Ablation: do not move the hands along their bars");
  app.add_flag("!--no-bar-tilt", a->registration.bars.tilt, "Ablation: do not turn the hands onto their bars' direction");
  app.add_option("--free-space-weight", a->registration.free_space_weight,
                 "Pull of the partial views' seen-through model points towards what the Kinect did not show empty (0: off)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--unseen-weight", a->registration.unseen_weight,
                 "Pull of the partial views' model onto the sight lines of the object's pixels without depth (0: off)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--train-count", a->train_count, "Training instances of the family (default: the category's, as train shape-space)")
      ->check(CLI::Range(3, 1000));
  app.add_option("--variance-fraction", a->variance_fraction, "Share of the variance the latent space keeps")
      ->check(CLI::Range(0.5, 1.0));
  app.add_option("--regression-ridge", a->regression_ridge, "Ridge on the grasp regression's slopes (as train shape-space)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--canonical-choice", a->canonical_choice, "symmetric_chamfer | coverage (default: the category's, as train shape-space)")
      ->check(CLI::IsMember({"symmetric_chamfer", "coverage"}));
  app.add_flag("--test-only", a->test_only, "Only the test split (no cross-validation)");
  app.add_option("--scenario", a->scenario,
                 "Take the views where this pick scenario puts its objects (x, y, yaws, table, Kinect); "
                 "default: x 0.9 on the 0.80 m table, eight yaws round the circle (a ring of view directions)")
      ->check(CLI::ExistingFile);
  app.add_option("--assets", a->assets, "Real meshes: ASSETS/objects/... (rows skipped when absent)");
  app.add_option("--views-dir", a->views_dir,
                 "Write every partial view (base frame) to DIR/<instance>_<view>.pcd, to look at what the Kinect saw");
  app.add_option("--views-per-instance", a->views_per_instance, "Partial views of each held-out instance (yaws cycled)")
      ->check(CLI::PositiveNumber);
  app.add_option("--real-views", a->real_views, "Views per real mesh, yaws cycled (0: none)")->check(CLI::NonNegativeNumber);
  return [a]() {
    const auto& category = objects::category(a->category);
    a->registration = pipeline::forCategory(a->registration, a->category);
    objects::GenerateOptions gen;
    gen.train_count = a->train_count > 0 ? a->train_count : category.shape_space_instances;
    const auto train = objects::generateSplit(category, gen, objects::Split::kTrain);
    const auto test = objects::generateSplit(category, gen, objects::Split::kTest);
    auto fullClouds = [](const std::vector<objects::ObjectInstance>& list) {
      std::vector<Eigen::MatrixXd> out;
      for (const auto& o : list) out.push_back(toMatrix(objects::fullCloud(o.surface)));
      return out;
    };
    const auto train_clouds = fullClouds(train), test_clouds = fullClouds(test);
    std::mt19937 rng(a->seed);
    std::uniform_real_distribution<double> yaw_error(-a->yaw_noise, a->yaw_noise);
    const ViewPlacement place = placementOf(*a);
    int view_index = 0;
    std::vector<Case> cases;
    nlohmann::json training = nlohmann::json::array();

    auto run = [&](const std::vector<size_t>& train_idx, const std::vector<objects::ObjectInstance>& held,
                   const std::vector<Eigen::MatrixXd>& held_clouds, const std::vector<size_t>& held_idx,
                   const std::string& prefix) -> shape::ShapeSpaceModel {
      shape::ShapeSpaceOptions options;
      options.variance_fraction = a->variance_fraction;
      options.regression_ridge = a->regression_ridge;
      options.canonical_choice = shape::canonicalChoiceFromString(
          a->canonical_choice.empty() ? category.shape_space_canonical : a->canonical_choice);
      const shape::TrainResult tr = shape::trainShapeSpace(a->category, trainingSet(train, train_clouds, train_idx), options);
      if (!tr.ok()) throw std::runtime_error("bench grasp-transfer: training failed: " + tr.reason);
      training.push_back({{"held_out", nlohmann::json::array()}, {"seconds", tr.seconds},
                          {"latent_dimension", tr.model.latentDimension()}, {"canonical", tr.model.canonical_instance},
                          {"inverse_error_m_max", *std::max_element(tr.inverse_error_m.begin(), tr.inverse_error_m.end())},
                          {"inverse_error_rad_max", *std::max_element(tr.inverse_error_rad.begin(), tr.inverse_error_rad.end())}});
      for (const size_t i : held_idx) {
        training.back()["held_out"].push_back(held[i].name);
        for (int v = 0; v < a->views_per_instance; ++v) {
          const double yaw = place.yaws[static_cast<std::size_t>(view_index) % place.yaws.size()];
          const Observation obs = observe(held[i], held_clouds[i], place, yaw, a->seed + static_cast<unsigned>(view_index));
          if (!a->views_dir.empty()) writeView(a->views_dir, held[i].name + "_" + std::to_string(view_index), obs.partial_base);
          ++view_index;
          evaluate(tr.model, held[i], obs, yaw_error(rng), prefix, a->baseline, a->registration, cases);
          const Case& c = cases[cases.size() - (a->baseline ? 2 : 1)];  // the partial registration
          spdlog::info("{} {}: partial view {:.3f} s, control poses {:.1f} mm / {:.3f} rad (grasps {:.1f} mm / {:.3f} "
                       "rad; along the bars {:.1f} mm, across {:.1f} mm; turned about palm x/y/z {:.3f}/{:.3f}/{:.3f} rad), chamfer {:.1f} mm, object pose {:.1f} mm / {:.3f} rad; {}",
                       prefix, held[i].name, c.time_s, 1e3 * c.error_m, c.error_rad, 1e3 * c.grasp_error_m,
                       c.grasp_error_rad, 1e3 * c.along_bar_m, 1e3 * c.across_bar_m, c.rotation_axes.x(), c.rotation_axes.y(), c.rotation_axes.z(), 1e3 * c.chamfer_m, 1e3 * c.object_error_m, c.object_error_rad, c.bars);
        }
      }
      return tr.model;
    };

    const size_t n = train.size();
    const size_t folds = a->test_only ? 0 : a->folds > 0 ? std::min(static_cast<size_t>(a->folds), n / 2) : n / 2;
    for (size_t f = 0; f < folds; ++f) {
      std::vector<size_t> train_idx, held_idx = {2 * f, 2 * f + 1};
      for (size_t i = 0; i < n; ++i)
        if (i != 2 * f && i != 2 * f + 1) train_idx.push_back(i);
      run(train_idx, train, train_clouds, held_idx, "");
    }
    std::vector<size_t> all(n), test_idx(test.size());
    for (size_t i = 0; i < n; ++i) all[i] = i;
    for (size_t i = 0; i < test.size(); ++i) test_idx[i] = i;
    const shape::ShapeSpaceModel model = run(all, test, test_clouds, test_idx, "test_");

    // The real meshes of the category, against the model of the whole training split.
    std::vector<RealCase> real_cases;
    const std::filesystem::path dir = std::filesystem::path(a->assets) / "objects";
    if (a->real_views > 0 && std::filesystem::is_directory(dir)) {
      for (const RealMesh& m : realMeshes()) {
        const std::filesystem::path file = dir / m.file;
        if (m.category != a->category || !std::filesystem::exists(file)) continue;
        const objects::ObjectInstance o = importRealMesh(m, file.string());
        const Eigen::MatrixXd cloud = toMatrix(objects::fullCloud(o.surface));
        for (int v = 0; v < a->real_views; ++v) {
          const double yaw = place.yaws[static_cast<std::size_t>(v) % place.yaws.size()];
          const Observation obs = observe(o, cloud, place, yaw, a->seed + static_cast<unsigned>(view_index++));
          real_cases.push_back(evaluateReal(model, o.name, obs, yaw_error(rng), a->registration));
        }
      }
    } else if (a->real_views > 0) {
      spdlog::info("no real meshes ({} absent): skipped", dir.string());
    }

    const nlohmann::json summary = summarise(cases);
    std::printf("%-28s %4s %10s %10s %12s %12s %12s %12s %11s %8s %14s %7s\n", "group", "n", "median s", "p95 s", "pose mm med",
                "pose mm p90", "pose rad med", "pose rad p90", "chamfer mm", "<=1cm", "grasps mm/rad", "variant");
    for (const auto& [name, s] : summary.items()) {
      std::printf("%-28s %4d %10.3f %10.3f %12.1f %12.1f %12.3f %12.3f %11.1f %7.0f%% %7.1f/%.3f %6.0f%%\n", name.c_str(),
                  s["n"].get<int>(), s["time_s"]["median"].get<double>(), s["time_s"]["p95"].get<double>(),
                  1e3 * s["control_pose_error_m"]["median"].get<double>(), 1e3 * s["control_pose_error_m"]["p90"].get<double>(),
                  s["control_pose_error_rad"]["median"].get<double>(), s["control_pose_error_rad"]["p90"].get<double>(),
                  1e3 * s["chamfer_m"]["median"].get<double>(), 100.0 * s["within_1cm_0.1rad"].get<double>(),
                  1e3 * s["grasp_only_error_m"]["median"].get<double>(), s["grasp_only_error_rad"]["median"].get<double>(),
                  100.0 * s["grasp_variant_correct"].get<double>());
    }
    const nlohmann::json real_summary = summariseReal(real_cases);
    if (!a->json.empty()) {
      nlohmann::json real_list = nlohmann::json::array();
      for (const auto& c : real_cases)
        real_list.push_back({{"mesh", c.mesh}, {"variant", c.variant}, {"full_time_s", c.full_time_s},
                             {"partial_time_s", c.partial_time_s}, {"full_chamfer_m", c.full_chamfer_m},
                             {"partial_chamfer_m", c.partial_chamfer_m}, {"partial_vs_full_m", c.disagreement_m},
                             {"partial_vs_full_rad", c.disagreement_rad}, {"bars_across", c.bars_across},
                             {"bars_along", c.bars_along}});
      nlohmann::json list = nlohmann::json::array();
      for (const auto& c : cases)
        list.push_back({{"group", c.group}, {"instance", c.instance}, {"status", c.status}, {"variant_correct", c.variant_correct}, {"time_s", c.time_s},
                        {"control_pose_error_m", c.error_m}, {"control_pose_error_rad", c.error_rad},
                        {"chamfer_m", c.chamfer_m}, {"grasp_only_error_m", c.grasp_error_m},
                        {"grasp_only_error_rad", c.grasp_error_rad}, {"grasp_along_bar_m", c.along_bar_m},
                        {"grasp_across_bar_m", c.across_bar_m}, {"bars", c.bars},
                        {"seen_points_about_true_contact", {c.seen_points[0], c.seen_points[1]}},
                        {"contact_error_m", {c.contact_error_m[0], c.contact_error_m[1]}},
                        {"grasp_error_in_hand_m", {{c.grasp_error_in_hand_m[0].x(), c.grasp_error_in_hand_m[0].y(), c.grasp_error_in_hand_m[0].z()},
                                                   {c.grasp_error_in_hand_m[1].x(), c.grasp_error_in_hand_m[1].y(), c.grasp_error_in_hand_m[1].z()}}},
                        {"grasp_rotation_error_about_palm_xyz_rad", {c.rotation_axes.x(), c.rotation_axes.y(), c.rotation_axes.z()}}, {"object_pose_error_m", c.object_error_m},
                        {"object_pose_error_rad", c.object_error_rad}});
      writeResult(a->json, {{"category", a->category}, {"scenario", a->scenario}, {"yaw_noise_rad", a->yaw_noise}, {"seed", a->seed},
                          {"free_space_weight", a->registration.free_space_weight},
                          {"unseen_weight", a->registration.unseen_weight},
                          {"training", training}, {"summary", summary}, {"cases", list},
                          {"real_meshes", {{"summary", real_summary}, {"cases", real_list}}}});
    }
    return 0;
  };
}

}  // namespace dualpick::eval
