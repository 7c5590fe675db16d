#include "dualpick/core/geometry/transforms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dualpick::geometry {
namespace {

constexpr double kAngleTol = 1e-12;      // [rad] absolute, at every angle including near 0 and pi
constexpr double kSymmetryTol = 1e-14;   // [rad]
constexpr double kMatrixTol = 1e-14;     // entries of rotation matrices
constexpr double kSmallAngleTol = 1e-24;  // entries of a 1e-10 rad rotation (sin x = x to 1e-30)
constexpr unsigned kSeed = 1234;
constexpr int kRandomTrials = 500;

Eigen::Matrix3d Rx(double a) {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
Eigen::Matrix3d Ry(double a) {
  Eigen::Matrix3d R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}
Eigen::Matrix3d Rz(double a) {
  Eigen::Matrix3d R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Eigen::Vector3d randomAxis(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(Transforms, RotationDistanceIsSymmetricAndInRange) {
  std::mt19937 rng(kSeed);
  for (int i = 0; i < kRandomTrials; ++i) {
    const Eigen::Matrix3d A = randomRotation(rng), B = randomRotation(rng);
    const double d = rotationDistance(A, B);
    EXPECT_NEAR(d, rotationDistance(B, A), kSymmetryTol);
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, M_PI);
  }
  EXPECT_EQ(rotationDistance(Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()), 0.0);
}

TEST(Transforms, RotationDistanceIsExactForKnownAngles) {
  std::mt19937 rng(kSeed + 1);
  for (const double angle : {0.0, 0.1, M_PI / 4, M_PI / 2, 2.0, 3.0, M_PI}) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Matrix3d A = randomRotation(rng);
      const Eigen::Matrix3d B = A * Eigen::AngleAxisd(angle, randomAxis(rng)).toRotationMatrix();
      EXPECT_NEAR(rotationDistance(A, B), angle, kAngleTol) << angle;
    }
  }
  EXPECT_NEAR(rotationDistance(Eigen::Matrix3d::Identity(), Rz(M_PI / 3)), M_PI / 3, kAngleTol);
  // Composed elementary rotations: Rx(pi) Ry(pi) = Rz(pi), a half turn from the identity.
  EXPECT_NEAR(rotationDistance(Eigen::Matrix3d::Identity(), Rx(M_PI) * Ry(M_PI)), M_PI, kAngleTol);
}

TEST(Transforms, RotationDistanceIsAccurateNearZeroAndPi) {
  std::mt19937 rng(kSeed + 2);
  // acos of the trace would return 0 for the tiny angles and lose ~1e-8 rad near pi.
  for (const double angle : {1e-12, 1e-9, 1e-7, 1e-5, M_PI - 1e-5, M_PI - 1e-7, M_PI - 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d axis = randomAxis(rng);
      const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      EXPECT_NEAR(rotationDistance(Eigen::Matrix3d::Identity(), R), angle, kAngleTol) << angle;
    }
  }
}

TEST(Transforms, RpyFollowsTheUrdfConvention) {
  std::mt19937 rng(kSeed + 3);
  std::uniform_real_distribution<double> a(-M_PI, M_PI);
  for (int i = 0; i < kRandomTrials; ++i) {
    const double r = a(rng), p = a(rng) / 2, y = a(rng);
    const Eigen::Matrix3d expected = Rz(y) * Ry(p) * Rx(r);  // fixed axes: roll first, then pitch, then yaw
    EXPECT_LT((rotationFromRpy(r, p, y) - expected).cwiseAbs().maxCoeff(), kMatrixTol);
  }
  // Single-axis cases fix the direction of each angle.
  EXPECT_LT((rotationFromRpy(0, 0, M_PI / 2) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), kMatrixTol);
  EXPECT_LT((rotationFromRpy(M_PI / 2, 0, 0) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), kMatrixTol);
  EXPECT_LT((rotationFromRpy(0, M_PI / 2, 0) * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), kMatrixTol);
  // Order matters: roll then yaw sends y to z, yaw then roll would send it to -x.
  EXPECT_LT((rotationFromRpy(M_PI / 2, 0, M_PI / 2) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(),
            kMatrixTol);
}

TEST(Transforms, FromXyzRpyPlacesThenRotates) {
  const Eigen::Isometry3d T = fromXyzRpy({1, 2, 3}, {0, 0, M_PI / 2});
  EXPECT_LT((T * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), kMatrixTol);
  EXPECT_LT((T.translation() - Eigen::Vector3d(1, 2, 3)).norm(), kMatrixTol);
}

TEST(Transforms, AxisAngleNormalisesAndIsExactAtSmallAngles) {
  const Eigen::Matrix3d R = axisAngle(Eigen::Vector3d(0, 0, 5), M_PI / 2);  // non-unit axis
  EXPECT_LT((R - Rz(M_PI / 2)).cwiseAbs().maxCoeff(), kMatrixTol);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), kMatrixTol);
  constexpr double kSmall = 1e-10;
  const Eigen::Matrix3d S = axisAngle(Eigen::Vector3d(1, 2, 2), kSmall);
  EXPECT_NEAR(S(2, 1), kSmall * 1.0 / 3.0, kSmallAngleTol);
  EXPECT_NEAR(S(0, 2), kSmall * 2.0 / 3.0, kSmallAngleTol);
  EXPECT_NEAR(S(1, 0), kSmall * 2.0 / 3.0, kSmallAngleTol);
}

}  // namespace
}  // namespace dualpick::geometry
