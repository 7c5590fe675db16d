// Tests of the simulated Kinect v2: rendered depth, projection, range limits, noise, seeds.
#include "dualpick/sim/sim_kinect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <thread>

#include "dualpick/sim/mujoco_handles.h"

namespace dualpick::sim {
namespace {

using robot::CameraIntrinsics;
using robot::RgbdFrame;

constexpr double kPi = 3.14159265358979323846;
constexpr double kExactDepthTol = 1e-3;   // m, noise disabled
constexpr double kRenderBias = 2e-4;      // m, allowed depth-buffer quantisation in a mean
constexpr double kMarkerTolPx = 1.0;
constexpr double kMarkerDepthTol = 2e-3;  // m, front of the marker sphere
constexpr double kMarkerRadius = 0.012;   // m per metre of distance
constexpr double kMinValidFraction = 0.9;
constexpr double kSameViewMeanDifference = 2.0;  // grey levels per channel, multisampled or not
constexpr std::uint64_t kSeed = 7;

std::string fovyText(const CameraIntrinsics& in) {
  std::ostringstream s;
  s.precision(8);
  s << 2.0 * std::atan(0.5 * in.height / in.fy) * 180.0 / kPi;
  return s.str();
}

// Camera "kinect2" at the origin looking down world -z (optical x = world x, y = -world y);
// `body` holds further geoms (world coordinates).
std::string scene(const std::string& body, const std::string& fovy = fovyText(CameraIntrinsics())) {
  return R"(<mujoco model="kinect_test">
  <statistic extent="2" center="0 0 -1"/>
  <visual><global offwidth="640" offheight="480"/><quality offsamples="0"/></visual>
  <asset>
    <material name="grey" rgba="0.6 0.6 0.6 1"/>
    <material name="red" rgba="1 0 0 1" emission="1" specular="0" shininess="0" reflectance="0"/>
  </asset>
  <worldbody>
    <light pos="0 0 1" dir="0 0 -1" directional="true"/>
    <camera name="kinect2" pos="0 0 0" xyaxes="1 0 0 0 1 0" fovy=")" +
         fovy + R"("/>
)" + body + R"(
  </worldbody>
</mujoco>)";
}

// A large box whose front face is the plane at distance d along the optical axis, tilted by
// `deg` about the optical x axis (normal (0, sin, -cos) in the optical frame).
std::string planeAt(double d, double deg = 0.0) {
  const double a = deg * kPi / 180.0;
  constexpr double kHalf = 0.01;
  std::ostringstream s;
  s << "<geom type=\"box\" material=\"grey\" size=\"12 12 " << kHalf << "\" pos=\"0 " << kHalf * std::sin(a) << " "
    << -d - kHalf * std::cos(a) << "\" euler=\"" << deg << " 0 0\"/>";
  return s.str();
}

struct Rendered {
  ModelPtr model;
  DataPtr data;
  RgbdFrame frame;
};

Rendered renderScene(const std::string& xml, const SimKinectOptions& options,
                     const Eigen::Isometry3d& T_base_world = Eigen::Isometry3d::Identity()) {
  Rendered r;
  r.model = loadModelFromXmlString(xml, "kinect_test");
  r.data = makeData(r.model.get());
  mj_forward(r.model.get(), r.data.get());
  SimKinect kinect(r.model.get(), options);
  r.frame = kinect.render(r.data.get(), 1.25, T_base_world);
  return r;
}

SimKinectOptions noiseFree() {
  SimKinectOptions o;
  o.noise.enabled = false;
  return o;
}

double cosIncidence(const CameraIntrinsics& in, int u, int v, const Eigen::Vector3d& normal) {
  return std::abs(normal.dot(in.backProject(u, v, 1.0).normalized()));
}

TEST(SimKinect, PlaneRendersAtItsDistanceExactlyWithoutNoise) {
  for (double d : {0.8, 1.5, 3.0}) {
    const Rendered r = renderScene(scene(planeAt(d)), noiseFree());
    const CameraIntrinsics& in = r.frame.intrinsics;
    ASSERT_EQ(r.frame.depth.size(), static_cast<size_t>(in.width * in.height));
    ASSERT_EQ(r.frame.rgb.size(), static_cast<size_t>(in.width * in.height * 3));
    EXPECT_DOUBLE_EQ(r.frame.stamp, 1.25);
    // Depth is along the optical axis, so it is d at every pixel, corners included.
    for (size_t i = 0; i < r.frame.depth.size(); ++i) ASSERT_NEAR(r.frame.depth[i], d, kExactDepthTol) << "d " << d << " pixel " << i;
  }
}

// A thread's worlds share its OpenGL context (OffscreenContext::thisThread): a frame must not
// depend on what the context rendered before.
TEST(SimKinect, AFrameIsTheSameInAFreshContextAndAfterAnotherWorld) {
  const std::string first = scene(planeAt(1.2, 20.0) + "<geom type=\"sphere\" material=\"red\" size=\"0.1\" pos=\"0.1 0 -1\"/>");
  const std::string other = scene(planeAt(0.9) + "<geom type=\"box\" material=\"red\" size=\"0.2 0.1 0.1\" pos=\"0 0 -0.7\"/>");
  RgbdFrame fresh, again;
  std::thread([&] {  // a new thread: its context has rendered nothing yet
    fresh = renderScene(first, noiseFree()).frame;
    renderScene(other, noiseFree());
    again = renderScene(first, noiseFree()).frame;
  }).join();
  ASSERT_FALSE(fresh.depth.empty());
  EXPECT_TRUE(fresh.depth == again.depth);
  EXPECT_TRUE(fresh.rgb == again.rgb);
}

TEST(SimKinect, PlaneRendersWithinTheNoiseModel) {
  SimKinectOptions o;
  o.noise.seed = kSeed;
  for (double d : {0.8, 1.5, 3.0}) {
    const Rendered r = renderScene(scene(planeAt(d)), o);
    const CameraIntrinsics& in = r.frame.intrinsics;
    double sum = 0, sum_sigma2 = 0, sum_r2 = 0;
    int n = 0;
    for (int v = 0; v < in.height; ++v)
      for (int u = 0; u < in.width; ++u) {
        const float z = r.frame.depthAt(u, v);
        if (z == 0.0f) continue;
        const double sigma = kinectAxialSigma(o.noise, d, std::acos(cosIncidence(in, u, v, {0, 0, -1})));
        ASSERT_LT(std::abs(z - d), 5 * sigma + kRenderBias) << "d " << d << " at " << u << "," << v;
        sum += z - d;
        sum_sigma2 += sigma * sigma;
        sum_r2 += (z - d) * (z - d) / (sigma * sigma);
        ++n;
      }
    EXPECT_GT(n, kMinValidFraction * in.width * in.height) << d;
    const double mean_sigma = std::sqrt(sum_sigma2 / n);
    EXPECT_LT(std::abs(sum / n), 3 * mean_sigma / std::sqrt(n) + kRenderBias) << d;
    EXPECT_NEAR(std::sqrt(sum_r2 / n), 1.0, 0.1) << d;
  }
}

TEST(SimKinect, MarkersAppearWhereTheIntrinsicsProjectThem) {
  // A camera tilted like a chest-mounted Kinect: looking along world +x, 30 deg down, at
  // (0.2, 0.1, 1.2). Optical axes in world coordinates:
  const double s = 0.5, c = std::sqrt(3.0) / 2;
  const Eigen::Vector3d x_opt(0, -1, 0), z_opt(c, 0, -s), y_opt = z_opt.cross(x_opt);
  const Eigen::Vector3d cam_pos(0.2, 0.1, 1.2);
  Eigen::Matrix3d R_world_optical;
  R_world_optical << x_opt, y_opt, z_opt;
  const std::vector<Eigen::Vector3d> points_optical = {
      {0.0, 0.0, 1.0}, {0.4, 0.3, 1.2}, {-0.5, -0.35, 1.5}, {0.6, -0.4, 1.0}, {-0.55, 0.45, 1.0}, {0.1, 0.05, 2.5}};
  const CameraIntrinsics in;
  Eigen::Isometry3d T_base_world = Eigen::Isometry3d::Identity();
  T_base_world.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_base_world.translation() = Eigen::Vector3d(-0.3, 0.05, -0.8);

  for (const Eigen::Vector3d& p_opt : points_optical) {
    const Eigen::Vector3d p_world = cam_pos + R_world_optical * p_opt;
    const double radius = kMarkerRadius * p_opt.z();
    std::ostringstream xml;
    xml.precision(17);
    xml << R"(<mujoco><statistic extent="2"/><visual><quality offsamples="0"/></visual>
      <asset><material name="red" rgba="1 0 0 1" emission="1" specular="0" shininess="0" reflectance="0"/></asset>
      <worldbody><light pos="0 0 3" dir="0 0 -1" directional="true"/>
      <camera name="kinect2" pos=")"
        << cam_pos.transpose() << "\" xyaxes=\"" << x_opt.transpose() << " " << (-y_opt).transpose() << "\" fovy=\""
        << fovyText(in) << "\"/><geom type=\"sphere\" material=\"red\" size=\"" << radius << "\" pos=\""
        << p_world.transpose() << "\"/></worldbody></mujoco>";
    const Rendered r = renderScene(xml.str(), noiseFree(), T_base_world);

    // The frame's pose must bring the marker back into the optical frame.
    const Eigen::Vector3d p_camera = r.frame.T_base_camera.inverse() * (T_base_world * p_world);
    EXPECT_LT((p_camera - p_opt).norm(), 1e-9);
    const Eigen::Vector2d expected = in.project(p_opt);

    double su = 0, sv = 0;
    int n = 0;
    for (int v = 0; v < in.height; ++v)
      for (int u = 0; u < in.width; ++u) {
        const std::uint8_t* px = &r.frame.rgb[static_cast<size_t>(3 * (v * in.width + u))];
        if (px[0] > 128 && px[1] < 64 && px[2] < 64) {
          su += u;
          sv += v;
          ++n;
        }
      }
    ASSERT_GT(n, 10) << "marker at " << p_opt.transpose() << " not seen";
    EXPECT_NEAR(su / n, expected.x(), kMarkerTolPx) << p_opt.transpose();
    EXPECT_NEAR(sv / n, expected.y(), kMarkerTolPx) << p_opt.transpose();
    const int cu = static_cast<int>(std::lround(expected.x()));
    const int cv = static_cast<int>(std::lround(expected.y()));
    // The ray through the centre's image meets the sphere |p| - radius along the ray.
    EXPECT_NEAR(r.frame.depthAt(cu, cv), p_opt.z() * (1.0 - radius / p_opt.norm()), kMarkerDepthTol)
        << p_opt.transpose();
  }
}

TEST(SimKinect, SurfacesOutsideTheRangeAreInvalid) {
  SimKinectOptions noisy;
  noisy.noise.seed = kSeed;
  for (const SimKinectOptions& o : {noiseFree(), noisy}) {
    for (double d : {0.3, 5.0}) {
      const Rendered r = renderScene(scene(planeAt(d)), o);
      const auto valid = std::count_if(r.frame.depth.begin(), r.frame.depth.end(), [](float z) { return z != 0.0f; });
      EXPECT_EQ(valid, 0) << "plane at " << d << " m, noise " << o.noise.enabled;
    }
    const Rendered inside = renderScene(scene(planeAt(4.3)), o);
    const auto valid = std::count_if(inside.frame.depth.begin(), inside.frame.depth.end(), [](float z) { return z != 0.0f; });
    EXPECT_GT(valid, kMinValidFraction * static_cast<double>(inside.frame.depth.size()));
  }
}

// Rms residual of the central window against the true plane depth.
double centralRms(const RgbdFrame& f, double d, double deg) {
  const double a = deg * kPi / 180.0;
  const Eigen::Vector3d normal(0, std::sin(a), -std::cos(a));
  const CameraIntrinsics& in = f.intrinsics;
  double s2 = 0;
  int n = 0;
  for (int v = static_cast<int>(in.cy) - 30; v <= static_cast<int>(in.cy) + 30; ++v)
    for (int u = static_cast<int>(in.cx) - 30; u <= static_cast<int>(in.cx) + 30; ++u) {
      const float z = f.depthAt(u, v);
      if (z == 0.0f) continue;
      const double z_true = normal.dot(Eigen::Vector3d(0, 0, d)) / normal.dot(in.backProject(u, v, 1.0));
      s2 += (z - z_true) * (z - z_true);
      ++n;
    }
  EXPECT_GT(n, 3000);
  return std::sqrt(s2 / std::max(n, 1));
}

TEST(SimKinect, NoiseGrowsWithDistanceAndIncidenceAngle) {
  SimKinectOptions o;
  o.noise.seed = kSeed;
  o.noise.lateral_sigma_px = 0.0;  // lateral jitter on a slanted plane would swamp the axial part
  const double near = centralRms(renderScene(scene(planeAt(1.0)), o).frame, 1.0, 0.0);
  const double far = centralRms(renderScene(scene(planeAt(3.0)), o).frame, 3.0, 0.0);
  EXPECT_GT(far, 1.5 * near);  // model: 2.7 mm vs 1.3 mm
  const double flat = centralRms(renderScene(scene(planeAt(1.5)), o).frame, 1.5, 0.0);
  const double tilted = centralRms(renderScene(scene(planeAt(1.5, 70.0)), o).frame, 1.5, 70.0);
  EXPECT_GT(tilted, 2.0 * flat);  // model: ~3.7 mm vs ~1.4 mm
  // At 82 deg the sensor gets no return.
  const RgbdFrame grazing = renderScene(scene(planeAt(1.5, 82.0)), o).frame;
  EXPECT_EQ(grazing.depthAt(static_cast<int>(grazing.intrinsics.cx), static_cast<int>(grazing.intrinsics.cy)), 0.0f);
}

TEST(SimKinect, SameSeedSameDepthOtherSeedOtherDepth) {
  const ModelPtr model = loadModelFromXmlString(scene(planeAt(1.5, 30.0)), "kinect_test");
  const DataPtr data = makeData(model.get());
  mj_forward(model.get(), data.get());
  SimKinectOptions o;
  o.noise.seed = kSeed;
  SimKinect a(model.get(), o), b(model.get(), o);
  o.noise.seed = kSeed + 1;
  SimKinect c(model.get(), o);
  const auto I = Eigen::Isometry3d::Identity();
  const RgbdFrame fa = a.render(data.get(), 0, I), fb = b.render(data.get(), 0, I), fc = c.render(data.get(), 0, I);
  EXPECT_EQ(fa.depth, fb.depth);
  EXPECT_NE(fa.depth, fc.depth);
  EXPECT_EQ(fa.rgb, fb.rgb);
  // The engine advances: the next frame of one sensor differs from its first.
  EXPECT_NE(a.render(data.get(), 0, I).depth, fa.depth);
}

// A sensor context made once serves every SimKinect of a model with the same assets (a batch's
// robots are copies of one compiled world): the same frames as a SimKinect that built its own.
// One made for another model is refused.
TEST(SimKinect, ASharedSensorContextRendersTheSameFrames) {
  const std::string xml = scene(planeAt(1.5, 30.0) + "<geom type=\"sphere\" size=\"0.2\" pos=\"0.3 0 -1.2\" material=\"red\"/>");
  const ModelPtr first = loadModelFromXmlString(xml, "kinect_test"), second = loadModelFromXmlString(xml, "kinect_test");
  const DataPtr data = makeData(second.get());
  mj_forward(second.get(), data.get());
  SimKinectOptions o;
  o.noise.seed = kSeed;
  const std::shared_ptr<RenderContext> context = SimKinect::makeSensorContext(first.get(), o);
  SimKinect own(second.get(), o), shared(second.get(), o, context), again(second.get(), o, context);
  const auto I = Eigen::Isometry3d::Identity();
  const RgbdFrame a = own.render(data.get(), 0, I), b = shared.render(data.get(), 0, I);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(again.render(data.get(), 0, I, false).depth, a.depth);
  const ModelPtr other = loadModelFromXmlString(scene(planeAt(1.5)), "kinect_test");
  EXPECT_THROW(SimKinect(other.get(), o, context), std::invalid_argument);
}

TEST(SimKinect, RejectsAMissingCameraOrAWrongFovyNamingThem) {
  const ModelPtr wrong_fovy = loadModelFromXmlString(scene(planeAt(1.5), "45"), "kinect_test");
  try {
    SimKinect k(wrong_fovy.get());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("kinect2"), std::string::npos) << what;
    EXPECT_NE(what.find("45"), std::string::npos) << what;
    EXPECT_NE(what.find("60.2"), std::string::npos) << what;
  }
  const ModelPtr ok = loadModelFromXmlString(scene(planeAt(1.5)), "kinect_test");
  SimKinectOptions o;
  o.camera = "head_cam";
  try {
    SimKinect k(ok.get(), o);
    FAIL() << "no throw";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("head_cam"), std::string::npos) << e.what();
  }
  SimKinectOptions negative;
  negative.view_samples = -1;
  try {
    SimKinect k(ok.get(), negative);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("view_samples = -1"), std::string::npos) << e.what();
  }
}

TEST(SimKinect, RenderRgbGivesFreeAndFixedViews) {
  const ModelPtr model = loadModelFromXmlString(scene(planeAt(1.5)), "kinect_test");
  const DataPtr data = makeData(model.get());
  mj_forward(model.get(), data.get());
  SimKinect kinect(model.get());
  ViewCamera fixed;
  fixed.fixed_camera = "kinect2";
  const auto a = kinect.renderRgb(data.get(), 320, 240, fixed);
  EXPECT_EQ(a.size(), 320u * 240u * 3u);
  ViewCamera free_view;
  free_view.lookat = Eigen::Vector3d(0, 0, -1.5);
  free_view.distance = 3.0;
  const auto b = kinect.renderRgb(data.get(), 800, 600, free_view);  // larger than the model's buffer
  EXPECT_EQ(b.size(), 800u * 600u * 3u);
  EXPECT_TRUE(std::any_of(b.begin(), b.end(), [](std::uint8_t x) { return x > 20; }));
  fixed.fixed_camera = "nope";
  EXPECT_THROW(kinect.renderRgb(data.get(), 64, 48, fixed), std::out_of_range);
  // Multisampled views (MuJoCo's default 4) have the same size and the same picture, give or
  // take the blended edges.
  SimKinectOptions msaa_options;
  msaa_options.view_samples = 4;
  SimKinect msaa(model.get(), msaa_options);
  const auto c = msaa.renderRgb(data.get(), 800, 600, free_view);
  ASSERT_EQ(c.size(), b.size());
  double mean_difference = 0;
  for (size_t i = 0; i < b.size(); ++i) mean_difference += std::abs(int(b[i]) - int(c[i]));
  EXPECT_LT(mean_difference / b.size(), kSameViewMeanDifference);
  // The sensor still renders after the video context was made.
  EXPECT_EQ(kinect.render(data.get(), 0, Eigen::Isometry3d::Identity()).depth.size(), 512u * 424u);
}

}  // namespace
}  // namespace dualpick::sim
