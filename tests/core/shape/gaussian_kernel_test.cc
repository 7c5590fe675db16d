#include "dualpick/core/shape/gaussian_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace dualpick::shape {
namespace {

constexpr double kTol = 1e-13;
constexpr double kFarTol = 1e-9;  // m^2: squared distances of clouds 1 km from the origin

Eigen::MatrixXd randomCloud(Eigen::Index n, unsigned seed, double scale) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::MatrixXd P(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j) P(i, j) = normal(rng);
  return P;
}

TEST(GaussianKernel, MatchesTheDefinition) {
  const Eigen::MatrixXd A = randomCloud(70, 1, 0.1), B = randomCloud(300, 2, 0.1);
  const double beta = 0.08;
  const Eigen::MatrixXd G = gaussianKernel(A, B, beta);
  const Eigen::MatrixXd D = squaredDistances(A, B);
  ASSERT_EQ(G.rows(), 70);
  ASSERT_EQ(G.cols(), 300);
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < B.rows(); ++j) {
      const double d2 = (A.row(i) - B.row(j)).squaredNorm();
      EXPECT_NEAR(D(i, j), d2, kTol);
      EXPECT_NEAR(G(i, j), std::exp(-d2 / (2 * beta * beta)), kTol);
    }
  const Eigen::MatrixXd S = gaussianKernel(A, A, beta);
  EXPECT_LT((S - S.transpose()).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((S.diagonal().array() - 1.0).abs().maxCoeff(), kTol);
}

TEST(GaussianKernel, ProductMatchesTheDenseKernel) {
  const Eigen::MatrixXd A = randomCloud(500, 3, 0.1), B = randomCloud(400, 4, 0.1);
  const Eigen::MatrixXd W = randomCloud(400, 5, 1.0);
  const Eigen::MatrixXd dense = gaussianKernel(A, B, 0.05) * W;
  EXPECT_LT((gaussianKernelProduct(A, B, 0.05, W) - dense).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(GaussianKernel, KeepsPrecisionFarFromTheOrigin) {
  const Eigen::MatrixXd A = randomCloud(50, 6, 0.01), B = randomCloud(60, 7, 0.01);
  const Eigen::RowVector3d far(1000.0, -1000.0, 500.0);
  const Eigen::MatrixXd D0 = squaredDistances(A, B);
  const Eigen::MatrixXd D1 = squaredDistances(A.rowwise() + far, B.rowwise() + far);
  EXPECT_LT((D1 - D0).cwiseAbs().maxCoeff(), kFarTol);
  EXPECT_GE(D1.minCoeff(), 0.0);
}

TEST(GaussianKernel, BadArgumentsThrow) {
  const Eigen::MatrixXd A = randomCloud(5, 8, 1.0);
  EXPECT_THROW(gaussianKernel(A, A, 0.0), std::invalid_argument);
  EXPECT_THROW(gaussianKernel(A, A, std::nan("")), std::invalid_argument);
  EXPECT_THROW(gaussianKernel(A, A.leftCols(2), 1.0), std::invalid_argument);
  EXPECT_THROW(gaussianKernelProduct(A, A, 1.0, Eigen::MatrixXd::Zero(4, 3)), std::invalid_argument);
  EXPECT_EQ(gaussianKernel(Eigen::MatrixXd(0, 3), A, 1.0).rows(), 0);
}

}  // namespace
}  // namespace dualpick::shape
