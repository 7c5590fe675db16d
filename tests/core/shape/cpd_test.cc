#include "dualpick/core/shape/cpd.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "core/shape/shape_test_clouds.h"

namespace dualpick::shape {
namespace {

using testing::rmsRowDistance;
using testing::testBumps;
using testing::testObject;

constexpr double kTargetNoise = 0.0005;        // m, per coordinate
constexpr double kModerateAmplitude = 0.01;    // m: bumps with peaks of 13 mm on a 0.35 m object
constexpr double kLargeAmplitude = 0.02;       // m: peaks of 26 mm, beyond RA-L's initial sigma (8 mm)
constexpr double kRecoveryRmsTol = 0.0015;     // m: moved template vs ground truth (noise 0.5 mm)
constexpr double kLowRankVsExactTol = 1e-4;    // m: low-rank moved template vs exact
constexpr double kHalfObservedRmsTol = 0.004;  // m: half target, on the observed half
constexpr double kHalfWholeRmsTol = 0.006;     // m: half target, whole template (stiffer field, beta 2)
constexpr double kOutlierRmsTol = 0.002;       // m: 10 % outliers with w = 0.1
constexpr double kEquationsTol = 1e-10;        // m: against the direct implementation
constexpr double kSameFieldTol = 1e-9;         // m: equivalent formulations of one registration
constexpr double kRigidAngleTol = 0.5 * testing::kPi / 180.0;  // rad
constexpr double kRigidTranslationTol = 0.002;                 // m
constexpr double kRigidScaleTol = 0.005;
constexpr double kRigidSuccessRate = 0.95;
constexpr int kLowRank = 80;

struct Case {
  Eigen::MatrixXd Y, truth, X;
};

// Template Y (the test object), its known deformation Y + v(Y) (Gaussian bumps), and the target:
// the deformed points with noise, shuffled.
Case deformedCase(int m, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  Case c;
  c.Y = testObject(m);
  c.truth = c.Y + testBumps(amplitude)(c.Y);
  c.X = testing::shuffledRows(c.truth + testing::gaussianNoise(m, kTargetNoise, rng), rng);
  return c;
}

double peakDisplacement(const Case& c) { return (c.truth - c.Y).rowwise().norm().maxCoeff(); }

// Non-rigid CPD written out directly from the equations (dense P, Eq. 6 with the CPD paper's
// outlier constant, Eq. 7 by LU, the sigma^2 update), normalised by the template.
Eigen::MatrixXd directNonRigidCpd(const Eigen::MatrixXd& X0, const Eigen::MatrixXd& Y0, const NonRigidCpdOptions& o,
                                  double& sigma2_out) {
  const Eigen::RowVector3d mean = Y0.colwise().mean();
  const double s = std::sqrt((Y0.rowwise() - mean).squaredNorm() / static_cast<double>(Y0.rows()));
  const Eigen::MatrixXd X = (X0.rowwise() - mean) / s;
  const Eigen::MatrixXd Y = (Y0.rowwise() - mean) / s;
  const Eigen::Index M = Y.rows(), N = X.rows();
  Eigen::MatrixXd G(M, M);
  for (Eigen::Index i = 0; i < M; ++i)
    for (Eigen::Index j = 0; j < M; ++j) G(i, j) = std::exp(-(Y.row(i) - Y.row(j)).squaredNorm() / (2 * o.beta * o.beta));
  Eigen::MatrixXd T = Y;
  double sigma2 = o.sigma2_init;
  for (int it = 0; it < o.max_iterations; ++it) {
    Eigen::MatrixXd P(M, N);
    const double c = std::pow(2 * testing::kPi * sigma2, 1.5) * o.w / (1 - o.w) * double(M) / double(N);
    for (Eigen::Index n = 0; n < N; ++n) {
      double den = c;
      for (Eigen::Index m = 0; m < M; ++m) den += P(m, n) = std::exp(-(X.row(n) - T.row(m)).squaredNorm() / (2 * sigma2));
      P.col(n) /= den;
    }
    const Eigen::VectorXd p1 = P.rowwise().sum(), pt1 = P.colwise().sum().transpose();
    const Eigen::MatrixXd PX = P * X;
    Eigen::MatrixXd A = G;
    A.diagonal() += o.lambda * sigma2 * p1.cwiseInverse();
    const Eigen::MatrixXd W = A.partialPivLu().solve(p1.cwiseInverse().asDiagonal() * PX - Y);
    T = Y + G * W;
    sigma2 = (pt1.dot(X.rowwise().squaredNorm()) - 2 * PX.cwiseProduct(T).sum() + p1.dot(T.rowwise().squaredNorm())) /
             (p1.sum() * 3);
  }
  sigma2_out = sigma2 * s * s;
  return (T * s).rowwise() + mean;
}

TEST(NonRigidCpd, MatchesDirectImplementationOfTheEquations) {
  const Case c = deformedCase(150, kModerateAmplitude, 7);
  NonRigidCpdOptions o;
  o.w = 0.05;
  o.max_iterations = 30;
  o.tolerance = 0.0;  // run all 30
  double sigma2_direct = 0.0;
  const Eigen::MatrixXd direct = directNonRigidCpd(c.X, c.Y, o, sigma2_direct);
  const NonRigidCpdResult r = nonRigidCpd(c.X, c.Y, o);
  ASSERT_EQ(r.status, CpdStatus::kMaxIterations) << r.reason;
  EXPECT_EQ(r.iterations, 30);
  EXPECT_LT(rmsRowDistance(r.moved, direct), kEquationsTol);
  EXPECT_NEAR(r.sigma2, sigma2_direct, 1e-12);
}

TEST(NonRigidCpd, RecoversKnownSmoothDeformationWithRalDefaults) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Case c = deformedCase(600, kModerateAmplitude, seed);
    const NonRigidCpdResult r = nonRigidCpd(c.X, c.Y);
    ASSERT_EQ(r.status, CpdStatus::kConverged) << r.reason;
    const double after = rmsRowDistance(r.moved, c.truth);
    std::cout << "[ info ] non-rigid exact, seed " << seed << ": rms " << rmsRowDistance(c.Y, c.truth) << " (peak "
              << peakDisplacement(c) << ") -> " << after << " m, " << r.iterations << " iterations, " << r.seconds
              << " s\n";
    EXPECT_LT(after, kRecoveryRmsTol) << "seed " << seed;
    EXPECT_LT(rmsRowDistance(r.field.warpPoints(c.Y), r.moved), kSameFieldTol);
    EXPECT_LT(rmsRowDistance(r.field.displacements(c.Y), r.moved - c.Y), kSameFieldTol);
    EXPECT_EQ(r.W.rows(), c.Y.rows());
    EXPECT_EQ(r.W, r.field.weights());
  }
}

TEST(NonRigidCpd, RecoversLargerDeformationWithEstimatedSigma2) {
  // RA-L's sigma^2 = 0.01 (sigma = 8 mm here) is for pre-aligned, similar shapes; larger
  // displacements need the CPD paper's data-estimated start.
  NonRigidCpdOptions o;
  o.sigma2_init = 0.0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Case c = deformedCase(300, kLargeAmplitude, seed);
    const NonRigidCpdResult r = nonRigidCpd(c.X, c.Y, o);
    ASSERT_TRUE(r.ok()) << r.reason;
    const double after = rmsRowDistance(r.moved, c.truth);
    std::cout << "[ info ] non-rigid, sigma2 estimated, seed " << seed << ": rms " << rmsRowDistance(c.Y, c.truth)
              << " (peak " << peakDisplacement(c) << ") -> " << after << " m, " << r.iterations << " iterations\n";
    EXPECT_LT(after, kRecoveryRmsTol) << "seed " << seed;
  }
}

TEST(NonRigidCpd, LowRankMatchesExact) {
  const Case c = deformedCase(600, kModerateAmplitude, 2);
  NonRigidCpdOptions o;
  const NonRigidCpdResult exact = nonRigidCpd(c.X, c.Y, o);
  o.low_rank = kLowRank;
  const NonRigidCpdResult r = nonRigidCpd(c.X, c.Y, o);
  ASSERT_EQ(r.status, CpdStatus::kConverged) << r.reason;
  const double after = rmsRowDistance(r.moved, c.truth);
  std::cout << "[ info ] non-rigid low-rank " << r.low_rank_used << ": rms " << after << " m (exact "
            << rmsRowDistance(exact.moved, c.truth) << "), " << r.iterations << " iterations, " << r.seconds
            << " s (exact " << exact.seconds << " s), low-rank vs exact " << rmsRowDistance(r.moved, exact.moved)
            << " m\n";
  EXPECT_EQ(r.low_rank_used, kLowRank);
  EXPECT_LT(after, kRecoveryRmsTol);
  EXPECT_LT(rmsRowDistance(r.moved, exact.moved), kLowRankVsExactTol);
  // W = Q Z is the minimum-norm weight: the exact kernel reproduces the low-rank moved template.
  EXPECT_LT(rmsRowDistance(r.field.warpPoints(c.Y), r.moved), kSameFieldTol);
  o.low_rank = 600;  // >= M: exact
  EXPECT_EQ(nonRigidCpd(c.X, c.Y, o).low_rank_used, 0);
}

TEST(NonRigidCpd, HalfTargetStaysReasonable) {
  // Half of the deformed object observed (one side of each coordinate plane in turn).
  for (int axis = 0; axis < 3; ++axis) {
    Case c = deformedCase(600, kModerateAmplitude, 3);
    std::mt19937 rng(30 + static_cast<unsigned>(axis));
    const Eigen::MatrixXd noisy = c.truth + testing::gaussianNoise(c.truth.rows(), kTargetNoise, rng);
    std::vector<Eigen::Index> seen, unseen;
    for (Eigen::Index i = 0; i < c.Y.rows(); ++i) (c.Y(i, axis) >= 0.0 ? seen : unseen).push_back(i);
    Eigen::MatrixXd X(static_cast<Eigen::Index>(seen.size()), 3);
    for (std::size_t i = 0; i < seen.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = noisy.row(seen[i]);
    X = testing::shuffledRows(X, rng);
    auto rms = [&](const Eigen::MatrixXd& moved, const std::vector<Eigen::Index>& rows) {
      double s = 0.0;
      for (Eigen::Index i : rows) s += (moved.row(i) - c.truth.row(i)).squaredNorm();
      return std::sqrt(s / static_cast<double>(rows.size()));
    };
    NonRigidCpdOptions o;
    o.w = 0.1;
    const NonRigidCpdResult ral = nonRigidCpd(X, c.Y, o);
    o.beta = 2.0;
    const NonRigidCpdResult stiff = nonRigidCpd(X, c.Y, o);
    ASSERT_TRUE(ral.ok() && stiff.ok()) << ral.reason << stiff.reason;
    std::cout << "[ info ] half target (axis " << axis << ", " << X.rows() << " of " << c.Y.rows()
              << " points): beta 1: observed " << rms(ral.moved, seen) << " m, unobserved " << rms(ral.moved, unseen)
              << " m; beta 2: observed " << rms(stiff.moved, seen) << " m, unobserved " << rms(stiff.moved, unseen)
              << " m (undeformed " << rmsRowDistance(c.Y, c.truth) << " m)\n";
    // RA-L's beta = 1 fits what is seen, but drags the unobserved half (CPD's known weakness on
    // partial views, which RA-L's latent registration addresses); a stiffer field keeps it.
    EXPECT_LT(rms(ral.moved, seen), kHalfObservedRmsTol) << "axis " << axis;
    EXPECT_LT(rms(stiff.moved, seen), kHalfObservedRmsTol) << "axis " << axis;
    EXPECT_LT(rmsRowDistance(stiff.moved, c.truth), kHalfWholeRmsTol) << "axis " << axis;
  }
}

TEST(NonRigidCpd, OutliersWithOutlierWeight) {
  Case c = deformedCase(600, kModerateAmplitude, 4);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  Eigen::MatrixXd X(c.X.rows() + 60, 3);
  X.topRows(c.X.rows()) = c.X;
  for (Eigen::Index i = c.X.rows(); i < X.rows(); ++i) X.row(i) << u(rng), u(rng), u(rng);
  NonRigidCpdOptions o;
  o.w = 0.1;
  const NonRigidCpdResult r = nonRigidCpd(X, c.Y, o);
  ASSERT_TRUE(r.ok()) << r.reason;
  o.w = 0.0;
  const NonRigidCpdResult plain = nonRigidCpd(X, c.Y, o);
  std::cout << "[ info ] 10 % outliers: w 0.1 rms " << rmsRowDistance(r.moved, c.truth) << " m, w 0 rms "
            << rmsRowDistance(plain.moved, c.truth) << " m\n";
  EXPECT_LT(rmsRowDistance(r.moved, c.truth), kOutlierRmsTol);
}

TEST(NonRigidCpd, NormalisationIsASharedSimilarity) {
  const Case c = deformedCase(300, kModerateAmplitude, 5);
  NonRigidCpdOptions o;
  const NonRigidCpdResult r = nonRigidCpd(c.X, c.Y, o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.field.beta(), o.beta * r.normalisation.scale, 1e-15);
  EXPECT_NEAR(r.sigma2, r.sigma2_normalised * r.normalisation.scale * r.normalisation.scale, 1e-18);
  // The same registration in metric units, unnormalised: beta in m, sigma2 in m^2 and lambda in
  // 1/m^2 (lambda sigma^2 is dimensionless in Eq. 7).
  const double s = r.normalisation.scale;
  NonRigidCpdOptions metric = o;
  metric.normalise = false;
  metric.beta = o.beta * s;
  metric.sigma2_init = o.sigma2_init * s * s;
  metric.lambda = o.lambda / (s * s);
  const NonRigidCpdResult m = nonRigidCpd(c.X, c.Y, metric);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m.iterations, r.iterations);
  EXPECT_LT(rmsRowDistance(m.moved, r.moved), kSameFieldTol);
  EXPECT_LT((m.W - r.W).cwiseAbs().maxCoeff(), 1e-6 * r.W.cwiseAbs().maxCoeff());
  // Moving both clouds far away changes nothing but the offset (W, sigma2 unchanged).
  const Eigen::RowVector3d offset(3.0, -2.0, 1.5);
  const NonRigidCpdResult shifted = nonRigidCpd(c.X.rowwise() + offset, c.Y.rowwise() + offset, o);
  ASSERT_TRUE(shifted.ok());
  EXPECT_LT(rmsRowDistance(shifted.moved.rowwise() - offset, r.moved), kSameFieldTol);
  EXPECT_LT((shifted.W - r.W).cwiseAbs().maxCoeff(), 1e-6 * r.W.cwiseAbs().maxCoeff());
}

TEST(NonRigidCpd, StopsAtTheCaps) {
  const Case c = deformedCase(200, kModerateAmplitude, 6);
  NonRigidCpdOptions o;
  o.max_iterations = 3;
  NonRigidCpdResult r = nonRigidCpd(c.X, c.Y, o);
  EXPECT_EQ(r.status, CpdStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_NE(r.reason.find("max_iterations"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.ok());
  o.max_iterations = 1000;
  o.max_seconds = 1e-9;
  r = nonRigidCpd(c.X, c.Y, o);
  EXPECT_EQ(r.status, CpdStatus::kTimeLimit);
  EXPECT_NE(r.reason.find("max_seconds"), std::string::npos) << r.reason;
  EXPECT_EQ(r.moved.rows(), c.Y.rows());
  // A target far outside the template with an outlier weight: every point is an outlier.
  o = NonRigidCpdOptions{};
  o.w = 0.1;
  r = nonRigidCpd(c.X.rowwise() + Eigen::RowVector3d(10.0, 0.0, 0.0), c.Y, o);
  EXPECT_EQ(r.status, CpdStatus::kDegenerate);
  EXPECT_NE(r.reason.find("posterior"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.ok());
  // Identical clouds: an exact fit, sigma^2 reaches its floor.
  o = NonRigidCpdOptions{};
  r = nonRigidCpd(c.Y, c.Y, o);
  EXPECT_EQ(r.status, CpdStatus::kConverged);
  EXPECT_LT(rmsRowDistance(r.moved, c.Y), 1e-6);
}

TEST(NonRigidCpd, LargeCloudTiming) {
  // Timing is printed for the report, not asserted. At this density (about 6 mm spacing, below
  // RA-L's initial sigma of 8 mm) the fitted surface may slide along itself by about a point
  // spacing, so the correspondence error is only required to shrink.
  const Case c = deformedCase(1500, kModerateAmplitude, 8);
  NonRigidCpdOptions o;
  o.max_iterations = 50;
  o.tolerance = 0.0;
  o.low_rank = 100;
  const NonRigidCpdResult r = nonRigidCpd(c.X, c.Y, o);
  ASSERT_TRUE(r.ok()) << r.reason;
  std::cout << "[ info ] non-rigid 1500 x 1500, 50 iterations, low_rank " << r.low_rank_used << ": " << r.seconds
            << " s (rms " << rmsRowDistance(r.moved, c.truth) << " m)\n";
  EXPECT_EQ(r.iterations, 50);
  EXPECT_LT(rmsRowDistance(r.moved, c.truth), 0.5 * rmsRowDistance(c.Y, c.truth));
}

void expectInvalid(const NonRigidCpdResult& r, const std::string& names) {
  EXPECT_EQ(r.status, CpdStatus::kInvalidInput) << names;
  EXPECT_NE(r.reason.find(names), std::string::npos) << "reason '" << r.reason << "' does not name " << names;
  EXPECT_FALSE(r.ok());
}

TEST(NonRigidCpd, BadInputIsInvalidInputNamingIt) {
  const Eigen::MatrixXd Y = testObject(50);
  const Eigen::MatrixXd X = Y;
  expectInvalid(nonRigidCpd(Eigen::MatrixXd(0, 3), Y), "target X");
  expectInvalid(nonRigidCpd(X, Eigen::MatrixXd(0, 3)), "template Y");
  expectInvalid(nonRigidCpd(X.leftCols(2), Y), "target X has 2 columns");
  expectInvalid(nonRigidCpd(X, Eigen::MatrixXd(Y.rows(), 4)), "template Y has 4 columns");
  Eigen::MatrixXd bad = X;
  bad(7, 1) = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(nonRigidCpd(bad, Y), "target X has a non-finite value in row 7");
  bad = Y;
  bad(3, 2) = std::numeric_limits<double>::infinity();
  expectInvalid(nonRigidCpd(X, bad), "template Y has a non-finite value in row 3");
  expectInvalid(nonRigidCpd(X, Eigen::MatrixXd::Ones(10, 3)), "zero extent");
  auto with = [&](auto edit) {
    NonRigidCpdOptions o;
    edit(o);
    return nonRigidCpd(X, Y, o);
  };
  expectInvalid(with([](NonRigidCpdOptions& o) { o.beta = 0.0; }), "beta");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.beta = std::numeric_limits<double>::quiet_NaN(); }), "beta");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.lambda = -3.0; }), "lambda");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.sigma2_init = -0.01; }), "sigma2_init");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.w = 1.0; }), "options.w");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.w = -0.1; }), "options.w");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.max_iterations = 0; }), "max_iterations");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.tolerance = std::numeric_limits<double>::quiet_NaN(); }),
                "tolerance");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.max_seconds = -1.0; }), "max_seconds");
  expectInvalid(with([](NonRigidCpdOptions& o) { o.low_rank = -5; }), "low_rank");
}

// ---- rigid ----

TEST(RigidCpd, RecoversPoseOverSeeds) {
  const Eigen::MatrixXd Y = testObject(400);
  int successes = 0;
  constexpr int kSeeds = 20;
  double worst_angle = 0.0, worst_translation = 0.0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937 rng(seed);
    const Eigen::Matrix3d R = testing::randomRotation(35.0 * testing::kPi / 180.0, rng);
    std::uniform_real_distribution<double> u(-0.03, 0.03);
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    // Target: 80 % of the points (a random subset), moved, with 1 mm noise, shuffled.
    std::uniform_real_distribution<double> keep(0.0, 1.0);
    const Eigen::MatrixXd subset = testing::selectRows(Y, [&](const Eigen::Vector3d&) { return keep(rng) < 0.8; });
    Eigen::MatrixXd X = (subset * R.transpose()).rowwise() + t.transpose();
    X += testing::gaussianNoise(X.rows(), 0.001, rng);
    X = testing::shuffledRows(X, rng);
    const RigidCpdResult r = rigidCpd(X, Y);
    ASSERT_TRUE(r.ok()) << r.reason;
    const double angle = testing::rotationAngle(r.R, R);
    const double dt = (r.t - t).norm();
    worst_angle = std::max(worst_angle, angle);
    worst_translation = std::max(worst_translation, dt);
    EXPECT_NEAR(r.scale, 1.0, 0.0);
    EXPECT_NEAR(r.R.determinant(), 1.0, 1e-12);
    if (angle < kRigidAngleTol && dt < kRigidTranslationTol) ++successes;
  }
  std::cout << "[ info ] rigid CPD: " << successes << " / " << kSeeds << " (worst " << worst_angle * 180.0 / testing::kPi
            << " deg, " << worst_translation << " m)\n";
  EXPECT_GE(successes, static_cast<int>(std::ceil(kRigidSuccessRate * kSeeds)));
}

TEST(RigidCpd, RecoversScaleWhenAsked) {
  const Eigen::MatrixXd Y = testObject(300);
  std::mt19937 rng(11);
  const Eigen::Matrix3d R = testing::randomRotation(0.4, rng);
  const Eigen::Vector3d t(0.02, -0.01, 0.015);
  const double s = 1.15;
  const Eigen::MatrixXd X = testing::shuffledRows(((s * Y * R.transpose()).rowwise() + t.transpose()) +
                                                      testing::gaussianNoise(Y.rows(), 0.0005, rng),
                                                  rng);
  RigidCpdOptions o;
  o.estimate_scale = true;
  const RigidCpdResult r = rigidCpd(X, Y, o);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(r.scale, s, kRigidScaleTol);
  EXPECT_LT(testing::rotationAngle(r.R, R), kRigidAngleTol);
  EXPECT_LT((r.t - t).norm(), kRigidTranslationTol);
  EXPECT_LT(rmsRowDistance((Y * r.transform().linear().transpose()).rowwise() + r.transform().translation().transpose(),
                           r.moved),
            1e-12);
}

TEST(RigidCpd, BadInputIsInvalidInputNamingIt) {
  const Eigen::MatrixXd Y = testObject(50);
  auto expectInvalidRigid = [](const RigidCpdResult& r, const std::string& names) {
    EXPECT_EQ(r.status, CpdStatus::kInvalidInput) << names;
    EXPECT_NE(r.reason.find(names), std::string::npos) << "reason '" << r.reason << "' does not name " << names;
  };
  expectInvalidRigid(rigidCpd(Eigen::MatrixXd(0, 3), Y), "target X");
  expectInvalidRigid(rigidCpd(Y, Eigen::MatrixXd(0, 3)), "template Y");
  expectInvalidRigid(rigidCpd(Y.leftCols(2), Y), "columns");
  Eigen::MatrixXd bad = Y;
  bad(0, 0) = std::numeric_limits<double>::quiet_NaN();
  expectInvalidRigid(rigidCpd(bad, Y), "non-finite");
  RigidCpdOptions o;
  o.w = 2.0;
  expectInvalidRigid(rigidCpd(Y, Y, o), "options.w");
  o = RigidCpdOptions{};
  o.max_iterations = -1;
  expectInvalidRigid(rigidCpd(Y, Y, o), "max_iterations");
  o = RigidCpdOptions{};
  o.tolerance = -1.0;
  expectInvalidRigid(rigidCpd(Y, Y, o), "tolerance");
}

}  // namespace
}  // namespace dualpick::shape
