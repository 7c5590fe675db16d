// dualpick bench perception: the perception stage on held-out scenes: test-split instances
// (never seen in training), scene seeds from another range than make-data's (fresh backgrounds,
// distractors, lights, Kinect noise), one libtorch thread. Per frame: segmentation IoU of the
// target's class, the dominant object (found = a region of the category whose pixels are mostly
// the target's), the object cloud and the initial pose against the true pose (origin distance,
// yaw about the table normal). Baseline in the same run: the pose from the TRUE labels (oracle
// segmentation), so that pose and segmentation errors can be told apart; segmentation time is
// also given as a ratio to the seed's 0.72 s (D6.4, real robot). Real meshes under
// ../shared/assets/objects/ (when present) are imported, rendered the same way and reported as
// their own rows. With --scenario the scenes are drawn where that pick scenario puts its objects
// (its instances, world and placement region), so perception is measured where the robot works.
#include <spdlog/spdlog.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <utility>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/scenario.h"
#include "commands/trial_world.h"
#include "dualpick/core/objects/convex_decomposition.h"
#include "dualpick/core/perception/dominant_object.h"
#include "dualpick/core/perception/object_cloud.h"
#include "dualpick/core/perception/perception_options.h"
#include "dualpick/core/perception/pose_estimation.h"
#include "dualpick/core/perception/segmenter.h"
#include "dualpick/sim/scene_generator.h"

namespace dualpick::eval {

std::vector<objects::ObjectInstance> sceneTargets(objects::Split split, unsigned long long family_seed);
sim::GeneratedScene drawScene(const sim::SceneGenerator& generator, unsigned long long seed, int index);

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr double kSeedSegmentationSeconds = 0.72;  // D6.4 / Humanoids 2018, real robot
constexpr double kFoundPurity = 0.5;  // a found region: at least this fraction of it is the target

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the calling thread: what one core spends, however loaded the machine is.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double yawOf(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x = T.linear().col(0);
  return std::atan2(x.y(), x.x());
}

double wrapped(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return std::abs(a - kPi);
}

struct FrameDetail {
  std::string instance, category;
  double iou = 0.0, region_iou = 0.0, pose_m = -1.0, yaw_rad = -1.0, oracle_pose_m = -1.0, oracle_yaw_rad = -1.0;
  double view_residual_m = 0.0;
  double axes_pose_m = -1.0, axes_yaw_rad = -1.0;  // the principal-axes pose before the template fit
  double seg_s = -1.0, cloud_s = -1.0, pose_s = -1.0;  // stage times; -1: the stage did not run
};

// The category's template (its shape space's canonical cloud, object frame) for the pose fit.
using Templates = std::map<std::string, Eigen::MatrixXd>;

struct Row {
  std::string name;
  std::vector<FrameDetail> details;
  std::vector<double> cpu_seg;  // thread CPU time of segmentation (one libtorch thread: all of it)
  std::map<std::string, std::vector<double>> iou;  // per category
  std::map<std::string, std::vector<double>> region_iou;  // per category: the dominant region's
  int frames = 0, found = 0;
  std::vector<double> pose_m, yaw_rad, oracle_pose_m, oracle_yaw_rad, view_residual_m, axes_pose_m, axes_yaw_rad;
  std::vector<double> t_seg, t_cloud, t_pose;
};

void runFrame(const perception::Segmenter& segmenter, const Templates& templates,
              const perception::PerceptionOptions& po, const perception::LabelledFrame& s, Row& row) {
  const std::string& category = s.truth.category;
  const std::uint8_t label = perception::labelOf(category);
  ++row.frames;
  Clock::time_point t0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  const perception::SegmentationResult seg = segmenter.segment(s.frame);
  row.cpu_seg.push_back(threadCpuSeconds() - cpu0);
  row.t_seg.push_back(seconds(t0));
  FrameDetail detail;
  detail.seg_s = row.t_seg.back();
  detail.instance = s.truth.instance;
  detail.category = category;
  if (!seg.ok()) throw std::runtime_error("bench perception: segmentation failed: " + seg.reason);
  row.iou[category].push_back(perception::classIou(seg.labels, s.labels, label));
  detail.iou = row.iou[category].back();
  perception::PoseEstimationOptions pose_options = po.pose;
  pose_options.camera_base = s.frame.T_base_camera.translation();
  const Eigen::Isometry3d& truth = s.truth.T_base_object;
  auto pose = [&](const perception::LabelImage& labels, bool timed) -> std::optional<perception::PoseEstimate> {
    Clock::time_point t = Clock::now();
    const perception::ObjectMask mask = perception::findDominantObject(labels, s.frame, category, po.dominant);
    if (!mask.ok()) return std::nullopt;
    if (timed) {
      int target = 0, both = 0, either = 0;
      for (size_t i = 0; i < mask.mask.size(); ++i) {
        target += mask.mask[i] && s.labels.labels[i] == label;
        both += mask.region[i] && s.labels.labels[i] == label;
        either += mask.region[i] || s.labels.labels[i] == label;
      }
      detail.region_iou = either ? static_cast<double>(both) / either : 0.0;
      if (target < kFoundPurity * mask.pixels) return std::nullopt;
    }
    const perception::ObjectCloudResult cloud = perception::objectCloud(s.frame, mask, po.cloud);
    if (timed) row.t_cloud.push_back(detail.cloud_s = seconds(t));
    if (!cloud.ok()) return std::nullopt;
    t = Clock::now();
    perception::PoseEstimationOptions frame_pose_options = pose_options;
    frame_pose_options.support_height = cloud.support_height;
    perception::PoseEstimate p = perception::estimatePose(cloud.points_base, category, frame_pose_options);
    if (!p.ok()) return std::nullopt;
    if (timed) {
      detail.axes_pose_m = (p.T_base_object.translation() - truth.translation()).norm();
      detail.axes_yaw_rad = wrapped(yawOf(p.T_base_object) - yawOf(truth));
    }
    const perception::TemplateYawResult fit =
        perception::fitTemplateYaw(cloud.points_base, templates.at(category), p.T_base_object, po.template_yaw);
    if (timed) row.t_pose.push_back(detail.pose_s = seconds(t));
    if (!fit.ok()) return std::nullopt;
    p.T_base_object = fit.T_base_object;
    return p;
  };
  if (const auto p = pose(seg.labels, true)) {
    ++row.found;
    row.pose_m.push_back((p->T_base_object.translation() - truth.translation()).norm());
    row.yaw_rad.push_back(wrapped(yawOf(p->T_base_object) - yawOf(truth)));
    detail.pose_m = row.pose_m.back();
    detail.yaw_rad = row.yaw_rad.back();
    row.axes_pose_m.push_back(detail.axes_pose_m);
    row.axes_yaw_rad.push_back(detail.axes_yaw_rad);
  }
  row.region_iou[category].push_back(detail.region_iou);
  if (const auto p = pose(s.labels, false)) {
    row.oracle_pose_m.push_back((p->T_base_object.translation() - truth.translation()).norm());
    row.oracle_yaw_rad.push_back(wrapped(yawOf(p->T_base_object) - yawOf(truth)));
    // How far the estimate's origin is short of the truth along the horizontal view direction
    // (to calibrate the view offsets of the pose priors).
    Eigen::Vector3d view = truth.translation() - s.frame.T_base_camera.translation();
    view.z() = 0.0;
    row.view_residual_m.push_back((truth.translation() - p->T_base_object.translation()).dot(view.normalized()));
    detail.oracle_pose_m = row.oracle_pose_m.back();
    detail.oracle_yaw_rad = row.oracle_yaw_rad.back();
    detail.view_residual_m = row.view_residual_m.back();
  }
  row.details.push_back(detail);
}

nlohmann::json stats(const std::vector<double>& v) {
  return {{"median", percentile(v, 0.5)}, {"p90", percentile(v, 0.9)}, {"n", v.size()}};
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

constexpr double kFlip = 2.5;  // rad: a yaw error this large is the sign ambiguity

double flipRate(const std::vector<double>& yaw) {
  int n = 0;
  for (double y : yaw) n += y > kFlip;
  return yaw.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(yaw.size());
}

nlohmann::json report(const Row& r);

// The rows of one category of a row.
std::vector<Row> byCategory(const Row& r) {
  std::map<std::string, Row> rows;
  for (const FrameDetail& d : r.details) {
    const std::string& category = d.category;
    Row& c = rows[category];
    c.name = r.name + "/" + category;
    ++c.frames;
    c.iou[category].push_back(d.iou);
    c.region_iou[category].push_back(d.region_iou);
    for (const auto& [time, list] : {std::make_pair(d.seg_s, &c.t_seg), std::make_pair(d.cloud_s, &c.t_cloud),
                                     std::make_pair(d.pose_s, &c.t_pose)})
      if (time >= 0.0) list->push_back(time);
    if (d.pose_m >= 0) {
      c.pose_m.push_back(d.pose_m), c.yaw_rad.push_back(d.yaw_rad), ++c.found;
      c.axes_pose_m.push_back(d.axes_pose_m), c.axes_yaw_rad.push_back(d.axes_yaw_rad);
    }
    if (d.oracle_pose_m >= 0) {
      c.oracle_pose_m.push_back(d.oracle_pose_m);
      c.oracle_yaw_rad.push_back(d.oracle_yaw_rad);
      c.view_residual_m.push_back(d.view_residual_m);
    }
  }
  std::vector<Row> out;
  for (auto& [name, c] : rows) out.push_back(c);
  return out;
}

nlohmann::json report(const Row& r) {
  nlohmann::json iou = nlohmann::json::object();
  for (const auto& [c, v] : r.iou) iou[c] = mean(v);
  nlohmann::json region_iou = nlohmann::json::object();
  for (const auto& [c, v] : r.region_iou) region_iou[c] = mean(v);
  return {{"name", r.name},
          {"frames", r.frames},
          {"iou", iou},
          {"iou_dominant_region", region_iou},
          {"detection_rate", r.frames ? static_cast<double>(r.found) / r.frames : 0.0},
          {"pose_error_m", stats(r.pose_m)},
          {"yaw_error_rad", stats(r.yaw_rad)},
          {"oracle_labels", {{"pose_error_m", stats(r.oracle_pose_m)}, {"yaw_error_rad", stats(r.oracle_yaw_rad)},
                             {"view_residual_m_mean", mean(r.view_residual_m)}}},
          {"yaw_flip_rate", flipRate(r.yaw_rad)},
          {"principal_axes_baseline", {{"pose_error_m", stats(r.axes_pose_m)}, {"yaw_error_rad", stats(r.axes_yaw_rad)},
                                       {"yaw_flip_rate", flipRate(r.axes_yaw_rad)}}},
          {"segmentation_cpu_ms", 1000.0 * percentile(r.cpu_seg, 0.5)},
          {"times_ms", {{"segmentation", 1000.0 * percentile(r.t_seg, 0.5)},
                        {"cloud", 1000.0 * percentile(r.t_cloud, 0.5)},
                        {"pose", 1000.0 * percentile(r.t_pose, 0.5)}}}};
}

void print(const Row& r) {
  std::string iou;
  for (const auto& [c, v] : r.iou) iou += fmt::format(" {} {:.3f} (dominant region {:.3f})", c, mean(v), mean(r.region_iou.at(c)));
  spdlog::info("{}: {} frames, IoU{}, detection {:.1f} %, pose error median {:.1f} mm p90 {:.1f} mm, yaw median {:.3f} "
               "p90 {:.3f} rad, flips {:.0f} % (principal axes alone: {:.1f} mm, yaw {:.3f} rad, flips {:.0f} %); "
               "oracle labels: pose {:.1f} mm, yaw {:.3f} rad, view residual {:+.1f} mm",
               r.name, r.frames, iou, r.frames ? 100.0 * r.found / r.frames : 0.0, 1000 * percentile(r.pose_m, 0.5),
               1000 * percentile(r.pose_m, 0.9), percentile(r.yaw_rad, 0.5), percentile(r.yaw_rad, 0.9),
               100 * flipRate(r.yaw_rad), 1000 * percentile(r.axes_pose_m, 0.5), percentile(r.axes_yaw_rad, 0.5),
               100 * flipRate(r.axes_yaw_rad), 1000 * percentile(r.oracle_pose_m, 0.5), percentile(r.oracle_yaw_rad, 0.5),
               1000 * mean(r.view_residual_m));
  const double seg = percentile(r.t_seg, 0.5);
  spdlog::info("{}: times (median) segmentation {:.1f} ms ({:.3f} x the seed's 720 ms), cloud {:.1f} ms, pose {:.2f} ms",
               r.name, 1000 * seg, seg / kSeedSegmentationSeconds, 1000 * percentile(r.t_cloud, 0.5),
               1000 * percentile(r.t_pose, 0.5));
}

}  // namespace

Runner setupBenchPerception(CLI::App& app) {
  struct Args {
    int frames = 100, real_frames = 10;
    std::string json, weights, sim, scenario, assets = DUALPICK_ASSETS_DIR;
    unsigned long long seed = 1000000000ULL, family_seed = 2018;
    perception::PerceptionOptions options;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--frames", a->frames, "Held-out scenes (test-split instances)")->check(CLI::Range(1, 100000));
  app.add_option("--real-frames", a->real_frames, "Scenes per real mesh (0: none)")->check(CLI::Range(0, 10000));
  app.add_option("--json", a->json, "Write the results here");
  app.add_option("--weights", a->weights, "Segmentation weights (default: the committed ones)");
  app.add_option("--seed", a->seed, "Scene i is drawn with seed + i (make-data's default range starts at 1)");
  app.add_option("--sim", a->sim, "SimOptions YAML (world, Kinect)");
  app.add_option("--assets", a->assets, "Real meshes: ASSETS/objects/...");
  app.add_option("--scenario", a->scenario,
                 "Draw the scenes as this pick scenario places its objects: its instances, world and placement "
                 "region (or its x, y and the range of its yaws)")
      ->check(CLI::ExistingFile);
  return [a]() {
    perception::setThreads(1);
    const std::string weights =
        a->weights.empty() ? sim::resolveModelPath(a->options.weights) : a->weights;
    const perception::Segmenter segmenter = perception::Segmenter::load(weights);
    Templates templates;
    for (const char* category : {"watering_can", "drill"})
      templates[category] = shape::loadShapeSpace(std::string(DUALPICK_SOURCE_DIR) + "/models/shape_spaces/" + category + ".json").canonical;
    sim::SceneGeneratorOptions options;
    std::vector<objects::ObjectInstance> targets;
    Row row;
    if (a->scenario.empty()) {
      options.sim = simOptionsFrom(a->sim);
      targets = sceneTargets(objects::Split::kTest, a->family_seed);
      row.name = "test_split";
    } else {
      if (!a->sim.empty()) throw std::runtime_error("--sim and --scenario: the scenario names its world (sim_options)");
      const Scenario s = loadScenario(a->scenario);
      if (s.task != "pick") throw std::runtime_error("--scenario '" + a->scenario + "': not a pick scenario (task '" + s.task + "')");
      options.sim = simOptionsFrom(s.sim_options);
      targets = scenarioInstances(s, a->scenario);
      if (s.placement) {
        std::tie(options.x_min, options.x_max) = std::pair(s.placement->x[0], s.placement->x[1]);
        std::tie(options.y_min, options.y_max) = std::pair(s.placement->y[0], s.placement->y[1]);
        std::tie(options.yaw_min, options.yaw_max) = std::pair(s.placement->yaw[0], s.placement->yaw[1]);
      } else {
        options.x_min = options.x_max = s.x;
        options.y_min = options.y_max = s.y;
        const auto [lo, hi] = std::minmax_element(s.yaws.begin(), s.yaws.end());
        options.yaw_min = s.yaw_offset + (s.yaws.empty() ? 0.0 : *lo);
        options.yaw_max = s.yaw_offset + (s.yaws.empty() ? 0.0 : *hi);
      }
      row.name = "scenario " + std::filesystem::path(a->scenario).stem().string();
    }
    const Clock::time_point start = Clock::now();
    const sim::SceneGenerator generator(std::move(targets), options);
    for (int i = 0; i < a->frames; ++i) {
      const sim::GeneratedScene scene = drawScene(generator, a->seed, i);
      runFrame(segmenter, templates, a->options, scene.sample, row);
      if ((i + 1) % 20 == 0) spdlog::info("[{}/{}] {:.0f} s", i + 1, a->frames, seconds(start));
    }
    print(row);
    nlohmann::json out = report(row);
    nlohmann::json categories = nlohmann::json::array();
    for (const Row& c : byCategory(row)) {
      print(c);
      categories.push_back(report(c));
    }
    out["by_category"] = categories;
    out["scenes"] = {{"scenario", a->scenario.empty() ? nlohmann::json(nullptr) : nlohmann::json(a->scenario)},
                     {"x", {options.x_min, options.x_max}},
                     {"y", {options.y_min, options.y_max}},
                     {"yaw", {options.yaw_min, options.yaw_max}}};
    nlohmann::json details = nlohmann::json::array();
    for (const FrameDetail& d : row.details)
      details.push_back({{"instance", d.instance}, {"iou", d.iou}, {"region_iou", d.region_iou}, {"pose_m", d.pose_m}, {"yaw_rad", d.yaw_rad},
                         {"axes_pose_m", d.axes_pose_m}, {"axes_yaw_rad", d.axes_yaw_rad},
                         {"oracle_pose_m", d.oracle_pose_m}, {"oracle_yaw_rad", d.oracle_yaw_rad},
                         {"view_residual_m", d.view_residual_m}});
    out["frames_detail"] = details;
    out["weights"] = weights;
    out["threads"] = 1;
    out["seed_segmentation_ms"] = 1000.0 * kSeedSegmentationSeconds;

    nlohmann::json real = nlohmann::json::array();
    const std::filesystem::path dir = std::filesystem::path(a->assets) / "objects";
    if (a->real_frames > 0 && std::filesystem::is_directory(dir)) {
      for (const RealMesh& m : realMeshes()) {
        const std::filesystem::path file = dir / m.file;
        if (!std::filesystem::exists(file)) continue;
        const objects::ObjectInstance o = importRealMesh(m, file.string());
        const sim::SceneGenerator real_generator({o}, options);
        Row r;
        r.name = o.name;
        for (int i = 0; i < a->real_frames; ++i) runFrame(segmenter, templates, a->options, drawScene(real_generator, a->seed, i).sample, r);
        print(r);
        real.push_back(report(r));
      }
    } else {
      spdlog::info("no real meshes ({} absent or --real-frames 0): skipped", dir.string());
    }
    out["real_meshes"] = real;
    spdlog::info("bench perception: {:.0f} s", seconds(start));
    if (!a->json.empty()) {
      const std::filesystem::path parent = std::filesystem::path(a->json).parent_path();
      if (!parent.empty()) makeDirectories(parent.string());
      writeResult(a->json, out);
      spdlog::info("wrote {}", a->json);
    }
    return 0;
  };
}

}  // namespace dualpick::eval
