// The tabletop detector and the yaw helpers (object_detector.h) on synthetic frames.
#include "dualpick/core/pipeline/object_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dualpick::pipeline {
namespace {

constexpr double kCentroid = 0.01;   // m: the visible top of a box is near its centre in x, y
constexpr double kYaw = 0.05;        // rad

// A camera 1 m above the table looking straight down (optical z = -base z).
robot::RgbdFrame frameOf(const std::function<double(const Eigen::Vector3d& ray_base)>& depth_along) {
  robot::RgbdFrame f;
  f.T_base_camera.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;  // x_cam = -y_base, y_cam = -x_base, z_cam = -z_base
  f.T_base_camera.translation() = Eigen::Vector3d(0.8, 0.0, 1.0);
  const auto& K = f.intrinsics;
  f.depth.assign(static_cast<std::size_t>(K.width * K.height), 0.0f);
  f.rgb.assign(static_cast<std::size_t>(3 * K.width * K.height), 128);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray = f.T_base_camera.linear() * K.backProject(u + 0.5, v + 0.5, 1.0);
      f.depth[static_cast<std::size_t>(v * K.width + u)] = static_cast<float>(depth_along(ray));
    }
  return f;
}

// Table top at z = 0 (camera depth 1 m) with a box of footprint 0.24 x 0.08 m, 0.1 m high, at
// (0.8, 0.05) rotated by yaw.
robot::RgbdFrame boxScene(double yaw) {
  const Eigen::Rotation2Dd R(-yaw);
  return frameOf([&](const Eigen::Vector3d& ray) {
    const double t_top = 0.9 / -ray.z();  // depth along the optical axis: the ray's z is -1 per unit depth
    const Eigen::Vector2d p = Eigen::Vector2d(0.8, 0.0) + t_top * ray.head<2>() - Eigen::Vector2d(0.8, 0.05);
    const Eigen::Vector2d local = R * p;
    return std::abs(local.x()) < 0.12 && std::abs(local.y()) < 0.04 ? 0.9 : 1.0;
  });
}

DetectorOptions options() {
  DetectorOptions o;
  o.table = {0.0, 0.4, 1.2, -0.5, 0.5};
  return o;
}

TEST(TabletopDetector, FindsTheBoxAndItsAxis) {
  auto detector = pipeline::detector("tabletop").make(options());
  for (const double yaw : {0.0, 0.4, -0.7}) {
    const Detection d = detector->detect(boxScene(yaw), "watering_can");
    ASSERT_TRUE(d.ok()) << d.reason;
    EXPECT_NEAR(d.T_base_object.translation().x(), 0.8, kCentroid);
    EXPECT_NEAR(d.T_base_object.translation().y(), 0.05, kCentroid);
    EXPECT_NEAR(d.T_base_object.translation().z(), 0.0, 1e-12);  // on the table
    const double found = std::atan2(d.T_base_object.linear()(1, 0), d.T_base_object.linear()(0, 0));
    EXPECT_NEAR(std::remainder(found - yaw, M_PI), 0.0, kYaw) << yaw;
    EXPECT_GT(d.points_base.rows(), 50);
  }
}

TEST(TabletopDetector, EmptyTableAndInvalidDepthAreStatuses) {
  auto detector = pipeline::detector("tabletop").make(options());
  const Detection empty = detector->detect(frameOf([](const Eigen::Vector3d&) { return 1.0; }), "drill");
  EXPECT_EQ(empty.status, DetectionStatus::kNoObject);
  EXPECT_NE(empty.reason.find("no object"), std::string::npos) << empty.reason;
  const Detection invalid = detector->detect(frameOf([](const Eigen::Vector3d&) { return 0.0; }), "drill");
  EXPECT_EQ(invalid.status, DetectionStatus::kInvalidInput);
  robot::RgbdFrame wrong = boxScene(0.0);
  wrong.depth.pop_back();
  EXPECT_EQ(detector->detect(wrong, "drill").status, DetectionStatus::kInvalidInput);
  EXPECT_THROW(pipeline::detector("no_such"), std::invalid_argument);
}

// The pick loop captures no colour for an entry that does not read it: such a detector must
// detect on depth alone.
TEST(DetectorEntries, ThoseThatReadNoColourDetectWithoutIt) {
  int depth_only = 0;
  for (const auto& entry : detectors()) {
    if (entry.reads_colour) continue;
    ++depth_only;
    robot::RgbdFrame frame = boxScene(0.4);
    frame.rgb.clear();
    const Detection d = entry.make(options())->detect(frame, "watering_can");
    EXPECT_TRUE(d.ok()) << entry.name << ": " << d.reason;
  }
  EXPECT_GE(depth_only, 1);  // the tabletop detector
  EXPECT_TRUE(detector("network").reads_colour);
}

TEST(YawHelpers, PrincipalYawFollowsTheLongAxis) {
  // Points along x: a dense body around 0 and a sparse tail to +x (a spout).
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 0.03);
  Eigen::MatrixXd P(400, 3);
  for (int i = 0; i < 400; ++i) P.row(i) = i < 360 ? Eigen::RowVector3d(n(rng), n(rng), 0.1) : Eigen::RowVector3d(0.1 + 0.003 * (i - 360), 0, 0.1);
  EXPECT_NEAR(std::remainder(principalYaw(P), M_PI), 0.0, kYaw);
}

}  // namespace
}  // namespace dualpick::pipeline
