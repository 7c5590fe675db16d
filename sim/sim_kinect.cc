#include "dualpick/sim/sim_kinect.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dualpick/sim/mujoco_handles.h"

namespace dualpick::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFocalRelTolerance = 1e-3;  // |fx - fy| / fy allowed (square pixels in OpenGL)

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

void hideSites(mjvOption& opt) {
  for (int g = 0; g < mjNGROUP; ++g) opt.sitegroup[g] = 0;
}

// Copies a bottom-up OpenGL RGB image into a top-down one.
void flipRows(const std::vector<std::uint8_t>& gl, int width, int height, std::vector<std::uint8_t>& out) {
  const size_t row = static_cast<size_t>(width) * 3;
  out.resize(row * static_cast<size_t>(height));
  for (int r = 0; r < height; ++r)
    std::copy_n(gl.begin() + static_cast<std::ptrdiff_t>(row * static_cast<size_t>(height - 1 - r)), row,
                out.begin() + static_cast<std::ptrdiff_t>(row * static_cast<size_t>(r)));
}

}  // namespace

std::shared_ptr<RenderContext> SimKinect::makeSensorContext(const mjModel* model, const SimKinectOptions& options) {
  if (!model) throw std::invalid_argument("SimKinect::makeSensorContext: model is null");
  OffscreenContext::thisThread();
  auto sensor = std::make_shared<RenderContext>(model, options.intrinsics.width, options.intrinsics.height, 10000,
                                                RenderBuffer::sensor());
  if (!options.show_sites) hideSites(sensor->option());
  sensor->scene().flags[mjRND_SKYBOX] = 0;  // the sky is not a surface the sensor sees
  return sensor;
}

SimKinect::SimKinect(const mjModel* model, SimKinectOptions options, std::shared_ptr<RenderContext> sensor)
    : model_(model), options_(std::move(options)), rng_(options_.noise.seed) {
  if (!model_) throw std::invalid_argument("SimKinect: model is null");
  const robot::CameraIntrinsics& in = options_.intrinsics;
  if (in.width <= 0 || in.height <= 0 || !(in.fx > 0) || !(in.fy > 0))
    throw std::invalid_argument("SimKinect: intrinsics need positive width, height, fx, fy");
  if (std::abs(in.fx - in.fy) > kFocalRelTolerance * in.fy)
    throw std::invalid_argument("SimKinect: intrinsics fx = " + num(in.fx) + " and fy = " + num(in.fy) +
                                " differ; MuJoCo renders square pixels");
  if (options_.view_samples < 0)
    throw std::invalid_argument("SimKinect: view_samples = " + std::to_string(options_.view_samples) +
                                " must be >= 0");
  camera_id_ = requireId(model_, mjOBJ_CAMERA, options_.camera);

  const double fovy_expected = 2.0 * std::atan(0.5 * in.height / in.fy) * 180.0 / kPi;
  const double fovy_model = model_->cam_fovy[camera_id_];
  if (!(std::abs(fovy_model - fovy_expected) <= options_.fovy_tolerance_deg))
    throw std::invalid_argument("SimKinect: camera '" + options_.camera + "' has fovy " + num(fovy_model) +
                                " deg but the intrinsics (height " + std::to_string(in.height) + ", fy " + num(in.fy) +
                                ") need " + num(fovy_expected) + " deg (tolerance " +
                                num(options_.fovy_tolerance_deg) + ")");

  const double znear = model_->vis.map.znear * model_->stat.extent;
  const double zfar = model_->vis.map.zfar * model_->stat.extent;
  if (!(znear < in.min_depth) || !(zfar > in.max_depth))
    throw std::invalid_argument("SimKinect: clip planes [" + num(znear) + ", " + num(zfar) +
                                "] m (visual/map znear, zfar times statistic extent " + num(model_->stat.extent) +
                                ") must contain the depth range [" + num(in.min_depth) + ", " + num(in.max_depth) +
                                "] m");

  gl_ = OffscreenContext::thisThread();
  if (sensor) {
    const mjModel* m = sensor->model();
    if (sensor->bufferWidth() != in.width || sensor->bufferHeight() != in.height || m->ngeom != model_->ngeom ||
        m->nmesh != model_->nmesh || m->ntex != model_->ntex || m->nmat != model_->nmat || m->nskin != model_->nskin)
      throw std::invalid_argument("SimKinect: the shared sensor context (" + std::to_string(sensor->bufferWidth()) + "x" +
                                  std::to_string(sensor->bufferHeight()) + ", " + std::to_string(m->ngeom) + " geoms, " +
                                  std::to_string(m->nmesh) + " meshes) was made for another model or size (" +
                                  std::to_string(in.width) + "x" + std::to_string(in.height) + ", " +
                                  std::to_string(model_->ngeom) + " geoms, " + std::to_string(model_->nmesh) + " meshes)");
    sensor_ = std::move(sensor);
  } else {
    sensor_ = makeSensorContext(model_, options_);
  }
  raw_depth_.resize(static_cast<size_t>(in.width) * static_cast<size_t>(in.height));
}

SimKinect::~SimKinect() {
  // MuJoCo frees GL objects in whichever context is current: make ours current first.
  try {
    if (gl_) gl_->makeCurrent();
  } catch (...) {
  }
  video_.reset();
  sensor_.reset();
  gl_.reset();
}

Eigen::Isometry3d SimKinect::worldCameraPose(const mjData* data) const {
  if (!data) throw std::invalid_argument("SimKinect::worldCameraPose: data is null");
  Eigen::Isometry3d T_world_mjcam = Eigen::Isometry3d::Identity();
  const mjtNum* pos = data->cam_xpos + 3 * camera_id_;
  const mjtNum* mat = data->cam_xmat + 9 * camera_id_;  // row-major, camera axes in columns
  Eigen::Matrix3d R;
  R << mat[0], mat[1], mat[2], mat[3], mat[4], mat[5], mat[6], mat[7], mat[8];
  T_world_mjcam.linear() = R;
  T_world_mjcam.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  // MuJoCo's camera looks along -z with y up; the optical frame is it turned 180 deg about x.
  const Eigen::Isometry3d T_mjcam_optical(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
  return T_world_mjcam * T_mjcam_optical;
}

robot::RgbdFrame SimKinect::render(const mjData* data, double stamp, const Eigen::Isometry3d& T_base_world,
                                   bool colour) {
  if (!data) throw std::invalid_argument("SimKinect::render: data is null");
  const robot::CameraIntrinsics& in = options_.intrinsics;
  const int W = in.width;
  const int H = in.height;
  gl_->makeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &sensor_->context());

  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FIXED;
  cam.fixedcamid = camera_id_;
  mjvScene& scn = sensor_->scene();
  mjv_updateScene(model_, const_cast<mjData*>(data), &sensor_->option(), nullptr, &cam, mjCAT_ALL, &scn);
  // Shadows only change the colour: a depth-only frame skips their pass (the shadow map is
  // about a third of a frame under software GL). The skybox is off for both (constructor).
  scn.flags[mjRND_SHADOW] = colour ? 1 : 0;
  // Off-axis frustum from the intrinsics (see the header); near/far stay MuJoCo's.
  for (int eye = 0; eye < 2; ++eye) {
    mjvGLCamera& gc = scn.camera[eye];
    const double n = gc.frustum_near;
    gc.frustum_center = static_cast<float>(n * (W - 2.0 * in.cx - 1.0) / (2.0 * in.fx));
    gc.frustum_top = static_cast<float>(n * (in.cy + 0.5) / in.fy);
    gc.frustum_bottom = static_cast<float>(-n * (H - in.cy - 0.5) / in.fy);
  }
  const double znear = scn.camera[0].frustum_near;
  const double zfar = scn.camera[0].frustum_far;

  const mjrRect viewport{0, 0, W, H};
  mjr_render(viewport, &scn, &sensor_->context());
  std::vector<std::uint8_t> gl_rgb;
  if (colour) gl_rgb.resize(static_cast<size_t>(W) * static_cast<size_t>(H) * 3);
  mjr_readPixels(colour ? gl_rgb.data() : nullptr, raw_depth_.data(), viewport, &sensor_->context());

  robot::RgbdFrame frame;
  frame.stamp = stamp;
  frame.intrinsics = in;
  frame.T_base_camera = T_base_world * worldCameraPose(data);
  if (colour) flipRows(gl_rgb, W, H, frame.rgb);
  frame.depth.resize(raw_depth_.size());
  // Window depth d in [0, 1] of a perspective projection -> eye depth z = n f / (f - d (f - n)).
  for (int r = 0; r < H; ++r) {
    const float* src = raw_depth_.data() + static_cast<size_t>(H - 1 - r) * static_cast<size_t>(W);
    float* dst = frame.depth.data() + static_cast<size_t>(r) * static_cast<size_t>(W);
    for (int u = 0; u < W; ++u) {
      const double d = src[u];
      dst[u] = d >= 1.0 ? 0.0f : static_cast<float>(znear * zfar / (zfar - d * (zfar - znear)));
    }
  }
  applyKinectNoise(in, options_.noise, frame.depth, rng_);
  return frame;
}

std::vector<std::uint8_t> SimKinect::renderRgb(const mjData* data, int width, int height, const ViewCamera& view) {
  if (!data) throw std::invalid_argument("SimKinect::renderRgb: data is null");
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("SimKinect::renderRgb: size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be positive");
  gl_->makeCurrent();
  if (!video_ || video_->bufferWidth() < width || video_->bufferHeight() < height) {
    const int w = video_ ? std::max(width, video_->bufferWidth()) : width;
    const int h = video_ ? std::max(height, video_->bufferHeight()) : height;
    video_.reset();
    video_ = std::make_unique<RenderContext>(model_, w, h, 10000, RenderBuffer{options_.view_samples, false});
    if (!options_.show_sites) hideSites(video_->option());
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &video_->context());

  mjvCamera cam;
  mjv_defaultCamera(&cam);
  if (!view.fixed_camera.empty()) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = requireId(model_, mjOBJ_CAMERA, view.fixed_camera);
  } else {
    cam.type = mjCAMERA_FREE;
    for (int k = 0; k < 3; ++k) cam.lookat[k] = view.lookat[k];
    cam.distance = view.distance;
    cam.azimuth = view.azimuth;
    cam.elevation = view.elevation;
  }
  mjv_updateScene(model_, const_cast<mjData*>(data), &video_->option(), nullptr, &cam, mjCAT_ALL, &video_->scene());
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &video_->scene(), &video_->context());
  if (!view.label.empty()) mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, viewport, view.label.c_str(), nullptr, &video_->context());
  std::vector<std::uint8_t> gl_rgb(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
  mjr_readPixels(gl_rgb.data(), nullptr, viewport, &video_->context());
  std::vector<std::uint8_t> rgb;
  flipRows(gl_rgb, width, height, rgb);
  return rgb;
}

}  // namespace dualpick::sim
