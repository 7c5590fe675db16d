#include "dualpick/sim/scene_generator.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>

#include "dualpick/core/perception/labels.h"
#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/mujoco_robot.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/offscreen_context.h"

namespace dualpick::sim {

const char* toString(SceneStatus status) {
  switch (status) {
    case SceneStatus::kOk: return "ok";
    case SceneStatus::kNotVisible: return "not_visible";
    case SceneStatus::kCaptureFailed: return "capture_failed";
  }
  return "unknown";
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kTargetBody = "target";
constexpr const char* kDistractorPrefix = "distractor";
constexpr const char* kSensorCamera = "kinect2";

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string rgb(const Eigen::Vector3d& c) { return num(c.x()) + " " + num(c.y()) + " " + num(c.z()); }

// A saturated or grey colour, uniformly in hue.
Eigen::Vector3d randomColour(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double h = 6.0 * u(rng), s = u(rng) < 0.2 ? 0.0 : 0.3 + 0.7 * u(rng), v = 0.25 + 0.7 * u(rng);
  const double c = v * s, x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0)), m = v - c;
  Eigen::Vector3d out;
  switch (static_cast<int>(h) % 6) {
    case 0: out = {c, x, 0}; break;
    case 1: out = {x, c, 0}; break;
    case 2: out = {0, c, x}; break;
    case 3: out = {0, x, c}; break;
    case 4: out = {x, 0, c}; break;
    default: out = {c, 0, x}; break;
  }
  return out.array() + m;
}

double horizontalRadius(const objects::ObjectInstance& o) {
  double r = 0.0;
  for (const auto& v : o.surface.vertices) r = std::max(r, v.head<2>().norm());
  return r;
}

struct SceneMjcf {
  std::string body, assets;
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
  int distractors = 0;
};

SceneMjcf sceneMjcf(const objects::ObjectInstance& target, const SceneGeneratorOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * u(rng); };
  const double table_z = o.sim.table.height;
  SceneMjcf s;

  // The target, resting on the table at a random yaw.
  const Eigen::Vector3d pos(uniform(o.x_min, o.x_max), uniform(o.y_min, o.y_max), table_z);
  const double yaw = uniform(o.yaw_min, o.yaw_max);
  s.T_world_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.T_world_object.translation() = pos - lowestCollisionPoint(target) * Eigen::Vector3d::UnitZ();
  ObjectMjcfOptions object_options;
  if (o.random_object_colour) object_options.rgba = rgb(randomColour(rng)) + " 1";
  const ObjectMjcf object = objectMjcf(target, kTargetBody, s.T_world_object, object_options);
  s.body += object.body;
  s.assets += object.assets;

  // A textured cloth on the table (visual only, 1 mm thick).
  if (u(rng) < o.cloth_probability) {
    static const char* kBuiltins[] = {"checker", "gradient", "flat"};
    const char* builtin = kBuiltins[std::uniform_int_distribution<int>(0, 2)(rng)];
    const bool noisy = u(rng) < 0.5;
    s.assets += "    <texture name=\"cloth_tex\" type=\"2d\" builtin=\"" + std::string(builtin) + "\" rgb1=\"" +
                rgb(randomColour(rng)) + "\" rgb2=\"" + rgb(randomColour(rng)) + "\" width=\"64\" height=\"64\"" +
                (noisy ? " mark=\"random\" random=\"" + num(uniform(0.02, 0.2)) + "\" markrgb=\"" +
                             rgb(randomColour(rng)) + "\""
                       : std::string()) +
                "/>\n    <material name=\"cloth_mat\" texture=\"cloth_tex\" texrepeat=\"" + num(uniform(1, 12)) + " " +
                num(uniform(1, 12)) + "\"/>\n";
    const double cx = uniform(0.7, 1.1), cy = uniform(-0.4, 0.4);
    s.body += "    <body name=\"cloth\" pos=\"" + num(cx) + " " + num(cy) + " " + num(table_z + 0.0005) +
              "\">\n      <geom name=\"cloth_geom\" type=\"box\" size=\"" + num(uniform(0.15, 0.45)) + " " +
              num(uniform(0.15, 0.6)) + " 0.0005\" material=\"cloth_mat\" contype=\"0\" conaffinity=\"0\"/>\n" +
              "    </body>\n";
  }

  // Primitive distractors around the target, clear of it.
  const int n = std::uniform_int_distribution<int>(0, std::max(0, o.max_distractors))(rng);
  const double target_radius = horizontalRadius(target);
  static const char* kTypes[] = {"box", "cylinder", "sphere", "ellipsoid", "capsule"};
  for (int k = 0, tries = 0; k < n && tries < 50; ++tries) {
    const std::string type = kTypes[std::uniform_int_distribution<int>(0, 4)(rng)];
    const Eigen::Vector3d half(uniform(0.015, 0.07), uniform(0.015, 0.07), uniform(0.015, 0.09));
    const double radius = type == "box" ? half.head<2>().norm() : half.x();
    const Eigen::Vector2d p(uniform(o.x_min - 0.15, o.x_max + 0.2), uniform(o.y_min - 0.25, o.y_max + 0.25));
    if ((p - pos.head<2>()).norm() < target_radius + radius + o.distractor_clearance) continue;
    std::string size, z;
    if (type == "box") size = rgb(half), z = num(table_z + half.z());
    else if (type == "cylinder") size = num(half.x()) + " " + num(half.z()), z = num(table_z + half.z());
    else if (type == "sphere") size = num(half.x()), z = num(table_z + half.x());
    else if (type == "ellipsoid") size = num(half.x()) + " " + num(half.y()) + " " + num(half.z()),
                                  z = num(table_z + half.z());
    else size = num(half.x()) + " " + num(half.z()), z = num(table_z + half.x());
    const std::string name = std::string(kDistractorPrefix) + "_" + std::to_string(k);
    // Capsules lie on their side; everything else stands, turned about z.
    const std::string euler = type == "capsule" ? "1.5708 0 " + num(uniform(-kPi, kPi)) : "0 0 " + num(uniform(-kPi, kPi));
    s.body += "    <body name=\"" + name + "\" pos=\"" + num(p.x()) + " " + num(p.y()) + " " + z + "\" euler=\"" +
              euler + "\">\n      <geom name=\"" + name + "_geom\" type=\"" + type + "\" size=\"" + size +
              "\" rgba=\"" + rgb(randomColour(rng)) + " 1\" contype=\"0\" conaffinity=\"0\"/>\n    </body>\n";
    ++k;
    s.distractors = k;
  }

  // Extra point lights of random strength.
  const int lights = std::uniform_int_distribution<int>(0, std::max(0, o.extra_lights_max))(rng);
  for (int k = 0; k < lights; ++k) {
    const double g = uniform(0.1, 0.5);
    const Eigen::Vector3d tint = Eigen::Vector3d::Constant(g) + 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.body += "    <light name=\"extra_light_" + std::to_string(k) + "\" pos=\"" + num(uniform(0.0, 2.0)) + " " +
              num(uniform(-1.5, 1.5)) + " " + num(uniform(1.5, 3.0)) + "\" dir=\"0 0 -1\" directional=\"false\" " +
              "castshadow=\"false\" diffuse=\"" + rgb(tint) + "\"/>\n";
  }
  return s;
}

// Class of each model geom by the name of its body.
std::vector<std::uint8_t> geomClasses(const mjModel* m, std::uint8_t target_label) {
  std::vector<std::uint8_t> cls(static_cast<size_t>(m->ngeom), perception::kBackgroundLabel);
  const std::string target = kTargetBody, distractor = kDistractorPrefix;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    if (!body) continue;
    const std::string name = body;
    if (name == target) cls[static_cast<size_t>(g)] = target_label;
    else if (name.rfind(distractor + "_", 0) == 0) cls[static_cast<size_t>(g)] = perception::kDistractorLabel;
  }
  return cls;
}

// Renders the sensor camera with segment colours (geom ids) and maps them to classes.
perception::LabelImage renderLabels(const mjModel* model, const mjData* data, const robot::CameraIntrinsics& in,
                                    std::uint8_t target_label) {
  const int W = in.width, H = in.height;
  const std::shared_ptr<OffscreenContext> gl = OffscreenContext::thisThread();
  // Multisampling would blend id colours at edges: a shallow copy without it for the context.
  mjModel no_msaa = *model;
  no_msaa.vis.quality.offsamples = 0;
  std::vector<std::uint8_t> pixels(static_cast<size_t>(W) * static_cast<size_t>(H) * 3);
  std::vector<int> segid_class;
  {
    RenderContext ctx(&no_msaa, W, H);
    for (int g = 0; g < mjNGROUP; ++g) ctx.option().sitegroup[g] = 0;
    mjvScene& scn = ctx.scene();
    scn.flags[mjRND_SEGMENT] = 1;
    scn.flags[mjRND_IDCOLOR] = 1;
    scn.flags[mjRND_SKYBOX] = 0;
    scn.flags[mjRND_SHADOW] = 0;
    scn.flags[mjRND_REFLECTION] = 0;
    mjr_setBuffer(mjFB_OFFSCREEN, &ctx.context());
    mjvCamera cam;
    mjv_defaultCamera(&cam);
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = requireId(model, mjOBJ_CAMERA, kSensorCamera);
    mjv_updateScene(model, const_cast<mjData*>(data), &ctx.option(), nullptr, &cam, mjCAT_ALL, &scn);
    for (int eye = 0; eye < 2; ++eye) {  // the sensor's off-axis frustum (sim_kinect.h)
      mjvGLCamera& gc = scn.camera[eye];
      const double n = gc.frustum_near;
      gc.frustum_center = static_cast<float>(n * (W - 2.0 * in.cx - 1.0) / (2.0 * in.fx));
      gc.frustum_top = static_cast<float>(n * (in.cy + 0.5) / in.fy);
      gc.frustum_bottom = static_cast<float>(-n * (H - in.cy - 0.5) / in.fy);
    }
    const std::vector<std::uint8_t> geom_class = geomClasses(model, target_label);
    segid_class.assign(static_cast<size_t>(scn.ngeom) + 1, perception::kBackgroundLabel);
    for (int i = 0; i < scn.ngeom; ++i) {
      const mjvGeom& g = scn.geoms[i];
      if (g.segid < 0 || g.segid >= scn.ngeom) continue;
      if (g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.objid < model->ngeom)
        segid_class[static_cast<size_t>(g.segid)] = geom_class[static_cast<size_t>(g.objid)];
    }
    const mjrRect viewport{0, 0, W, H};
    mjr_render(viewport, &scn, &ctx.context());
    mjr_readPixels(pixels.data(), nullptr, viewport, &ctx.context());
  }
  perception::LabelImage labels;
  labels.width = W;
  labels.height = H;
  labels.labels.assign(static_cast<size_t>(W) * static_cast<size_t>(H), perception::kBackgroundLabel);
  for (int r = 0; r < H; ++r) {
    const std::uint8_t* src = pixels.data() + static_cast<size_t>(H - 1 - r) * static_cast<size_t>(W) * 3;
    for (int c = 0; c < W; ++c) {
      const int id = src[3 * c] + 256 * src[3 * c + 1] + 65536 * src[3 * c + 2];
      if (id <= 0 || id > static_cast<int>(segid_class.size()) - 1) continue;
      labels.labels[static_cast<size_t>(r) * static_cast<size_t>(W) + static_cast<size_t>(c)] =
          static_cast<std::uint8_t>(segid_class[static_cast<size_t>(id - 1)]);
    }
  }
  return labels;
}

}  // namespace

SceneGenerator::SceneGenerator(std::vector<objects::ObjectInstance> targets, SceneGeneratorOptions options)
    : targets_(std::move(targets)), options_(std::move(options)) {
  if (targets_.empty()) throw std::invalid_argument("SceneGenerator: no target instances");
  for (const auto& t : targets_) perception::labelOf(t.category);  // throws for unknown classes
  if (!(options_.x_min <= options_.x_max) || !(options_.y_min <= options_.y_max) || !(options_.yaw_min <= options_.yaw_max))
    throw std::invalid_argument("SceneGenerator: x_min/x_max, y_min/y_max or yaw_min/yaw_max out of order");
}

GeneratedScene SceneGenerator::generate(unsigned long long seed) const {
  std::mt19937_64 rng(seed);
  const objects::ObjectInstance& target =
      targets_[std::uniform_int_distribution<size_t>(0, targets_.size() - 1)(rng)];
  const std::uint8_t target_label = perception::labelOf(target.category);
  const SceneMjcf scene = sceneMjcf(target, options_, rng);

  SimOptions sim = options_.sim;
  sim.kinect_noise.seed = seed ^ 0x9e3779b97f4a7c15ULL;
  MujocoRobot robot(sim, scene.body, scene.assets);
  std::vector<std::string> joints;
  Eigen::VectorXd q(static_cast<Eigen::Index>(sim.home.size()));
  std::uniform_real_distribution<double> jitter(-options_.arm_jitter, options_.arm_jitter);
  for (const auto& [name, value] : sim.home) {
    q[static_cast<Eigen::Index>(joints.size())] = value + jitter(rng);
    joints.push_back(name);
  }
  robot.teleport(joints, q);

  GeneratedScene out;
  const robot::FrameResult frame = robot.captureRgbd();
  if (!frame.ok) {
    out.status = SceneStatus::kCaptureFailed;
    out.reason = frame.reason;
    return out;
  }
  out.sample.frame = frame.frame;
  out.sample.labels = renderLabels(robot.model(), robot.data(), frame.frame.intrinsics, target_label);
  out.sample.truth.category = target.category;
  out.sample.truth.instance = target.name;
  out.sample.truth.T_base_object = robot.T_world_base().inverse() * scene.T_world_object;
  out.sample.truth.distractors = scene.distractors;
  out.sample.truth.seed = seed;
  out.target_pixels = static_cast<int>(
      std::count(out.sample.labels.labels.begin(), out.sample.labels.labels.end(), target_label));
  if (out.target_pixels < options_.min_visible_pixels) {
    out.status = SceneStatus::kNotVisible;
    out.reason = "target " + target.name + " covers " + std::to_string(out.target_pixels) + " pixels (< " +
                 std::to_string(options_.min_visible_pixels) + ")";
  }
  return out;
}

}  // namespace dualpick::sim
