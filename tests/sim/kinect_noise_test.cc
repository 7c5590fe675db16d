// Tests of the Kinect v2 noise model on synthetic depth images (no rendering).
#include "dualpick/sim/kinect_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dualpick::sim {
namespace {

using robot::CameraIntrinsics;

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kSeed = 1234;
constexpr double kSigmaRelTol = 0.05;     // sample std vs model over ~10^4..10^5 pixels
constexpr double kAngleTolRad = 1.0 * kPi / 180.0;
constexpr double kLateralStdLow = 0.75;   // std of round(N(0, 0.8^2)) is ~0.85 px
constexpr double kLateralStdHigh = 0.95;

// Depth of the plane through p0 with normal n (optical frame), seen at every pixel; 0 behind.
std::vector<float> planeDepth(const CameraIntrinsics& in, const Eigen::Vector3d& n, const Eigen::Vector3d& p0) {
  std::vector<float> depth(static_cast<size_t>(in.width * in.height), 0.0f);
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      const Eigen::Vector3d ray = in.backProject(u, v, 1.0);
      const double denom = n.dot(ray);
      if (std::abs(denom) < 1e-9) continue;
      const double z = n.dot(p0) / denom;
      if (z > 0) depth[static_cast<size_t>(v * in.width + u)] = static_cast<float>(z);
    }
  return depth;
}

// Plane through (0, 0, z0) whose normal is tilted by `deg` about the optical x axis.
Eigen::Vector3d tiltedNormal(double deg) {
  const double a = deg * kPi / 180.0;
  return {0.0, std::sin(a), -std::cos(a)};
}

KinectNoiseOptions axialOnly() {
  KinectNoiseOptions o;
  o.seed = kSeed;
  o.lateral_sigma_px = 0.0;
  o.dropout_rate = 0.0;
  return o;
}

// Pixels of a central window (half size h) around the principal point.
template <typename F>
void forCentre(const CameraIntrinsics& in, int h, F f) {
  const int cu = static_cast<int>(std::lround(in.cx));
  const int cv = static_cast<int>(std::lround(in.cy));
  for (int v = cv - h; v <= cv + h; ++v)
    for (int u = cu - h; u <= cu + h; ++u) f(u, v, static_cast<size_t>(v * in.width + u));
}

TEST(KinectAxialSigma, MatchesTheFittedModelAndGrows) {
  const KinectNoiseOptions o;
  // 1.5 - 0.5 + 0.3 = 1.3 mm at 1 m, 0 deg; 1.5 - 1.5 + 2.7 = 2.7 mm at 3 m.
  EXPECT_NEAR(kinectAxialSigma(o, 1.0, 0.0), 1.3e-3, 1e-9);
  EXPECT_NEAR(kinectAxialSigma(o, 3.0, 0.0), 2.7e-3, 1e-9);
  EXPECT_LT(kinectAxialSigma(o, 1.0, 0.0), kinectAxialSigma(o, 2.0, 0.0));
  EXPECT_LT(kinectAxialSigma(o, 2.0, 0.0), kinectAxialSigma(o, 4.0, 0.0));
  EXPECT_LT(kinectAxialSigma(o, 1.5, 0.0), kinectAxialSigma(o, 1.5, 0.5));
  EXPECT_LT(kinectAxialSigma(o, 1.5, 0.5), kinectAxialSigma(o, 1.5, 1.2));
  EXPECT_TRUE(std::isfinite(kinectAxialSigma(o, 1.5, kPi / 2)));
}

TEST(KinectNoise, DisabledAppliesOnlyTheRangeLimits) {
  const CameraIntrinsics in;
  KinectNoiseOptions o;
  o.enabled = false;
  std::vector<float> depth(static_cast<size_t>(in.width * in.height), 2.0f);
  depth[0] = 0.3f;
  depth[1] = 5.0f;
  depth[2] = 0.0f;
  const std::vector<float> before = depth;
  applyKinectNoise(in, o, depth);
  EXPECT_EQ(depth[0], 0.0f);
  EXPECT_EQ(depth[1], 0.0f);
  EXPECT_EQ(depth[2], 0.0f);
  for (size_t i = 3; i < depth.size(); ++i) ASSERT_EQ(depth[i], before[i]) << i;
}

TEST(KinectNoise, SameSeedSameImageOtherSeedOtherImage) {
  const CameraIntrinsics in;
  const std::vector<float> clean = planeDepth(in, tiltedNormal(30.0), {0, 0, 1.5});
  KinectNoiseOptions o;
  o.seed = kSeed;
  std::vector<float> a = clean, b = clean, c = clean;
  applyKinectNoise(in, o, a);
  applyKinectNoise(in, o, b);
  o.seed = kSeed + 1;
  applyKinectNoise(in, o, c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, clean);
}

TEST(KinectNoise, AxialNoiseMatchesTheModelAndGrowsWithDistance) {
  const CameraIntrinsics in;
  const KinectNoiseOptions o = axialOnly();
  double previous = 0.0;
  for (double z0 : {1.0, 2.0, 3.0, 4.0}) {
    const std::vector<float> clean = planeDepth(in, {0, 0, -1}, {0, 0, z0});
    std::vector<float> noisy = clean;
    applyKinectNoise(in, o, noisy);
    const std::vector<float> theta = incidenceAngles(in, o, clean);
    // Normalised residuals over the valid pixels: mean 0, std 1.
    double sum = 0, sum2 = 0, raw2 = 0;
    int n = 0;
    for (size_t i = 0; i < clean.size(); ++i) {
      if (noisy[i] == 0.0f) continue;
      const double r = (noisy[i] - clean[i]) / kinectAxialSigma(o, clean[i], theta[i]);
      sum += r;
      sum2 += r * r;
      raw2 += (noisy[i] - clean[i]) * (noisy[i] - clean[i]);
      ++n;
    }
    ASSERT_GT(n, static_cast<int>(0.95 * clean.size())) << "z0 " << z0;
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_LT(std::abs(mean), 3.0 / std::sqrt(n)) << "z0 " << z0;
    EXPECT_NEAR(sd, 1.0, kSigmaRelTol) << "z0 " << z0;
    const double rms = std::sqrt(raw2 / n);
    EXPECT_GT(rms, previous) << "z0 " << z0;
    previous = rms;
  }
}

TEST(KinectNoise, IncidenceAngleIsEstimatedFromTheDepthGradient) {
  const CameraIntrinsics in;
  const KinectNoiseOptions o;
  for (double deg : {0.0, 30.0, 60.0, 75.0}) {
    const std::vector<float> clean = planeDepth(in, tiltedNormal(deg), {0, 0, 1.5});
    const std::vector<float> theta = incidenceAngles(in, o, clean);
    forCentre(in, 2, [&](int u, int v, size_t i) {
      const Eigen::Vector3d ray = in.backProject(u, v, 1.0).normalized();
      const double expected = std::acos(std::abs(tiltedNormal(deg).dot(ray)));
      EXPECT_NEAR(theta[i], expected, kAngleTolRad) << deg << " deg at " << u << "," << v;
    });
  }
}

TEST(KinectNoise, AxialNoiseGrowsWithIncidenceAngle) {
  const CameraIntrinsics in;
  const KinectNoiseOptions o = axialOnly();
  // Over a central window: raw rms residual, and residuals normalised by the model's sigma at
  // each pixel's true incidence angle (which varies by a few degrees across the window).
  auto centreStats = [&](double deg, double& rms, double& normalised_sd) {
    const std::vector<float> clean = planeDepth(in, tiltedNormal(deg), {0, 0, 1.5});
    std::vector<float> noisy = clean;
    applyKinectNoise(in, o, noisy);
    double s2 = 0, r2 = 0;
    int n = 0;
    forCentre(in, 40, [&](int u, int v, size_t i) {
      if (noisy[i] == 0.0f) return;
      const Eigen::Vector3d ray = in.backProject(u, v, 1.0).normalized();
      const double theta = std::acos(std::abs(tiltedNormal(deg).dot(ray)));
      const double e = noisy[i] - clean[i];
      s2 += e * e;
      r2 += e * e / std::pow(kinectAxialSigma(o, clean[i], theta), 2);
      ++n;
    });
    EXPECT_EQ(n, 81 * 81) << deg;
    rms = std::sqrt(s2 / n);
    normalised_sd = std::sqrt(r2 / n);
  };
  double flat = 0, flat_sd = 0, tilted = 0, tilted_sd = 0;
  centreStats(0.0, flat, flat_sd);
  centreStats(70.0, tilted, tilted_sd);
  EXPECT_NEAR(flat_sd, 1.0, 2 * kSigmaRelTol);
  EXPECT_NEAR(tilted_sd, 1.0, 2 * kSigmaRelTol);
  // Model at 1.5 m: ~1.43 mm at 0 deg, ~3.7 mm at 70 deg.
  EXPECT_GT(tilted, 2.0 * flat);
}

TEST(KinectNoise, GrazingSurfacesAreInvalid) {
  const CameraIntrinsics in;
  const KinectNoiseOptions o = axialOnly();
  for (double deg : {60.0, 82.0}) {
    std::vector<float> depth = planeDepth(in, tiltedNormal(deg), {0, 0, 1.5});
    applyKinectNoise(in, o, depth);
    int valid = 0;
    forCentre(in, 10, [&](int, int, size_t i) { valid += depth[i] > 0 ? 1 : 0; });
    if (deg < o.max_incidence_deg) EXPECT_EQ(valid, 21 * 21) << deg;
    else EXPECT_EQ(valid, 0) << deg;
  }
}

TEST(KinectNoise, PixelsAtDepthDiscontinuitiesAreRemoved) {
  const CameraIntrinsics in;
  const KinectNoiseOptions o = axialOnly();
  std::vector<float> depth(static_cast<size_t>(in.width * in.height));
  constexpr int kEdgeColumn = 200;
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) depth[static_cast<size_t>(v * in.width + u)] = u < kEdgeColumn ? 1.0f : 2.0f;
  applyKinectNoise(in, o, depth);
  for (int v = 1; v < in.height - 1; ++v) {
    const size_t row = static_cast<size_t>(v * in.width);
    EXPECT_EQ(depth[row + kEdgeColumn - 1], 0.0f) << v;
    EXPECT_EQ(depth[row + kEdgeColumn], 0.0f) << v;
    EXPECT_GT(depth[row + kEdgeColumn - 3], 0.9f) << v;
    EXPECT_GT(depth[row + kEdgeColumn + 2], 1.9f) << v;
  }
}

TEST(KinectNoise, LateralNoiseDisplacesByAboutOnePixel) {
  const CameraIntrinsics in;
  KinectNoiseOptions o = axialOnly();
  o.axial_scale = 0.0;
  o.lateral_sigma_px = 0.8;
  constexpr double kSlope = 1e-3;  // m per pixel along u: a plane tilted ~16 deg
  std::vector<float> clean(static_cast<size_t>(in.width * in.height));
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) clean[static_cast<size_t>(v * in.width + u)] = static_cast<float>(1.2 + kSlope * u);
  std::vector<float> noisy = clean;
  applyKinectNoise(in, o, noisy);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int v = 5; v < in.height - 5; ++v)
    for (int u = 5; u < in.width - 5; ++u) {
      const size_t i = static_cast<size_t>(v * in.width + u);
      if (noisy[i] == 0.0f) continue;
      const double du = (noisy[i] - clean[i]) / kSlope;
      sum += du;
      sum2 += du * du;
      ++n;
    }
  ASSERT_GT(n, 150000);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 0.02);
  EXPECT_GT(sd, kLateralStdLow);
  EXPECT_LT(sd, kLateralStdHigh);
}

TEST(KinectNoise, DropoutRateIsHonoured) {
  const CameraIntrinsics in;
  KinectNoiseOptions o = axialOnly();
  o.dropout_rate = 0.05;
  std::vector<float> depth = planeDepth(in, {0, 0, -1}, {0, 0, 2.0});
  applyKinectNoise(in, o, depth);
  // Nothing else is lost on a fronto-parallel plane inside the range.
  const double n = static_cast<double>(depth.size());
  const double lost = static_cast<double>(std::count(depth.begin(), depth.end(), 0.0f));
  const double sd = std::sqrt(n * o.dropout_rate * (1 - o.dropout_rate));
  EXPECT_NEAR(lost, n * o.dropout_rate, 5 * sd);
}

TEST(KinectNoise, RejectsBadInputsNamingThem) {
  const CameraIntrinsics in;
  KinectNoiseOptions o;
  std::vector<float> wrong(10, 1.0f);
  try {
    applyKinectNoise(in, o, wrong);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth has 10 pixels"), std::string::npos) << e.what();
  }
  std::vector<float> depth(static_cast<size_t>(in.width * in.height), 1.0f);
  o.dropout_rate = 1.5;
  try {
    applyKinectNoise(in, o, depth);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dropout_rate"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::sim
