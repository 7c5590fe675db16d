// trainShapeSpace on a synthetic family: ellipsoid surfaces with known semi-axes, standing on
// the resting plane, with control poses that move with the shape (on the sides, at mid height).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/shape/shape_test_clouds.h"
#include "dualpick/core/shape/gaussian_kernel.h"
#include "dualpick/core/shape/shape_space.h"

namespace dualpick::shape {
namespace {

using testing::fibonacciEllipsoid;

// Tolerances of the test (m, rad), named for the report.
constexpr double kFieldTolerance = 1e-9;        // our metric field vs the CPD's own moved template
constexpr double kReconstructionTolerance = 1e-9;  // W_i from its latent, all components kept (m)
constexpr double kRegressionTranslation = 2e-3;  // regressed canonical grasp at x_i vs instance i's
constexpr double kRegressionRotation = 0.02;
constexpr double kTransferTranslation = 3e-3;  // transferGrasp(x_i) vs instance i's true control poses
constexpr double kTransferRotation = 0.03;
constexpr double kInverseResidual = 1e-4;      // warpPose(inverseWarpPose(T)) vs T
// transferGrasp(x_i) vs the true poses with 95 % of the variance kept (least squares, no longer
// interpolating), one regression per grasp variant; the blend of both variants must be this
// many times worse in rotation.
constexpr double kVariantTransferTranslation = 5e-3;
constexpr double kVariantTransferRotation = 0.06;
constexpr double kBlendPenalty = 3.0;

struct Semi {
  double a, b, c;
};
const Semi kFamily[] = {{0.10, 0.07, 0.06}, {0.08, 0.07, 0.07}, {0.12, 0.08, 0.055},
                        {0.09, 0.06, 0.065}, {0.11, 0.065, 0.06}, {0.10, 0.075, 0.07}};

Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Vector3d& approach) {
  // z along the approach (into the object), x up.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d x = (Eigen::Vector3d::UnitZ() - z.dot(Eigen::Vector3d::UnitZ()) * z).normalized();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = p;
  return T;
}

TrainingInstance instance(int i, int points = 300) {
  const Semi s = kFamily[i];
  TrainingInstance t;
  t.name = "ellipsoid_" + std::to_string(i);
  // Resting on z = 0; the Fibonacci lattice is offset per instance so no two clouds share points.
  t.cloud = fibonacciEllipsoid(points + 7 * i, Eigen::Vector3d(s.a, s.b, s.c), Eigen::Vector3d(0, 0, s.c));
  // Grasps on the sides at 30 % of the length towards +x, at mid height; pre-grasps 4 cm out.
  const double x = 0.3 * s.a, y = s.b * std::sqrt(1.0 - 0.09);
  const Eigen::Vector3d left(x, y, s.c), right(x, -y, s.c);
  t.grasp.left_grasp = pose(left, -Eigen::Vector3d::UnitY());
  t.grasp.left_pregrasp = pose(left + Eigen::Vector3d(0, 0.04, 0), -Eigen::Vector3d::UnitY());
  t.grasp.right_grasp = pose(right, Eigen::Vector3d::UnitY());
  t.grasp.right_pregrasp = pose(right - Eigen::Vector3d(0, 0.04, 0), Eigen::Vector3d::UnitY());
  t.left_anchor = left;
  t.right_anchor = right;
  return t;
}

std::vector<TrainingInstance> family() {
  std::vector<TrainingInstance> v;
  for (int i = 0; i < 6; ++i) v.push_back(instance(i));
  return v;
}

ShapeSpaceOptions smallOptions() {
  ShapeSpaceOptions o;
  o.canonical_points = 250;
  return o;
}

double rotationAngle(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(A.linear().transpose() * B.linear())).angle();
}

// Largest translation and rotation error over the four control poses.
std::pair<double, double> poseErrors(const ControlPoses& a, const ControlPoses& b) {
  const Eigen::Isometry3d* pa[4] = {&a.left_pregrasp, &a.left_grasp, &a.right_pregrasp, &a.right_grasp};
  const Eigen::Isometry3d* pb[4] = {&b.left_pregrasp, &b.left_grasp, &b.right_pregrasp, &b.right_grasp};
  double t = 0.0, r = 0.0;
  for (int k = 0; k < 4; ++k) {
    t = std::max(t, (pa[k]->translation() - pb[k]->translation()).norm());
    r = std::max(r, rotationAngle(*pa[k], *pb[k]));
  }
  return {t, r};
}

// One training run shared by the tests (all components kept, so x_i reproduces W_i).
const TrainResult& trainedAll() {
  static const TrainResult r = [] {
    ShapeSpaceOptions o = smallOptions();
    o.variance_fraction = 1.0;
    return trainShapeSpace("ellipsoid", family(), o);
  }();
  return r;
}

TEST(ShapeTraining, TrainsTheSyntheticFamily) {
  const std::vector<TrainingInstance> data = family();
  const TrainResult r = trainShapeSpace("ellipsoid", data, smallOptions());
  ASSERT_TRUE(r.ok()) << r.reason;
  const ShapeSpaceModel& m = r.model;
  EXPECT_EQ(m.category, "ellipsoid");
  ASSERT_EQ(m.training_instances.size(), data.size());
  EXPECT_GE(m.latentDimension(), 1);
  EXPECT_LE(m.latentDimension(), 5);
  EXPECT_GE(m.explained_ratio.sum(), 0.95);
  // The canonical is the chamfer medoid.
  ASSERT_EQ(r.chamfer_sums.size(), data.size());
  const auto best = std::min_element(r.chamfer_sums.begin(), r.chamfer_sums.end()) - r.chamfer_sums.begin();
  EXPECT_EQ(m.canonical_instance, data[static_cast<std::size_t>(best)].name);
  // The chamfer sums are exact (the grid search against brute force).
  for (std::size_t i = 0; i < data.size(); ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < data.size(); ++j) {
      if (j == i) continue;
      const Eigen::MatrixXd D = squaredDistances(data[i].cloud, data[j].cloud);
      sum += D.rowwise().minCoeff().array().sqrt().mean() + D.colwise().minCoeff().array().sqrt().mean();
    }
    EXPECT_NEAR(r.chamfer_sums[i], sum, 1e-12) << data[i].name;
  }
  // About canonical_points points, in the canonical's normalisation.
  EXPECT_NEAR(static_cast<double>(m.canonical.rows()), 250.0, 50.0);
  EXPECT_TRUE(m.normalisation.mean.isApprox(m.canonical.colwise().mean().transpose(), 1e-12));
  EXPECT_NEAR(m.beta, smallOptions().cpd.beta * m.normalisation.scale, 1e-15);
  // Sizes the evaluation relies on.
  EXPECT_EQ(m.w_mean.size(), 3 * m.canonical.rows());
  EXPECT_EQ(m.w_basis.rows(), 3 * m.canonical.rows());
  EXPECT_LT((m.w_basis.transpose() * m.w_basis - Eigen::MatrixXd::Identity(m.latentDimension(), m.latentDimension()))
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_EQ(m.training_latents.rows(), 6);
  ASSERT_EQ(m.grasp_regressions.size(), 1u);  // no variants named: one regression
  EXPECT_EQ(m.grasp_regressions[0].matrix.rows(), kGraspDescriptorSize);
  EXPECT_EQ(m.grasp_regressions[0].matrix.cols(), m.latentDimension());
  EXPECT_EQ(m.canonical_grasps.size(), 6u);
  // Timings: the canonical has no CPD.
  ASSERT_EQ(r.cpd_seconds.size(), 6u);
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i].name == m.canonical_instance) {
      EXPECT_EQ(r.cpd_seconds[i], 0.0);
    } else {
      EXPECT_GT(r.cpd_seconds[i], 0.0);
      EXPECT_GT(r.cpd_iterations[i], 0);
    }
  }
  EXPECT_GT(r.seconds, 0.0);
  // The latent variances are the training latents' sample variances.
  const Eigen::MatrixXd& X = m.training_latents;
  const Eigen::RowVectorXd var = (X.rowwise() - X.colwise().mean()).colwise().squaredNorm() / 5.0;
  for (int k = 0; k < m.latentDimension(); ++k) EXPECT_NEAR(var[k], m.latent_variances[k], 1e-9 * var[0]);
}

TEST(ShapeTraining, FieldMatchesTheCpdInMetres) {
  const TrainResult& r = trainedAll();
  ASSERT_TRUE(r.ok()) << r.reason;
  const ShapeSpaceModel& m = r.model;
  const std::vector<TrainingInstance> data = family();
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i].name == m.canonical_instance) continue;
    // The CPD normalising by itself uses the template's centroid and RMS radius, i.e. the same
    // normalisation; its moved template is in metres.
    const NonRigidCpdResult cpd = nonRigidCpd(data[i].cloud, m.canonical, smallOptions().cpd);
    ASSERT_TRUE(cpd.ok());
    EXPECT_NEAR(cpd.normalisation.scale, m.normalisation.scale, 1e-12);
    const DeformationField field = m.field(m.training_latents.row(static_cast<Eigen::Index>(i)).transpose());
    EXPECT_LT((field.warpedTemplate() - cpd.moved).cwiseAbs().maxCoeff(), kFieldTolerance) << data[i].name;
    EXPECT_LT((field.weights() - cpd.W).cwiseAbs().maxCoeff(), kReconstructionTolerance) << data[i].name;
    // And the fit is a real deformation: the moved template sits on the instance's surface.
    const Semi s = kFamily[i];
    const Eigen::ArrayXd x = field.warpedTemplate().col(0).array() / s.a;
    const Eigen::ArrayXd y = field.warpedTemplate().col(1).array() / s.b;
    const Eigen::ArrayXd z = (field.warpedTemplate().col(2).array() - s.c) / s.c;
    const Eigen::ArrayXd radius = (x * x + y * y + z * z).sqrt();
    EXPECT_LT((radius - 1.0).abs().mean(), 0.03) << data[i].name;
  }
}

TEST(ShapeTraining, LatentsReproduceEveryInstancesW) {
  const TrainResult& r = trainedAll();
  ASSERT_TRUE(r.ok()) << r.reason;
  const ShapeSpaceModel& m = r.model;
  EXPECT_EQ(m.latentDimension(), 5);  // n - 1: all components
  EXPECT_NEAR(m.explained_ratio.sum(), 1.0, 1e-9);
  const std::vector<TrainingInstance> data = family();
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Eigen::MatrixXd W = m.weights(m.training_latents.row(static_cast<Eigen::Index>(i)).transpose());
    if (data[i].name == m.canonical_instance) {
      EXPECT_LT(W.cwiseAbs().maxCoeff(), kReconstructionTolerance);  // the canonical's own W = 0
      EXPECT_LT((m.shape(m.training_latents.row(static_cast<Eigen::Index>(i)).transpose()) - m.canonical)
                    .cwiseAbs()
                    .maxCoeff(),
                kReconstructionTolerance);
    }
  }
}

TEST(ShapeTraining, GraspKnowledgeAtTheTrainingLatents) {
  const TrainResult& r = trainedAll();
  ASSERT_TRUE(r.ok()) << r.reason;
  const ShapeSpaceModel& m = r.model;
  const std::vector<TrainingInstance> data = family();
  for (std::size_t i = 0; i < data.size(); ++i) {
    EXPECT_LT(r.inverse_error_m[i], kInverseResidual) << data[i].name;
    EXPECT_LT(r.inverse_error_rad[i], kInverseResidual) << data[i].name;
    const Eigen::VectorXd x = m.training_latents.row(static_cast<Eigen::Index>(i)).transpose();
    const auto [rt, rr] = poseErrors(m.canonicalGrasp(x).anchors, m.canonical_grasps[i].anchors);
    EXPECT_LT(rt, kRegressionTranslation) << data[i].name;
    EXPECT_LT(rr, kRegressionRotation) << data[i].name;
    const auto [tt, tr] = poseErrors(m.transferGrasp(x), data[i].grasp);
    EXPECT_LT(tt, kTransferTranslation) << data[i].name;
    EXPECT_LT(tr, kTransferRotation) << data[i].name;
  }
  // The canonical's own grasp is its true grasp (W = 0: the inverse field is the identity).
  for (std::size_t i = 0; i < data.size(); ++i)
    if (data[i].name == m.canonical_instance) {
      const auto [t, rot] = poseErrors(handPoses(m.canonical_grasps[i]), data[i].grasp);
      EXPECT_LT(t, 1e-12);
      EXPECT_LT(rot, 1e-9);
    }
}

// Two grasp variants: the long ellipsoids (a >= 0.10) are taken by the left hand at their +x
// tip, the others on the side. One regression per variant reproduces each instance's grasp; one
// regression over both (the variant names made equal) blends the modes, 90 degrees apart.
std::vector<TrainingInstance> twoVariantFamily(bool named) {
  std::vector<TrainingInstance> v = family();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Semi s = kFamily[i];
    const bool tip = s.a >= 0.10;
    if (tip) {
      const Eigen::Vector3d left(s.a, 0.0, s.c);
      v[i].grasp.left_grasp = pose(left, -Eigen::Vector3d::UnitX());
      v[i].grasp.left_pregrasp = pose(left + Eigen::Vector3d(0.04, 0, 0), -Eigen::Vector3d::UnitX());
      v[i].left_anchor = left;
    }
    if (named) v[i].grasp_variant = tip ? "tip+side" : "side+side";
  }
  return v;
}

TEST(ShapeTraining, OneRegressionPerGraspVariant) {
  ShapeSpaceOptions o = smallOptions();
  const std::vector<TrainingInstance> data = twoVariantFamily(true);
  const TrainResult r = trainShapeSpace("ellipsoid", data, o);
  ASSERT_TRUE(r.ok()) << r.reason;
  const ShapeSpaceModel& m = r.model;
  ASSERT_EQ(m.grasp_regressions.size(), 2u);
  EXPECT_EQ(m.grasp_regressions[0].variant, "tip+side");  // first appearance
  EXPECT_EQ(m.grasp_regressions[1].variant, "side+side");
  ASSERT_EQ(m.grasp_variants.size(), data.size());
  const TrainResult blended = trainShapeSpace("ellipsoid", twoVariantFamily(false), o);
  ASSERT_TRUE(blended.ok()) << blended.reason;
  ASSERT_EQ(blended.model.grasp_regressions.size(), 1u);
  double worst_blended = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Eigen::VectorXd x = m.training_latents.row(static_cast<Eigen::Index>(i)).transpose();
    const int v = m.graspVariant(x);
    EXPECT_EQ(m.grasp_regressions[static_cast<std::size_t>(v)].variant, data[i].grasp_variant) << data[i].name;
    const auto [tt, tr] = poseErrors(m.transferGrasp(x), data[i].grasp);
    EXPECT_LT(tt, kVariantTransferTranslation) << data[i].name;
    EXPECT_LT(tr, kVariantTransferRotation) << data[i].name;
    worst = std::max(worst, tr);
    const Eigen::VectorXd xb = blended.model.training_latents.row(static_cast<Eigen::Index>(i)).transpose();
    worst_blended = std::max(worst_blended, poseErrors(blended.model.transferGrasp(xb), data[i].grasp).second);
  }
  EXPECT_GT(worst_blended, kBlendPenalty * worst);
  // An explicit variant overrides the nearest-latent choice.
  const Eigen::VectorXd x0 = m.training_latents.row(0).transpose();
  EXPECT_GT(poseErrors(m.transferGrasp(x0, 0.01, 1), data[0].grasp).second, 1.0);
  EXPECT_THROW(m.canonicalGrasp(x0, 2), std::invalid_argument);
}

// Eq. 11 alone (as printed) leaves a residual that the Newton solve and the rotation steps remove.
TEST(ShapeTraining, InverseIsExactWhereEq11IsNot) {
  ShapeSpaceOptions o = smallOptions();
  o.variance_fraction = 1.0;
  o.inverse_newton_iterations = 0;
  o.pose_refine_iterations = 0;
  const TrainResult eq11 = trainShapeSpace("ellipsoid", family(), o);
  ASSERT_TRUE(eq11.ok()) << eq11.reason;
  const TrainResult& exact = trainedAll();
  ASSERT_TRUE(exact.ok()) << exact.reason;
  const double eq11_m = *std::max_element(eq11.inverse_error_m.begin(), eq11.inverse_error_m.end());
  const double exact_m = *std::max_element(exact.inverse_error_m.begin(), exact.inverse_error_m.end());
  const double exact_rad = *std::max_element(exact.inverse_error_rad.begin(), exact.inverse_error_rad.end());
  EXPECT_GT(eq11_m, 1e-4);
  EXPECT_LT(exact_m, 1e-9);
  EXPECT_LT(exact_rad, 1e-9);
}

TEST(ShapeTraining, CanonicalByName) {
  ShapeSpaceOptions o = smallOptions();
  o.canonical = "ellipsoid_2";
  o.canonical_points = 1000;  // more than the cloud has: kept as it is
  const std::vector<TrainingInstance> data = family();
  const TrainResult r = trainShapeSpace("ellipsoid", data, o);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.model.canonical_instance, "ellipsoid_2");
  EXPECT_TRUE(r.chamfer_sums.empty());
  EXPECT_EQ(r.model.canonical, data[2].cloud);
  // Just below the cloud's size: the bisection reaches down to fine leaves without failing.
  o.canonical_points = static_cast<int>(data[2].cloud.rows()) - 1;
  const TrainResult fine = trainShapeSpace("ellipsoid", data, o);
  ASSERT_TRUE(fine.ok()) << fine.reason;
  EXPECT_NEAR(static_cast<double>(fine.model.canonical.rows()), static_cast<double>(o.canonical_points), 30.0);
}

// Two instances get a handle (a rod of points off their +y side) that the others lack: the
// symmetric medoid is a plain ellipsoid (a handle costs its owner chamfer to the four without),
// the coverage choice an instance with the handle (it covers every other surface).
TEST(ShapeTraining, CoverageChoosesAnInstanceWithEveryPart) {
  std::vector<TrainingInstance> data = family();
  for (const int i : {4, 5}) {
    const Semi s = kFamily[i];
    Eigen::MatrixXd with(data[static_cast<std::size_t>(i)].cloud.rows() + 60, 3);
    with.topRows(data[static_cast<std::size_t>(i)].cloud.rows()) = data[static_cast<std::size_t>(i)].cloud;
    for (int k = 0; k < 60; ++k)
      with.row(data[static_cast<std::size_t>(i)].cloud.rows() + k) << 0.0, s.b + 0.002 * k, s.c;
    data[static_cast<std::size_t>(i)].cloud = with;
  }
  ShapeSpaceOptions o = smallOptions();
  const TrainResult symmetric = trainShapeSpace("ellipsoid", data, o);
  ASSERT_TRUE(symmetric.ok()) << symmetric.reason;
  EXPECT_NE(symmetric.model.canonical_instance, "ellipsoid_4");
  EXPECT_NE(symmetric.model.canonical_instance, "ellipsoid_5");
  o.canonical_choice = CanonicalChoice::kCoverage;
  const TrainResult coverage = trainShapeSpace("ellipsoid", data, o);
  ASSERT_TRUE(coverage.ok()) << coverage.reason;
  EXPECT_TRUE(coverage.model.canonical_instance == "ellipsoid_4" || coverage.model.canonical_instance == "ellipsoid_5")
      << coverage.model.canonical_instance;
  // The sums are the others' mean distances to each instance (brute force).
  ASSERT_EQ(coverage.chamfer_sums.size(), data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < data.size(); ++j)
      if (j != i) sum += squaredDistances(data[j].cloud, data[i].cloud).rowwise().minCoeff().array().sqrt().mean();
    EXPECT_NEAR(coverage.chamfer_sums[i], sum, 1e-12) << data[i].name;
  }
}

TEST(ShapeTraining, CanonicalChoiceNames) {
  for (const CanonicalChoice c : {CanonicalChoice::kSymmetricChamfer, CanonicalChoice::kCoverage})
    EXPECT_EQ(canonicalChoiceFromString(toString(c)), c);
  EXPECT_THROW(canonicalChoiceFromString("medoid"), std::invalid_argument);
}

TEST(ShapeTraining, InvalidInputNamesTheInstance) {
  const ShapeSpaceOptions o = smallOptions();
  auto expectInvalid = [&](const std::vector<TrainingInstance>& data, const std::string& needle) {
    const TrainResult r = trainShapeSpace("ellipsoid", data, o);
    EXPECT_EQ(r.status, TrainStatus::kInvalidInput) << needle;
    EXPECT_NE(r.reason.find(needle), std::string::npos) << r.reason;
  };
  std::vector<TrainingInstance> few = family();
  few.resize(2);
  expectInvalid(few, "at least 3");

  std::vector<TrainingInstance> data = family();
  data[3].cloud.resize(0, 3);
  expectInvalid(data, "ellipsoid_3");

  data = family();
  data[4].cloud(10, 1) = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(data, "ellipsoid_4");

  data = family();
  data[1].cloud = Eigen::MatrixXd::Ones(20, 2);
  expectInvalid(data, "ellipsoid_1");

  data = family();
  data[5].name = "ellipsoid_0";
  expectInvalid(data, "ellipsoid_0");

  data = family();
  data[2].grasp.left_grasp.translation().x() = std::numeric_limits<double>::infinity();
  expectInvalid(data, "ellipsoid_2");

  ShapeSpaceOptions named = o;
  named.canonical = "teapot";
  const TrainResult r = trainShapeSpace("ellipsoid", family(), named);
  EXPECT_EQ(r.status, TrainStatus::kInvalidInput);
  EXPECT_NE(r.reason.find("teapot"), std::string::npos) << r.reason;
}

TEST(ShapeTraining, FailedCpdNamesTheInstance) {
  ShapeSpaceOptions o = smallOptions();
  o.canonical = "ellipsoid_0";
  o.cpd.lambda = -1.0;  // every CPD refuses it; the first one after the canonical is named
  const TrainResult r = trainShapeSpace("ellipsoid", family(), o);
  EXPECT_EQ(r.status, TrainStatus::kFailed);
  EXPECT_NE(r.reason.find("ellipsoid_1"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("lambda"), std::string::npos) << r.reason;
}

TEST(ShapeTraining, ProgressIsReportedPerInstance) {
  ShapeSpaceOptions o = smallOptions();
  std::vector<std::string> seen;
  o.progress = [&](int index, const std::string& name, double) {
    EXPECT_EQ(index, static_cast<int>(seen.size()));
    seen.push_back(name);
  };
  const TrainResult r = trainShapeSpace("ellipsoid", family(), o);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(seen, r.model.training_instances);
}

}  // namespace
}  // namespace dualpick::shape
