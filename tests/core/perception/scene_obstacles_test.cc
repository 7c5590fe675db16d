#include "dualpick/core/perception/scene_obstacles.h"

#include <gtest/gtest.h>

namespace dualpick::perception {
namespace {

constexpr int kW = 64, kH = 48;
constexpr double kVoxel = 0.02;
constexpr double kPlaneZ = 0.5;  // the camera 1.5 m up looking down at depth 1.0
// The test camera's pixels are 1.5 cm wide at the plane (a Kinect's: 3 mm): a voxel holds one.
constexpr int kPixelsPerVoxel = 1;

struct Scene {
  robot::RgbdFrame frame;
  LabelImage labels;
  ObjectMask target;
  Eigen::MatrixXd target_points;  // the picked object's points (base frame)

  Scene() {
    frame.intrinsics = robot::CameraIntrinsics{kW, kH, 60.0, 60.0, 31.5, 23.5, 0.5, 4.5};
    frame.rgb.assign(3 * kW * kH, 128);
    frame.depth.assign(kW * kH, 1.0f);
    frame.T_base_camera.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
    frame.T_base_camera.linear() = Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitX()).toRotationMatrix();
    labels = {kW, kH, std::vector<std::uint8_t>(kW * kH, kBackgroundLabel)};
    target.width = kW;
    target.height = kH;
    target.region.assign(kW * kH, 0);
  }
  // A block of pixels `height` above the plane, labelled `label`, part of the target or not.
  void block(int u0, int v0, int u1, int v1, double height, std::uint8_t label, bool is_target) {
    std::vector<Eigen::Vector3d> pts;
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u) {
        const size_t i = static_cast<size_t>(v * kW + u);
        frame.depth[i] = static_cast<float>(1.0 - height);
        labels.labels[i] = label;
        target.region[i] = is_target ? 1 : target.region[i];
        if (is_target) pts.push_back(frame.T_base_camera * frame.intrinsics.backProject(u, v, frame.depth[i]));
      }
    if (!is_target) return;
    target_points.resize(static_cast<Eigen::Index>(pts.size()), 3);
    for (size_t k = 0; k < pts.size(); ++k) target_points.row(static_cast<Eigen::Index>(k)) = pts[k].transpose();
  }
  Eigen::MatrixXd obstacles(const SceneObstacleOptions& o = {}) const {
    return sceneObstacles(labels, target, frame, target_points, kPlaneZ, o);
  }
};

TEST(SceneObstacles, OtherObjectsBecomeObstaclesAndTheTargetDoesNot) {
  Scene s;
  s.block(4, 4, 12, 12, 0.1, labelOf("watering_can"), true);
  s.block(40, 30, 52, 42, 0.15, kDistractorLabel, false);
  SceneObstacleOptions o;
  o.voxel = kVoxel;
  o.min_voxel_pixels = kPixelsPerVoxel;
  const Eigen::MatrixXd p = s.obstacles(o);
  ASSERT_GT(p.rows(), 0);
  // Every point is the distractor's: 0.15 m up, on the image's far side from the target.
  for (Eigen::Index i = 0; i < p.rows(); ++i) EXPECT_NEAR(p(i, 2), kPlaneZ + 0.15, kVoxel);
  // One point per voxel: the 12 x 12 pixels (0.1 m square at 0.85 m) make a few voxels, not 144.
  EXPECT_LT(p.rows(), 50);
}

TEST(SceneObstacles, BackgroundTableAndFarPointsAreLeftOut) {
  Scene s;
  s.block(28, 20, 36, 28, 0.1, labelOf("drill"), true);
  s.block(0, 0, 6, 6, 0.005, kDistractorLabel, false);  // flat on the table: below min_height
  SceneObstacleOptions o;
  o.voxel = kVoxel;
  o.min_voxel_pixels = kPixelsPerVoxel;
  EXPECT_EQ(s.obstacles(o).rows(), 0);
  s.block(0, 0, 6, 6, 0.2, kDistractorLabel, false);
  EXPECT_GT(s.obstacles(o).rows(), 0);
  o.max_distance = 0.1;  // the block lies about 0.35 m from the target
  EXPECT_EQ(s.obstacles(o).rows(), 0);
}

TEST(SceneObstacles, PixelsAtTheTargetsSilhouetteStayTheTargets) {
  Scene s;
  s.block(28, 20, 36, 28, 0.1, labelOf("watering_can"), true);
  // A rim of "distractor" pixels round it, as a segmenter leaves at edges.
  s.block(26, 20, 28, 28, 0.1, kDistractorLabel, false);
  s.block(36, 20, 38, 28, 0.1, kDistractorLabel, false);
  SceneObstacleOptions o;
  o.voxel = kVoxel;
  o.min_voxel_pixels = kPixelsPerVoxel;
  EXPECT_EQ(s.obstacles(o).rows(), 0);
  o.object_clearance = 0.0;
  EXPECT_GT(s.obstacles(o).rows(), 0);
}

TEST(SceneObstacles, StrayPixelsAreNoObstacle) {
  Scene s;
  s.block(28, 20, 36, 28, 0.1, labelOf("drill"), true);
  s.block(50, 10, 51, 12, 0.1, kDistractorLabel, false);  // two pixels, one per voxel
  SceneObstacleOptions o;
  o.voxel = kVoxel;
  o.min_voxel_pixels = 2;
  EXPECT_EQ(s.obstacles(o).rows(), 0);
  o.min_voxel_pixels = 1;
  EXPECT_GT(s.obstacles(o).rows(), 0);
}

TEST(SceneObstacles, MismatchedSizesAreRefused) {
  Scene s;
  s.block(28, 20, 36, 28, 0.1, labelOf("drill"), true);
  s.labels.labels.pop_back();
  EXPECT_THROW(s.obstacles(), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::perception
