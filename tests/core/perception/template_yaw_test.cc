#include "dualpick/core/perception/template_yaw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace dualpick::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kYawTol = 0.08;        // rad: the yaw found, another instance seen from one side
constexpr double kSuccessRate = 0.9;    // of the seeds
constexpr int kSeeds = 20;

// An asymmetric object, origin on its resting plane: a body, a long thin spout to +x up high and
// a short handle to -x (a watering can's layout), points on their surfaces.
Eigen::MatrixXd canShape(double scale, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 900; ++i) {  // body: a cylinder of radius 0.07, height 0.2
    const double a = kPi * u(rng), z = 0.1 + 0.1 * u(rng);
    pts.emplace_back(0.07 * std::cos(a), 0.07 * std::sin(a), z);
  }
  for (int i = 0; i < 200; ++i) {  // spout: a 1 cm tube from the body up to x 0.22
    const double s = 0.5 + 0.5 * u(rng), a = kPi * u(rng);
    pts.emplace_back(0.06 + 0.16 * s, 0.01 * std::cos(a), 0.08 + 0.12 * s + 0.01 * std::sin(a));
  }
  for (int i = 0; i < 150; ++i) {  // handle: a bar at -x
    const double s = u(rng), a = kPi * u(rng);
    pts.emplace_back(-0.11 + 0.012 * std::cos(a), 0.012 * std::sin(a), 0.12 + 0.06 * s);
  }
  Eigen::MatrixXd P(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = scale * pts[i].transpose();
  return P;
}

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.8);
  return T;
}

// The side of the posed shape that faces a camera at the base origin, with noise.
Eigen::MatrixXd view(const Eigen::MatrixXd& object, const Eigen::Isometry3d& T, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.002);
  const Eigen::Vector3d centre = T.translation();
  std::vector<Eigen::Vector3d> seen;
  for (Eigen::Index i = 0; i < object.rows(); ++i) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(object.row(i).transpose());
    Eigen::Vector3d towards = -p;
    towards.z() = 0.0;
    Eigen::Vector3d out = p - centre;
    out.z() = 0.0;
    if (out.dot(towards.normalized()) > -0.02) seen.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  Eigen::MatrixXd P(static_cast<Eigen::Index>(seen.size()), 3);
  for (size_t i = 0; i < seen.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = seen[i].transpose();
  return P;
}

double yawOf(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

TEST(TemplateYaw, FindsTheYawFromAnyStartOnAPartialViewOfAnotherInstance) {
  int good = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    const Eigen::MatrixXd templ = canShape(1.0, rng);
    std::uniform_real_distribution<double> yaw(-kPi, kPi), scale(0.92, 1.08);
    const Eigen::Isometry3d truth = pose(0.9, 0.1, yaw(rng));
    const Eigen::MatrixXd seen = view(canShape(scale(rng), rng), truth, rng);
    // The initial pose: the right origin within 1 cm, any yaw.
    Eigen::Isometry3d initial = pose(0.9 + 0.01, 0.1 - 0.005, yaw(rng));
    const TemplateYawResult r = fitTemplateYaw(seen, templ, initial);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_TRUE(r.T_base_object.translation().isApprox(initial.translation())) << "the translation is kept";
    EXPECT_NEAR(std::remainder(yawOf(r.T_base_object) - yawOf(initial) - r.yaw_change, 2 * kPi), 0.0, 1e-9);
    good += std::abs(std::remainder(yawOf(r.T_base_object) - yawOf(truth), 2 * kPi)) < kYawTol;
  }
  EXPECT_GE(good, static_cast<int>(std::ceil(kSuccessRate * kSeeds))) << good << " of " << kSeeds;
}

TEST(TemplateYaw, BadInputGivesAStatusAndBadOptionsThrow) {
  std::mt19937 rng(1);
  const Eigen::MatrixXd templ = canShape(1.0, rng);
  const Eigen::Isometry3d T = pose(0.9, 0.0, 0.3);
  EXPECT_EQ(fitTemplateYaw(Eigen::MatrixXd(5, 3), templ, T).status, PoseStatus::kTooFewPoints);
  Eigen::MatrixXd nan = view(templ, T, rng);
  nan(0, 0) = std::nan("");
  const TemplateYawResult bad = fitTemplateYaw(nan, templ, T);
  EXPECT_EQ(bad.status, PoseStatus::kBadInput);
  EXPECT_NE(bad.reason.find("observed points"), std::string::npos) << bad.reason;
  EXPECT_EQ(fitTemplateYaw(view(templ, T, rng), Eigen::MatrixXd(3, 2), T).status, PoseStatus::kBadInput);
  // Points nowhere near the template's placement: no start finds them.
  const TemplateYawResult far = fitTemplateYaw(view(templ, pose(0.9, 1.0, 0.0), rng), templ, T);
  EXPECT_EQ(far.status, PoseStatus::kDegenerate);
  EXPECT_FALSE(far.reason.empty());
  TemplateYawOptions o;
  o.truncation = 0.0;
  try {
    fitTemplateYaw(view(templ, T, rng), templ, T, o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("truncation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::perception
