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
