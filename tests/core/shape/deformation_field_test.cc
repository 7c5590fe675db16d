#include "dualpick/core/shape/deformation_field.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>

#include "core/shape/shape_test_clouds.h"
#include "dualpick/core/shape/gaussian_kernel.h"

namespace dualpick::shape {
namespace {

using testing::rmsRowDistance;
using testing::testBumps;
using testing::testObject;

constexpr double kBeta = 0.085;           // m: RA-L's beta = 1 times the test object's RMS radius
constexpr double kRidge = 1e-3;           // of the kernel fit making test fields
constexpr double kExactTol = 1e-12;       // m: the same quantity computed two ways
constexpr double kEq11Tol = 0.003;        // m: Eq. 11 as printed (bandwidth beta), field of 10 mm rms
constexpr double kEq11NarrowTol = 0.0003; // m: Eq. 11 with a 1 cm bandwidth
constexpr double kRefinedTol = 1e-9;      // m: Eq. 11 + 10 fixed-point steps
constexpr double kPoseRefinedTol = 1e-9;  // m, translation of inverseWarpPose(warpPose(T))
constexpr double kPoseAngleRoundTripTol = 1e-4;       // rad, its rotation with h = 1 cm (O(h^2) differences)
constexpr double kPoseAngleRoundTripFineTol = 1e-6;   // rad, the same with h = 1 mm
constexpr double kRigidFieldAngleTol = 5e-3;     // rad: a kernel fit (surface only) of a small rigid motion
constexpr double kRigidFieldPositionTol = 5e-4;  // m, at a pose inside the object
constexpr double kOrthonormalTol = 1e-12;

// A field whose template displacements are (nearly, ridge) V.
DeformationField fieldFor(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& V) {
  Eigen::MatrixXd G = gaussianKernel(Y, Y, kBeta);
  G.diagonal().array() += kRidge;
  return DeformationField(Y, G.ldlt().solve(V), kBeta);
}

TEST(DeformationField, ZeroFieldIsTheIdentity) {
  const DeformationField empty;
  EXPECT_TRUE(empty.empty());
  const Eigen::Vector3d z(0.1, -0.2, 0.3);
  EXPECT_EQ(empty.warp(z), z);
  EXPECT_EQ(empty.inverseWarp(z), z);
  const Eigen::MatrixXd Y = testObject(100);
  const DeformationField zero(Y, Eigen::MatrixXd::Zero(100, 3), kBeta);
  EXPECT_EQ(zero.warp(z), z);
  EXPECT_EQ(zero.inverseWarp(z), z);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = z;
  EXPECT_TRUE(zero.warpPose(pose).isApprox(pose, 1e-14));
  EXPECT_TRUE(zero.inverseWarpPose(pose).isApprox(pose, 1e-14));
}

TEST(DeformationField, DisplacementIsTheKernelSumOfEq4) {
  const Eigen::MatrixXd Y = testObject(200);
  std::mt19937 rng(1);
  const Eigen::MatrixXd W = testing::gaussianNoise(200, 0.01, rng);
  const DeformationField f(Y, W, kBeta);
  const Eigen::MatrixXd Z = testing::gaussianNoise(50, 0.1, rng);
  const Eigen::MatrixXd batch = f.displacements(Z);
  for (Eigen::Index k = 0; k < Z.rows(); ++k) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < Y.rows(); ++i)
      v += std::exp(-(Z.row(k) - Y.row(i)).squaredNorm() / (2 * kBeta * kBeta)) * W.row(i).transpose();
    const Eigen::Vector3d z = Z.row(k).transpose();
    EXPECT_LT((f.displacement(z) - v).norm(), kExactTol);
    EXPECT_LT((batch.row(k).transpose() - v).norm(), kExactTol);
    EXPECT_LT((f.warp(z) - (z + v)).norm(), kExactTol);
  }
  EXPECT_LT(rmsRowDistance(f.warpedTemplate(), Y + f.displacements(Y)), kExactTol);
  EXPECT_LT(rmsRowDistance(f.templateDisplacements(), f.displacements(Y)), kExactTol);
}

TEST(DeformationField, InverseFieldInvertsTheForwardFieldOnTheCanonicalShape) {
  const Eigen::MatrixXd Y = testObject(600);
  const Eigen::MatrixXd V = testBumps(0.01)(Y);  // 10 mm rms, 13 mm peak
  const DeformationField f = fieldFor(Y, V);
  const Eigen::MatrixXd O = f.warpPoints(Y);
  InverseFieldOptions eq11;
  const double e_eq11 = rmsRowDistance(f.inverseWarpPoints(O, eq11), Y);
  InverseFieldOptions narrow;
  narrow.bandwidth = 0.01;
  const double e_narrow = rmsRowDistance(f.inverseWarpPoints(O, narrow), Y);
  InverseFieldOptions refined;
  refined.refine_iterations = 10;
  const double e_refined = rmsRowDistance(f.inverseWarpPoints(O, refined), Y);
  std::cout << "[ info ] inverse field on the canonical shape (|v| rms " << std::sqrt(V.rowwise().squaredNorm().mean())
            << " m): Eq. 11 rms " << e_eq11 << " m, 1 cm bandwidth " << e_narrow << " m, + 10 fixed-point steps "
            << e_refined << " m\n";
  EXPECT_LT(e_eq11, kEq11Tol);
  EXPECT_LT(e_narrow, kEq11NarrowTol);
  EXPECT_LT(e_refined, kRefinedTol);
  // Single points agree with the batch, and points 2 cm off the surface invert too.
  for (Eigen::Index i = 0; i < Y.rows(); i += 97) {
    const Eigen::Vector3d o = O.row(i).transpose();
    EXPECT_LT((f.inverseWarp(o, refined) - Y.row(i).transpose()).norm(), kRefinedTol);
    EXPECT_LT((f.inverseDisplacement(o) - (f.inverseWarp(o) - o)).norm(), kExactTol);
  }
  const Eigen::MatrixXd off = Y + 0.02 * Y.rowwise().normalized();
  EXPECT_LT(rmsRowDistance(f.inverseWarpPoints(f.warpPoints(off), refined), off), kRefinedTol);
}

TEST(DeformationField, InverseIsFiniteFarFromTheShape) {
  const Eigen::MatrixXd Y = testObject(100);
  const DeformationField f = fieldFor(Y, testBumps(0.01)(Y));
  InverseFieldOptions narrow;
  narrow.bandwidth = 0.001;  // every kernel value underflows at 10 m
  const Eigen::Vector3d far(10.0, 0.0, 0.0);
  const Eigen::Vector3d v = f.inverseDisplacement(far, narrow);
  EXPECT_TRUE(v.allFinite());
  // The displacement of the nearest warped template point(s), sign flipped.
  Eigen::Index nearest = 0;
  (f.warpedTemplate().rowwise() - far.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  EXPECT_LT((v + f.templateDisplacements().row(nearest).transpose()).norm(), 1e-9);
}

Eigen::Isometry3d makePose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = p;
  return T;
}

TEST(DeformationField, PoseWarpFollowsARigidField) {
  // Template displacements of a small rigid motion about the object's centre; near the object the
  // kernel field reproduces it, so a pose there must move rigidly with it.
  const Eigen::MatrixXd Y = testObject(600);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.2, 1.0, 0.3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.01, -0.005, 0.008);
  const Eigen::MatrixXd V = ((Y * R.transpose()).rowwise() + t.transpose()) - Y;
  const DeformationField f = fieldFor(Y, V);
  const Eigen::Isometry3d pose = makePose(0.8, Eigen::Vector3d(1, -1, 2), Eigen::Vector3d(0.03, 0.01, 0.02));
  const Eigen::Isometry3d warped = f.warpPose(pose);
  const double angle = Eigen::AngleAxisd(warped.linear().transpose() * (R * pose.linear())).angle();
  const double position = (warped.translation() - (R * pose.translation() + t)).norm();
  std::cout << "[ info ] pose warp by a rigid field: " << angle << " rad, " << position << " m off the rigid motion\n";
  EXPECT_LT(angle, kRigidFieldAngleTol);
  EXPECT_LT(position, kRigidFieldPositionTol);
}

TEST(DeformationField, PoseWarpIsARotationAndInvertible) {
  const Eigen::MatrixXd Y = testObject(600);
  const DeformationField f = fieldFor(Y, testBumps(0.01)(Y));
  InverseFieldOptions refined;
  refined.refine_iterations = 10;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Isometry3d pose = makePose(u(rng) * 30.0, Eigen::Vector3d(u(rng), u(rng), u(rng) + 0.2),
                                            Eigen::Vector3d(u(rng), 0.7 * u(rng), 0.6 * u(rng)));
    const Eigen::Isometry3d w = f.warpPose(pose);
    EXPECT_LT((w.linear().transpose() * w.linear() - Eigen::Matrix3d::Identity()).norm(), kOrthonormalTol);
    EXPECT_NEAR(w.linear().determinant(), 1.0, kOrthonormalTol);
    EXPECT_LT((w.translation() - f.warp(pose.translation())).norm(), kExactTol);
    const Eigen::Isometry3d back = f.inverseWarpPose(w, 0.01, refined);
    EXPECT_LT((back.translation() - pose.translation()).norm(), kPoseRefinedTol);
    EXPECT_LT(Eigen::AngleAxisd(back.linear().transpose() * pose.linear()).angle(), kPoseAngleRoundTripTol);
    const Eigen::Isometry3d fine = f.inverseWarpPose(f.warpPose(pose, 0.001), 0.001, refined);
    EXPECT_LT(Eigen::AngleAxisd(fine.linear().transpose() * pose.linear()).angle(), kPoseAngleRoundTripFineTol);
  }
}

TEST(DeformationField, BadArgumentsThrowNamingThem) {
  const Eigen::MatrixXd Y = testObject(20);
  auto throwsNaming = [](auto f, const std::string& name) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected one naming " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  throwsNaming([&] { DeformationField(Y, Eigen::MatrixXd::Zero(19, 3), kBeta); }, "weights");
  throwsNaming([&] { DeformationField(Y.leftCols(2), Eigen::MatrixXd::Zero(20, 2), kBeta); }, "points");
  throwsNaming([&] { DeformationField(Y, Eigen::MatrixXd::Zero(20, 3), 0.0); }, "beta");
  Eigen::MatrixXd bad = Y;
  bad(4, 1) = std::numeric_limits<double>::quiet_NaN();
  throwsNaming([&] { DeformationField(bad, Eigen::MatrixXd::Zero(20, 3), kBeta); }, "points");
  const DeformationField f(Y, Eigen::MatrixXd::Zero(20, 3), kBeta);
  throwsNaming([&] { f.displacements(Eigen::MatrixXd::Zero(3, 2)); }, "3 columns");
  InverseFieldOptions o;
  o.bandwidth = -1.0;
  throwsNaming([&] { f.inverseWarp(Eigen::Vector3d::Zero(), o); }, "bandwidth");
  o = InverseFieldOptions{};
  o.refine_iterations = -1;
  throwsNaming([&] { f.inverseWarp(Eigen::Vector3d::Zero(), o); }, "refine_iterations");
  throwsNaming([&] { f.warpPose(Eigen::Isometry3d::Identity(), 0.0); }, "axis_length");
}

TEST(DeformationField, LocalRotationFollowsARotatingField) {
  // The template rotated rigidly by R about its centroid: W solves G W = (R - I) y per point, the
  // local rotation anywhere on the template is R.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Eigen::MatrixXd C(60, 3);
  for (Eigen::Index i = 0; i < C.rows(); ++i) C.row(i) = Eigen::RowVector3d(u(rng), u(rng), 0.5 * u(rng));
  C.rowwise() -= C.colwise().mean();
  const double beta = 0.08;
  Eigen::MatrixXd G(C.rows(), C.rows());
  for (Eigen::Index a = 0; a < C.rows(); ++a)
    for (Eigen::Index b = 0; b < C.rows(); ++b)
      G(a, b) = std::exp(-(C.row(a) - C.row(b)).squaredNorm() / (2.0 * beta * beta));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
  const Eigen::MatrixXd target = C * R.transpose();
  const Eigen::MatrixXd W = G.ldlt().solve(Eigen::MatrixXd(target - C));
  const DeformationField f(C, W, beta);
  constexpr double kRotation = 1e-6;  // the warped template is the rotated one to the solve's accuracy
  for (const double radius : {0.03, 1.0})
    EXPECT_LT((f.localRotation(C.row(7).transpose(), radius) - R).cwiseAbs().maxCoeff(), kRotation) << radius;
  EXPECT_TRUE(DeformationField().localRotation(Eigen::Vector3d::Zero(), 0.05).isIdentity());
  EXPECT_THROW(f.localRotation(Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::shape
