#include "dualpick/sim/partial_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/ray_cast.h"

namespace dualpick::sim {
namespace {

constexpr double kNearSurfaceTol = 0.01;     // m: Kinect noise (~2 mm axial, ~1 px lateral) plus crop
constexpr double kNearSurfaceFraction = 0.99;
constexpr double kVisibleFraction = 0.95;    // of the points: not hidden behind the object's own surface
constexpr double kWorstTol = 0.02;           // m: no table or robot points in the crop
constexpr double kPoseTol = 1e-9;            // m: frames chain exactly
constexpr double kRestHeightTol = 0.01;      // m: the object settles on the table top
constexpr double kYawTol = 0.05;             // rad

const objects::ObjectInstance& instance(const std::string& category) {
  static std::map<std::string, objects::ObjectInstance> cache;
  auto it = cache.find(category);
  if (it == cache.end())
    it = cache.emplace(category, objects::category(category).generate(objects::GenerateOptions{}, objects::Split::kTrain, 0))
             .first;
  return it->second;
}

void expectAGoodPartialView(const objects::ObjectInstance& object, const PartialCloudOptions& options,
                            const PartialCloud& cloud) {
  ASSERT_EQ(cloud.status, PartialCloudStatus::kOk) << cloud.reason;
  ASSERT_GT(cloud.points_object.size(), 300u);
  ASSERT_EQ(cloud.points_object.size(), cloud.points_camera.size());

  // Every point back in the object frame through the camera pose: the same points.
  const Eigen::Isometry3d T_object_camera = cloud.T_base_object.inverse() * cloud.T_base_camera;
  for (size_t i = 0; i < cloud.points_object.size(); i += 13)
    EXPECT_LT((T_object_camera * cloud.points_camera[i] - cloud.points_object[i]).norm(), kPoseTol);

  // Settled where placed: upright on the table top at the requested yaw.
  const Eigen::Isometry3d T_world_object = cloud.T_world_base * cloud.T_base_object;
  EXPECT_NEAR(T_world_object.translation().x(), options.position_world.x(), kRestHeightTol);
  EXPECT_NEAR(T_world_object.translation().y(), options.position_world.y(), kRestHeightTol);
  EXPECT_NEAR(T_world_object.translation().z(), options.position_world.z(), kRestHeightTol);
  EXPECT_GT(T_world_object.linear()(2, 2), std::cos(kYawTol));
  const Eigen::Vector3d x_world = T_world_object.linear().col(0);
  EXPECT_NEAR(std::atan2(x_world.y(), x_world.x()), options.yaw, kYawTol);

  // Near the surface.
  // (distanceToSurface is brute force over ~10^5 triangles: 500 points spread over the cloud.)
  int near = 0, checked = 0;
  double worst = 0.0;
  for (size_t i = 0; i < cloud.points_object.size(); i += cloud.points_object.size() / 500 + 1, ++checked) {
    const double d = objects::distanceToSurface(object.surface, cloud.points_object[i]);
    near += d < kNearSurfaceTol;
    worst = std::max(worst, d);
  }
  EXPECT_GE(near, kNearSurfaceFraction * checked);
  EXPECT_LT(worst, kWorstTol);

  // Single view: the points are what the camera sees, the first surface along each ray.
  const objects::MeshRayCaster caster(object.surface);
  const Eigen::Vector3d camera_object = T_object_camera.translation();
  size_t visible = 0;
  for (const auto& p : cloud.points_object) {
    const auto hit = caster.intersect(camera_object, p - camera_object);
    visible += hit && hit->distance > (p - camera_object).norm() - kNearSurfaceTol;
  }
  EXPECT_GT(visible, kVisibleFraction * cloud.points_object.size());
}

TEST(PartialCloud, WateringCanOnTheTableGivesANoisySingleView) {
  const auto& can = instance("watering_can");
  PartialCloudOptions o;
  const PartialCloud cloud = partialCloud(can, o);
  expectAGoodPartialView(can, o, cloud);
  RecordProperty("points", static_cast<int>(cloud.points_object.size()));
}

// Near the robot the can's top is nearer than the Kinect's 0.5 m: its pixels there have no depth,
// and the cloud lists them; farther off it is seen whole.
constexpr int kMinNearDepthless = 200;          // px, the top handle and rim at x 0.80
constexpr double kFarDepthlessShare = 0.2;      // at x 1.10, at most this share of that count
constexpr double kDepthlessTooNear = 0.95;  // of the listed pixels: the surface is nearer than min_depth

TEST(PartialCloud, TheObjectsPixelsWithoutDepthAreListed) {
  const auto& can = instance("watering_can");
  PartialCloudOptions o;
  o.position_world = {0.80, 0.0, 0.80};
  const PartialCloud near = partialCloud(can, o);
  ASSERT_EQ(near.status, PartialCloudStatus::kOk) << near.reason;
  ASSERT_GE(static_cast<int>(near.depthless_pixels.size()), kMinNearDepthless);
  const robot::CameraIntrinsics& k = near.frame.intrinsics;
  const Eigen::Isometry3d T_object_camera = near.T_base_object.inverse() * near.T_base_camera;
  const objects::MeshRayCaster caster(can.surface);
  int too_near = 0;
  for (const int i : near.depthless_pixels) {
    EXPECT_EQ(near.frame.depth[static_cast<std::size_t>(i)], 0.0f);
    const Eigen::Vector3d ray = k.backProject(i % k.width, i / k.width, 1.0);  // z = 1: distance = depth * |ray|
    const auto hit = caster.intersect(T_object_camera.translation(), T_object_camera.linear() * ray);
    too_near += hit && hit->distance / ray.norm() < k.min_depth;
  }
  EXPECT_GE(too_near, kDepthlessTooNear * static_cast<double>(near.depthless_pixels.size()));
  o.position_world = {1.10, 0.0, 0.80};
  const PartialCloud far = partialCloud(can, o);
  ASSERT_EQ(far.status, PartialCloudStatus::kOk) << far.reason;
  EXPECT_LE(static_cast<double>(far.depthless_pixels.size()), kFarDepthlessShare * static_cast<double>(near.depthless_pixels.size()));
}

TEST(PartialCloud, YawedDrillAndDeterminismPerNoiseSeed) {
  const auto& drill = instance("drill");
  PartialCloudOptions o;
  o.yaw = 0.6;
  o.position_world = {0.85, 0.1, 0.80};
  const PartialCloud a = partialCloud(drill, o);
  expectAGoodPartialView(drill, o, a);
  const PartialCloud b = partialCloud(drill, o);
  EXPECT_EQ(a.points_camera, b.points_camera);
  o.sim.kinect_noise.seed += 1;
  const PartialCloud c = partialCloud(drill, o);
  ASSERT_EQ(c.status, PartialCloudStatus::kOk);
  EXPECT_NE(a.points_camera, c.points_camera);
}

TEST(PartialCloud, ObjectOffTheTableIsReportedAndBadOptionsThrow) {
  const auto& drill = instance("drill");
  PartialCloudOptions o;
  o.position_world = {0.3, 0.0, 0.80};  // in front of the table's near edge (0.55 m): falls
  o.settle_time = 0.5;
  const PartialCloud lost = partialCloud(drill, o);
  EXPECT_EQ(lost.status, PartialCloudStatus::kObjectLost);
  EXPECT_FALSE(lost.reason.empty());
  EXPECT_TRUE(lost.points_object.empty());

  PartialCloudOptions bad;
  bad.crop_margin = -0.01;
  try {
    partialCloud(drill, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crop_margin"), std::string::npos);
  }
}

}  // namespace
}  // namespace dualpick::sim
