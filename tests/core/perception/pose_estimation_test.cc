#include "dualpick/core/perception/pose_estimation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "dualpick/core/objects/categories.h"

namespace dualpick::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kYawTol = 0.35;             // rad: a start within the registration's basin
constexpr double kYawSuccessRate = 0.8;      // of poses with the sign right and the axis close (drills: 0.83)
constexpr double kPositionMedianTol = 0.03;  // m
constexpr int kYaws = 12;
constexpr double kSurfaceNoise = 0.002;      // m, isotropic

const objects::ObjectInstance& instance(const std::string& category, int index) {
  static std::map<std::pair<std::string, int>, objects::ObjectInstance> cache;
  const auto key = std::make_pair(category, index);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, objects::category(category).generate(objects::GenerateOptions{}, objects::Split::kTrain, index))
             .first;
  return it->second;
}

// The triangle centres of `o` that face a camera at `camera_base`, in the base frame, with noise
// (a synthetic single view without self-occlusion).
Eigen::MatrixXd view(const objects::ObjectInstance& o, const Eigen::Isometry3d& T_base_object,
                     const Eigen::Vector3d& camera_base, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, kSurfaceNoise);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& t : o.surface.triangles) {
    const Eigen::Vector3d a = T_base_object * o.surface.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d b = T_base_object * o.surface.vertices[static_cast<size_t>(t[1])];
    const Eigen::Vector3d c = T_base_object * o.surface.vertices[static_cast<size_t>(t[2])];
    const Eigen::Vector3d centre = (a + b + c) / 3.0;
    if ((b - a).cross(c - a).dot(camera_base - centre) <= 0.0) continue;
    pts.push_back(centre + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  Eigen::MatrixXd M(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) M.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return M;
}

double yawError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Vector3d x = a.linear().col(0), y = b.linear().col(0);
  double d = std::atan2(x.y(), x.x()) - std::atan2(y.y(), y.x());
  d = std::fmod(d + 3 * kPi, 2 * kPi) - kPi;
  return std::abs(d);
}

TEST(PoseEstimation, RecoversKnownPosesOfSyntheticViews) {
  const Eigen::Vector3d camera(0.15, 0.0, 1.55);  // the chest Kinect, roughly
  std::mt19937_64 rng(7);
  for (const std::string category : {"watering_can", "drill"}) {
    int good = 0, total = 0;
    std::vector<double> position_errors;
    for (int index = 0; index < 3; ++index) {
      for (int k = 0; k < kYaws; ++k) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::AngleAxisd(-kPi + 2 * kPi * k / kYaws + 0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T.translation() = Eigen::Vector3d(0.7 + 0.02 * index, -0.1 + 0.03 * k / kYaws, 0.0);
        PoseEstimationOptions o;
        o.camera_base = camera;
        const PoseEstimate p = estimatePose(view(instance(category, index), T, camera, rng), category, o);
        ASSERT_TRUE(p.ok()) << p.reason;
        EXPECT_NEAR(p.T_base_object.linear().col(2).dot(Eigen::Vector3d::UnitZ()), 1.0, 1e-9);
        EXPECT_NEAR(p.T_base_object.linear().determinant(), 1.0, 1e-9);
        ++total;
        good += yawError(p.T_base_object, T) < kYawTol;
        position_errors.push_back((p.T_base_object.translation() - T.translation()).norm());
      }
    }
    std::nth_element(position_errors.begin(), position_errors.begin() + position_errors.size() / 2, position_errors.end());
    EXPECT_GE(static_cast<double>(good) / total, kYawSuccessRate) << category;
    EXPECT_LT(position_errors[position_errors.size() / 2], kPositionMedianTol) << category;
  }
}

TEST(PoseEstimation, TheSupportingPlaneGivesTheOriginsHeight) {
  const Eigen::Vector3d camera(0.15, 0.0, 1.55);
  std::mt19937_64 rng(3);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.8, 0.05, 0.0);
  const Eigen::MatrixXd all = view(instance("watering_can", 0), T, camera, rng);
  // The lowest 2.5 cm lost (as segmentation and the mask's erosion lose them).
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < all.rows(); ++i)
    if (all(i, 2) > 0.025) keep.push_back(i);
  Eigen::MatrixXd seen(static_cast<Eigen::Index>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) seen.row(static_cast<Eigen::Index>(i)) = all.row(keep[i]);
  PoseEstimationOptions o;
  o.camera_base = camera;
  const PoseEstimate points_only = estimatePose(seen, "watering_can", o);
  ASSERT_TRUE(points_only.ok()) << points_only.reason;
  EXPECT_FALSE(points_only.on_support);
  EXPECT_GT(points_only.T_base_object.translation().z(), 0.02);
  o.support_height = 0.001;
  const PoseEstimate supported = estimatePose(seen, "watering_can", o);
  EXPECT_TRUE(supported.on_support);
  EXPECT_NEAR(supported.T_base_object.translation().z(), 0.001, 1e-9);
  o.support_height = -0.2;  // a plane far below the object (the floor): not its support
  const PoseEstimate floor = estimatePose(seen, "watering_can", o);
  EXPECT_FALSE(floor.on_support);
  EXPECT_NEAR(floor.T_base_object.translation().z(), points_only.T_base_object.translation().z(), 1e-9);
}

TEST(PoseEstimation, BadInputsGiveAReason) {
  EXPECT_EQ(estimatePose(Eigen::MatrixXd(3, 3).setZero(), "drill").status, PoseStatus::kTooFewPoints);
  EXPECT_EQ(estimatePose(Eigen::MatrixXd(20, 2).setZero(), "drill").status, PoseStatus::kBadInput);
  EXPECT_EQ(estimatePose(Eigen::MatrixXd(20, 3).setZero(), "drill").status, PoseStatus::kDegenerate);
  EXPECT_THROW(estimatePose(Eigen::MatrixXd(20, 3).setZero(), "distractor"), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::perception
