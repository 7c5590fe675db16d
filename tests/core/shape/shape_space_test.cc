// Anchored grasps (shape_space.h): anchoring, hand poses, descriptors, warping.
#include "dualpick/core/shape/shape_space.h"

#include <gtest/gtest.h>

#include <random>

namespace dualpick::shape {
namespace {

constexpr double kRoundTrip = 1e-12;  // m / rad, exact up to rounding

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  T.translation() = 0.2 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  return T;
}

ControlPoses randomHands(std::mt19937& rng) { return {randomPose(rng), randomPose(rng), randomPose(rng), randomPose(rng)}; }

double poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

void expectNear(const ControlPoses& a, const ControlPoses& b, double tolerance) {
  EXPECT_LT(poseDistance(a.left_pregrasp, b.left_pregrasp), tolerance);
  EXPECT_LT(poseDistance(a.left_grasp, b.left_grasp), tolerance);
  EXPECT_LT(poseDistance(a.right_pregrasp, b.right_pregrasp), tolerance);
  EXPECT_LT(poseDistance(a.right_grasp, b.right_grasp), tolerance);
}

TEST(AnchoredGrasp, HandPosesInvertAnchoring) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const ControlPoses hands = randomHands(rng);
    const Eigen::Vector3d left(0.1, 0.2, 0.3), right(-0.1, 0.0, 0.25);
    const AnchoredGrasp g = anchorGrasp(hands, left, right);
    EXPECT_LT((g.anchors.left_grasp.translation() - left).norm(), kRoundTrip);
    EXPECT_LT((g.anchors.right_pregrasp.translation() - right).norm(), kRoundTrip);
    EXPECT_LT(poseDistance(Eigen::Isometry3d(g.anchors.left_grasp.linear()), Eigen::Isometry3d(hands.left_grasp.linear())),
              kRoundTrip);
    expectNear(handPoses(g), hands, kRoundTrip);
    // The descriptor holds everything (rotations re-orthonormalised: exact ones stay).
    expectNear(handPoses(fromDescriptor(toDescriptor(g))), hands, 1e-12);
  }
}

TEST(AnchoredGrasp, WarpMovesTheAnchorAndKeepsTheHandOffset) {
  // A field that translates everything by t (W = G^-1 t, so v = t at the points and nearly t
  // between them): the hands follow rigidly.
  Eigen::MatrixXd C(27, 3);
  int k = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int l = -1; l <= 1; ++l) C.row(k++) = 0.05 * Eigen::RowVector3d(i, j, l);
  const double beta = 0.05;
  Eigen::MatrixXd G(27, 27);
  for (int a = 0; a < 27; ++a)
    for (int b = 0; b < 27; ++b) G(a, b) = std::exp(-(C.row(a) - C.row(b)).squaredNorm() / (2.0 * beta * beta));
  const Eigen::RowVector3d t(0.01, -0.02, 0.005);
  const Eigen::MatrixXd W = G.ldlt().solve(Eigen::MatrixXd(t.replicate(27, 1)));
  const DeformationField f(C, W, beta);
  std::mt19937 rng(5);
  const ControlPoses hands = randomHands(rng);
  const Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the anchors at a template point
  constexpr double kTranslated = 1e-6;  // the field's Jacobian at a grid point is ~0
  ControlPoses expected = hands;
  for (Eigen::Isometry3d* T : {&expected.left_pregrasp, &expected.left_grasp, &expected.right_pregrasp, &expected.right_grasp})
    T->translation() += t.transpose();
  for (const double radius : {0.0, 0.05})  // the Jacobian, the local rotation
    expectNear(handPoses(warpGrasp(f, anchorGrasp(hands, centre, centre), radius)), expected, kTranslated);
}

TEST(AnchoredGrasp, DescriptorOfTheWrongSizeIsRefused) {
  EXPECT_THROW(fromDescriptor(Eigen::VectorXd::Zero(36)), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::shape
