// freeSpaceViolations: surface points in front of what the camera measured are seen through;
// points on or behind the measured surface, outside the image, behind the camera or on pixels
// without depth are not. freeSpacePull: a seen-through point moves to the nearer of the nearest
// pixel not shown empty at its depth and its own ray at the measured depth less the margin.
// unseenRays: one sight line per given pixel (evenly subsampled), from the camera to the
// camera's maximum depth.
#include "dualpick/core/perception/free_space.h"

#include <gtest/gtest.h>

#include <vector>

namespace dualpick::perception {
namespace {

// A camera at the base origin looking along +z at a wall 1 m away; the image's left half has no depth.
robot::RgbdFrame wallFrame() {
  robot::RgbdFrame f;
  f.intrinsics.width = 64;
  f.intrinsics.height = 48;
  f.intrinsics.fx = f.intrinsics.fy = 50.0;
  f.intrinsics.cx = 32.0;
  f.intrinsics.cy = 24.0;
  f.depth.assign(64 * 48, 1.0f);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 16; ++u) f.depth[static_cast<std::size_t>(v * 64 + u)] = 0.0f;
  return f;
}

Eigen::MatrixXd rows(std::initializer_list<Eigen::Vector3d> points) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(points.size()), 3);
  Eigen::Index i = 0;
  for (const auto& p : points) m.row(i++) = p.transpose();
  return m;
}

TEST(FreeSpaceTest, PointsBeforeTheMeasuredSurfaceAreSeenThrough) {
  const robot::RgbdFrame f = wallFrame();
  const FreeSpaceResult r = freeSpaceViolations(rows({{0.0, 0.0, 0.5},      // before the wall: seen through
                                                      {0.1, 0.0, 0.7},      // before the wall
                                                      {0.0, 0.0, 0.99},     // on the wall (within the margin)
                                                      {0.0, 0.1, 1.5},      // behind it: occluded
                                                      {-0.25, 0.0, 0.5},    // on a pixel without depth
                                                      {5.0, 0.0, 1.0},      // outside the image
                                                      {0.0, 0.0, -1.0}}),   // behind the camera
                                                f);
  EXPECT_EQ(r.points, 4);
  EXPECT_EQ(r.violations, 2);
  EXPECT_DOUBLE_EQ(r.fraction(), 0.5);
}

TEST(FreeSpaceTest, TheCameraPoseIsApplied) {
  robot::RgbdFrame f = wallFrame();
  f.T_base_camera.translation() = Eigen::Vector3d(0.0, 0.0, -1.0);  // the wall now at base z = 0
  EXPECT_EQ(freeSpaceViolations(rows({{0.0, 0.0, -0.5}}), f).violations, 1);
  EXPECT_EQ(freeSpaceViolations(rows({{0.0, 0.0, 0.5}}), f).violations, 0);
}

TEST(FreeSpaceTest, NoPointsNoViolationsAndABadFrameIsAnError) {
  robot::RgbdFrame f = wallFrame();
  EXPECT_EQ(freeSpaceViolations(Eigen::MatrixXd(0, 3), f).fraction(), 0.0);
  f.depth.pop_back();
  EXPECT_THROW(freeSpaceViolations(rows({{0.0, 0.0, 0.5}}), f), std::invalid_argument);
}

constexpr double kPullTol = 1e-9;  // m: the targets are exact back-projections

TEST(FreeSpacePullTest, SeenThroughPointsMoveToTheNearestSpaceNotShownEmpty) {
  const robot::RgbdFrame f = wallFrame();
  const shape::FreeSpacePull pull = freeSpacePull(f);
  ASSERT_TRUE(pull);
  const Eigen::MatrixXd points = rows({{-0.12, 0.0, 0.5},   // 5 cm right of the pixels without depth
                                       {0.1, 0.0, 0.9},     // 8 cm before the wall
                                       {0.0, 0.0, 1.5},     // behind the wall
                                       {-0.25, 0.0, 0.5},   // on a pixel without depth
                                       {0.1, 0.0, 0.3}});   // farther than max_pull from both
  Eigen::MatrixXd targets = points;
  std::vector<char> seen(5, 0);
  pull.targets(points, targets, seen);
  EXPECT_EQ(seen, (std::vector<char>{1, 1, 0, 0, 0}));
  // Sideways at its depth onto the last column without depth (u = 15).
  EXPECT_NEAR(targets(0, 0), (15.0 - 32.0) * 0.5 / 50.0, kPullTol);
  EXPECT_NEAR(targets(0, 2), 0.5, kPullTol);
  // Along its ray to the wall less the margin.
  EXPECT_TRUE(targets.row(1).isApprox(points.row(1) * (0.98 / 0.9), kPullTol));
  EXPECT_TRUE(targets.bottomRows(3).isApprox(points.bottomRows(3)));
}

TEST(FreeSpacePullTest, BadOptionsAndFramesAreErrors) {
  robot::RgbdFrame f = wallFrame();
  FreeSpacePullOptions o;
  o.bin = 0.0;
  EXPECT_THROW(freeSpacePull(f, o), std::invalid_argument);
  f.depth.pop_back();
  EXPECT_THROW(freeSpacePull(f), std::invalid_argument);
}

TEST(UnseenRaysTest, OneSightLinePerPixelFromTheCameraToItsMaximumDepth) {
  robot::RgbdFrame f = wallFrame();
  f.T_base_camera.translation() = Eigen::Vector3d(0.1, 0.0, 1.0);
  const std::vector<int> pixels = {24 * 64 + 32, 0, 64 * 48 - 1};
  const shape::UnseenRays rays = unseenRays(f, pixels);
  EXPECT_TRUE(rays.origin_base.isApprox(Eigen::Vector3d(0.1, 0.0, 1.0)));
  ASSERT_EQ(rays.ends_base.rows(), 3);
  const double z = f.intrinsics.max_depth;
  EXPECT_TRUE(rays.ends_base.row(0).isApprox(Eigen::RowVector3d(0.1, 0.0, 1.0 + z), kPullTol));
  EXPECT_TRUE(rays.ends_base.row(1).isApprox(Eigen::RowVector3d(0.1 - 32.0 * z / 50.0, -24.0 * z / 50.0, 1.0 + z), kPullTol));
  EXPECT_TRUE(rays.ends_base.row(2).isApprox(Eigen::RowVector3d(0.1 + 31.0 * z / 50.0, 23.0 * z / 50.0, 1.0 + z), kPullTol));
  UnseenRayOptions two;
  two.max_rays = 2;
  EXPECT_EQ(unseenRays(f, pixels, two).ends_base.rows(), 2);
  EXPECT_TRUE(unseenRays(f, {}).empty());
}

TEST(UnseenRaysTest, PixelsOutsideTheImageAndBadOptionsAreErrors) {
  const robot::RgbdFrame f = wallFrame();
  EXPECT_THROW(unseenRays(f, {64 * 48}), std::invalid_argument);
  EXPECT_THROW(unseenRays(f, {-1}), std::invalid_argument);
  UnseenRayOptions none;
  none.max_rays = 0;
  EXPECT_THROW(unseenRays(f, {0}, none), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::perception
