#include "dualpick/core/shape/pca_em.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>

namespace dualpick::shape {
namespace {

constexpr double kVarianceRelTol = 1e-8;  // PCA-EM variances vs the SVD's
constexpr double kSubspaceTol = 1e-7;     // sine of the largest principal angle vs the SVD's subspace
constexpr double kAxisTol = 1e-6;         // each axis vs the SVD's right singular vector (up to sign)
constexpr double kReconstructionTol = 1e-9;
constexpr double kSeedSuccessRate = 1.0;  // EM from a random start always finds the principal subspace

// n x p data with a known, well separated spectrum: Z diag(s) V^T + noise + mean.
Eigen::MatrixXd spectrumData(int n, int p, unsigned seed, double noise = 0.05) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto gaussian = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) M(i, j) = normal(rng);
    return M;
  };
  const Eigen::VectorXd s = (Eigen::VectorXd(6) << 10.0, 6.0, 4.0, 2.5, 1.5, 1.0).finished();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(gaussian(p, 6));
  const Eigen::MatrixXd V = qr.householderQ() * Eigen::MatrixXd::Identity(p, 6);
  Eigen::MatrixXd Y = gaussian(n, 6) * s.asDiagonal() * V.transpose() + noise * gaussian(n, p);
  Y.rowwise() += Eigen::RowVectorXd::LinSpaced(p, -3.0, 5.0);
  return Y;
}

double subspaceSine(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {  // orthonormal columns
  const Eigen::MatrixXd R = B - A * (A.transpose() * B);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(R).singularValues()(0);
}

TEST(PcaEm, MatchesTheSvd) {
  const Eigen::MatrixXd Y = spectrumData(40, 12, 1);
  const int q = 4;
  const PcaEmResult r = pcaEm(Y, q);
  ASSERT_EQ(r.status, PcaEmStatus::kConverged) << r.reason;
  const Eigen::MatrixXd Yc = Y.rowwise() - Y.colwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Yc, Eigen::ComputeThinV);
  const Eigen::VectorXd variances = svd.singularValues().array().square() / 39.0;
  std::cout << "[ info ] PCA-EM: " << r.iterations << " iterations, variances " << r.variances.transpose() << "\n";
  ASSERT_EQ(r.basis.rows(), 12);
  ASSERT_EQ(r.basis.cols(), q);
  EXPECT_LT((r.basis.transpose() * r.basis - Eigen::MatrixXd::Identity(q, q)).cwiseAbs().maxCoeff(), 1e-12);
  for (int k = 0; k < q; ++k) {
    EXPECT_NEAR(r.variances(k), variances(k), kVarianceRelTol * variances(k)) << k;
    const double cosine = std::abs(r.basis.col(k).dot(svd.matrixV().col(k)));
    EXPECT_NEAR(cosine, 1.0, kAxisTol) << k;
  }
  EXPECT_LT(subspaceSine(svd.matrixV().leftCols(q), r.basis), kSubspaceTol);
  EXPECT_NEAR(r.total_variance, variances.sum(), 1e-9 * variances.sum());
  EXPECT_NEAR(r.explained_ratio.sum(), variances.head(q).sum() / variances.sum(), 1e-9);
  EXPECT_LT((r.mean - Y.colwise().mean().transpose()).norm(), 1e-12);
}

TEST(PcaEm, ConvergesFromEverySeed) {
  const Eigen::MatrixXd Y = spectrumData(30, 20, 2);
  const PcaEmResult reference = pcaEm(Y, 3);
  ASSERT_TRUE(reference.ok());
  int successes = 0;
  constexpr int kSeeds = 20;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    PcaEmOptions o;
    o.seed = seed;
    const PcaEmResult r = pcaEm(Y, 3, o);
    if (r.status == PcaEmStatus::kConverged && subspaceSine(reference.basis, r.basis) < kSubspaceTol &&
        (r.variances - reference.variances).cwiseAbs().maxCoeff() < kVarianceRelTol * reference.variances(0))
      ++successes;
  }
  EXPECT_GE(successes, static_cast<int>(std::ceil(kSeedSuccessRate * kSeeds)));
}

TEST(PcaEm, ProjectionAndReconstruction) {
  // Rank-6 data (no noise): 6 components reconstruct every sample exactly.
  const Eigen::MatrixXd Y = spectrumData(25, 30, 3, 0.0);
  const PcaEmResult r = pcaEm(Y, 6);
  ASSERT_TRUE(r.ok()) << r.reason;
  for (Eigen::Index i = 0; i < Y.rows(); ++i) {
    const Eigen::VectorXd y = Y.row(i).transpose();
    const Eigen::VectorXd x = r.project(y);
    ASSERT_EQ(x.size(), 6);
    EXPECT_LT((r.reconstruct(x) - y).norm(), kReconstructionTol * y.norm());
  }
  const Eigen::MatrixXd X = r.projectRows(Y);
  EXPECT_LT((r.reconstructRows(X) - Y).cwiseAbs().maxCoeff(), kReconstructionTol * Y.cwiseAbs().maxCoeff());
  // The latent coordinates of the training data are centred with the component variances.
  EXPECT_LT(X.colwise().mean().cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::VectorXd latent_var = X.colwise().squaredNorm().transpose() / static_cast<double>(Y.rows() - 1);
  EXPECT_LT((latent_var - r.variances).cwiseAbs().maxCoeff(), 1e-9 * r.variances(0));
  EXPECT_NEAR(r.explained_ratio.sum(), 1.0, 1e-9);
  EXPECT_THROW(r.project(Eigen::VectorXd::Zero(29)), std::invalid_argument);
  EXPECT_THROW(r.reconstruct(Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

TEST(PcaEm, StandardiseIsInvariantToFeatureScales) {
  Eigen::MatrixXd Y = spectrumData(40, 8, 4);
  PcaEmOptions o;
  o.standardise = true;
  const PcaEmResult a = pcaEm(Y, 3, o);
  Eigen::VectorXd factors = Eigen::VectorXd::LinSpaced(8, 0.001, 1000.0);
  Y = Y * factors.asDiagonal();
  const PcaEmResult b = pcaEm(Y, 3, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(subspaceSine(a.basis, b.basis), kSubspaceTol);
  EXPECT_LT((a.variances - b.variances).cwiseAbs().maxCoeff(), 1e-8 * a.variances(0));
  EXPECT_NEAR(b.total_variance, 8.0, 1e-9);  // unit variance per feature
}

TEST(PcaEm, ChooseComponentsForTheVarianceFraction) {
  const Eigen::VectorXd ratios = (Eigen::VectorXd(4) << 0.6, 0.3, 0.06, 0.04).finished();
  EXPECT_EQ(chooseComponents(ratios, 0.95), 3);
  EXPECT_EQ(chooseComponents(ratios, 0.5), 1);
  EXPECT_EQ(chooseComponents(ratios, 0.85), 2);
  EXPECT_EQ(chooseComponents(ratios.head(2), 0.95), 2);  // not reached: all given
  EXPECT_THROW(chooseComponents(ratios, 0.0), std::invalid_argument);
  EXPECT_THROW(chooseComponents(ratios, 1.5), std::invalid_argument);
  // On data: the smallest q reaching 95 %.
  const PcaEmResult r = pcaEm(spectrumData(60, 12, 5), 6);
  ASSERT_TRUE(r.ok());
  const int q = chooseComponents(r.explained_ratio, 0.95);
  EXPECT_GE(r.explained_ratio.head(q).sum(), 0.95);
  EXPECT_LT(r.explained_ratio.head(q - 1).sum(), 0.95);
}

TEST(PcaEm, BadInputIsInvalidInputNamingIt) {
  const Eigen::MatrixXd Y = spectrumData(10, 5, 6);
  auto expectInvalid = [](const PcaEmResult& r, const std::string& names) {
    EXPECT_EQ(r.status, PcaEmStatus::kInvalidInput) << names;
    EXPECT_NE(r.reason.find(names), std::string::npos) << "reason '" << r.reason << "' does not name " << names;
    EXPECT_FALSE(r.ok());
  };
  expectInvalid(pcaEm(Eigen::MatrixXd(0, 5), 1), "at least 2 samples");
  expectInvalid(pcaEm(Y.topRows(1), 1), "at least 2 samples");
  expectInvalid(pcaEm(Eigen::MatrixXd(4, 0), 1), "features");
  Eigen::MatrixXd bad = Y;
  bad(3, 2) = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(pcaEm(bad, 2), "non-finite value in row 3");
  expectInvalid(pcaEm(Y, 0), "q must be in [1, 5]");
  expectInvalid(pcaEm(Y, 6), "q must be in [1, 5]");
  expectInvalid(pcaEm(Y.topRows(3), 3), "q must be in [1, 2]");
  expectInvalid(pcaEm(Eigen::MatrixXd::Ones(6, 5), 2), "no variance");
  PcaEmOptions o;
  o.max_iterations = 0;
  expectInvalid(pcaEm(Y, 2, o), "max_iterations");
  o = PcaEmOptions{};
  o.tolerance = -1.0;
  expectInvalid(pcaEm(Y, 2, o), "tolerance");
  // A cap is not an error.
  o = PcaEmOptions{};
  o.max_iterations = 2;
  o.tolerance = 0.0;
  const PcaEmResult capped = pcaEm(Y, 2, o);
  EXPECT_EQ(capped.status, PcaEmStatus::kMaxIterations);
  EXPECT_EQ(capped.iterations, 2);
  EXPECT_TRUE(capped.ok());
}

}  // namespace
}  // namespace dualpick::shape
