#include "dualpick/core/perception/object_cloud.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dualpick::perception {
namespace {

constexpr int kW = 64, kH = 48;
constexpr double kPointTol = 0.006;  // m: a voxel (4 mm) plus rounding

robot::RgbdFrame frame(float depth) {
  robot::RgbdFrame f;
  f.intrinsics = robot::CameraIntrinsics{kW, kH, 60.0, 60.0, 31.5, 23.5, 0.5, 4.5};
  f.rgb.assign(3 * kW * kH, 128);
  f.depth.assign(kW * kH, depth);
  f.T_base_camera.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
  f.T_base_camera.linear() = Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return f;
}

ObjectMask square(int u0, int v0, int u1, int v1) {
  ObjectMask m;
  m.width = kW;
  m.height = kH;
  m.mask.assign(kW * kH, 0);
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) m.mask[static_cast<size_t>(v * kW + u)] = 1, ++m.pixels;
  return m;
}

TEST(ObjectCloud, PointsLieInTheBaseFrame) {
  const robot::RgbdFrame f = frame(1.0f);  // camera 1.5 m up looking down: a plane at z = 0.5
  const ObjectCloudResult r = objectCloud(f, square(20, 14, 44, 34));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.raw_points, 24 * 20);
  ASSERT_GT(r.points_base.rows(), 30);
  for (Eigen::Index i = 0; i < r.points_base.rows(); ++i) EXPECT_NEAR(r.points_base(i, 2), 0.5, kPointTol);
  // The centre pixel sits under the camera.
  EXPECT_NEAR(r.points_base.col(0).mean(), 0.1, 0.02);
  EXPECT_NEAR(r.points_base.col(1).mean(), -0.2, 0.02);
}

TEST(ObjectCloud, StatisticalOutliersAreRemoved) {
  robot::RgbdFrame f = frame(1.0f);
  f.depth[static_cast<size_t>(24 * kW + 30)] = 0.6f;  // a flying pixel 0.4 m in front
  const ObjectCloudResult r = objectCloud(f, square(20, 14, 44, 34));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_GT(r.points_base.col(2).minCoeff(), 0.5 - kPointTol);
}

TEST(ObjectCloud, TheSupportHeightIsThePlaneRoundTheObject) {
  robot::RgbdFrame f = frame(1.0f);  // the plane at z = 0.5
  ObjectMask m = square(24, 18, 40, 30);
  for (int v = 18; v < 30; ++v)
    for (int u = 24; u < 40; ++u) f.depth[static_cast<size_t>(v * kW + u)] = 0.8f;  // the object, 0.2 m up
  const ObjectCloudResult without_region = objectCloud(f, m);
  ASSERT_TRUE(without_region.ok()) << without_region.reason;
  EXPECT_TRUE(std::isnan(without_region.support_height)) << "no region: no ring";
  m.region = m.mask;
  const ObjectCloudResult r = objectCloud(f, m);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(r.support_height, 0.5, kPointTol);
  EXPECT_NEAR(r.points_base.col(2).mean(), 0.7, kPointTol);
}

TEST(ObjectCloud, EmptyMaskAndInvalidDepthGiveAReason) {
  const ObjectCloudResult empty = objectCloud(frame(1.0f), ObjectMask{});
  EXPECT_EQ(empty.status, ObjectCloudStatus::kEmptyMask);
  EXPECT_FALSE(empty.reason.empty());
  const ObjectCloudResult invalid = objectCloud(frame(0.0f), square(20, 14, 44, 34));
  EXPECT_EQ(invalid.status, ObjectCloudStatus::kNoValidDepth);
  EXPECT_NE(invalid.reason.find("valid depth"), std::string::npos);
  const ObjectCloudResult few = objectCloud(frame(1.0f), square(20, 14, 22, 16));
  EXPECT_EQ(few.status, ObjectCloudStatus::kTooFewPoints);
  // An object mostly nearer than the sensor's range: its region's pixels without depth are counted
  // and named in the reason.
  robot::RgbdFrame near = frame(1.0f);
  ObjectMask part = square(20, 14, 44, 34);
  part.region = part.mask;
  for (int v = 14; v < 34; ++v)
    for (int u = 20; u < 43; ++u) near.depth[static_cast<size_t>(v * kW + u)] = 0.0f;
  const ObjectCloudResult too_near = objectCloud(near, part);
  EXPECT_EQ(too_near.status, ObjectCloudStatus::kTooFewPoints);
  EXPECT_EQ(too_near.region_without_depth, 20 * 23);
  ASSERT_EQ(too_near.depthless_pixels.size(), 20u * 23u);
  EXPECT_EQ(too_near.depthless_pixels.front(), 14 * kW + 20);
  EXPECT_EQ(too_near.depthless_pixels.back(), 33 * kW + 42);
  EXPECT_NE(too_near.reason.find("460 of the object's 480 pixels have no depth (nearer than 0.50 m"), std::string::npos)
      << too_near.reason;
  ObjectMask wrong = square(0, 0, 4, 4);
  wrong.width = 8;
  EXPECT_EQ(objectCloud(frame(1.0f), wrong).status, ObjectCloudStatus::kBadInput);
}

}  // namespace
}  // namespace dualpick::perception
