#include "dualpick/core/planning/time_parametrisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace dualpick::planning {
namespace {

constexpr double kLimitTol = 1e-6;  // relative, on velocity and acceleration peaks (rounding)
constexpr double kTimeTol = 1e-6;   // s, against closed-form durations
constexpr double kPieceTime = 1e-3; // s, the shortest piece the timing makes: a blend stretched to it
constexpr double kPathTol = 1e-9;   // rad, distance from a segment the path keeps to
constexpr double kSampleDt = 1e-3;  // s

std::vector<std::string> names(int n) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back("j" + std::to_string(i));
  return out;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (const double x : v) out[i++] = x;
  return out;
}

// The largest peak |velocity| / limit and |acceleration| / limit over finely spaced samples.
struct Peaks {
  double velocity = 0.0, acceleration = 0.0;
};
Peaks peaks(const robot::JointTrajectory& tr, const Eigen::VectorXd& vmax, double amax) {
  Peaks p;
  Eigen::VectorXd q, qd, qdd;
  std::vector<double> at;  // fine steps, and both ends of every piece however short
  for (double t = 0.0; t <= tr.duration(); t += kSampleDt) at.push_back(t);
  for (std::size_t i = 0; i + 1 < tr.times.size(); ++i) {
    const double h = tr.times[i + 1] - tr.times[i];
    for (const double f : {1e-9, 0.5, 1.0 - 1e-9}) at.push_back(tr.times[i] + f * h);
  }
  for (const double t : at) {
    tr.sample(t, q, qd, qdd);
    p.velocity = std::max(p.velocity, (qd.array().abs() / vmax.array()).maxCoeff());
    p.acceleration = std::max(p.acceleration, qdd.cwiseAbs().maxCoeff() / amax);
  }
  return p;
}

// Distance of q from the segment a-b.
double distanceToSegment(const Eigen::VectorXd& q, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd d = b - a;
  const double s = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (q - a - s * d).norm();
}

TEST(BlendedTiming, OneLongSegmentIsTheTrapezoid) {
  const Eigen::VectorXd vmax = vec({1.9, 5.0});
  const double amax = 3.0;
  const auto tr = blendedTiming(names(2), {vec({0, 0}), vec({2.0, 0.5})}, {false, false}, vmax, amax);
  // Joint 0 decides: cruise at its limit, accelerate and brake at amax.
  EXPECT_NEAR(tr.duration(), 2.0 / 1.9 + 1.9 / 3.0, kTimeTol);
  EXPECT_LT((tr.positions.back() - vec({2.0, 0.5})).norm(), kPathTol);
  const Peaks p = peaks(tr, vmax, amax);
  EXPECT_LE(p.velocity, 1.0 + kLimitTol);
  EXPECT_LE(p.acceleration, 1.0 + kLimitTol);
  EXPECT_GT(p.velocity, 0.99);  // it does reach the limit
}

TEST(BlendedTiming, OneShortSegmentIsTheTriangle) {
  const auto tr = blendedTiming(names(1), {vec({0}), vec({0.3})}, {true, true}, vec({1.9}), 3.0);
  // Between the two blends, a line of at least kPieceTime (the profile stretched that little).
  EXPECT_GE(tr.duration(), 2.0 * std::sqrt(0.3 / 3.0) - kTimeTol);
  EXPECT_LE(tr.duration(), 2.0 * std::sqrt(0.3 / 3.0) + 2.0 * kPieceTime);
}

TEST(BlendedTiming, KeepsTheLimitsOnRandomPathsAndIsFasterThanRestToRest) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.8, 0.8), limit(0.5, 3.0);
  for (int seed = 0; seed < 50; ++seed) {
    const int n = 3;
    Eigen::VectorXd vmax(n);
    for (int j = 0; j < n; ++j) vmax[j] = limit(rng);
    std::vector<Eigen::VectorXd> k = {Eigen::VectorXd::Zero(n)};
    for (int i = 0; i < 6; ++i) k.push_back(k.back() + Eigen::VectorXd::NullaryExpr(n, [&] { return step(rng); }));
    std::vector<bool> stops(k.size(), false);
    stops[3] = seed % 2 == 0;
    const double amax = 2.0;
    std::vector<BlendInterval> blends;
    const auto tr = blendedTiming(names(n), k, stops, vmax, amax, {}, &blends);
    const Peaks p = peaks(tr, vmax, amax);
    EXPECT_LE(p.velocity, 1.0 + kLimitTol) << seed;
    EXPECT_LE(p.acceleration, 1.0 + kLimitTol) << seed;
    EXPECT_LT((tr.positions.front() - k.front()).norm(), kPathTol);
    EXPECT_LT((tr.positions.back() - k.back()).norm(), kPathTol);
    ASSERT_EQ(blends.size(), k.size());
    if (stops[3]) {  // at rest on keyframe 3 for the whole of its (empty) blend
      Eigen::VectorXd q, qd;
      tr.sample(blends[3].begin, q, qd);
      EXPECT_LT((q - k[3]).norm(), kPathTol) << seed;
      EXPECT_LT(qd.norm(), kPathTol) << seed;
    }
    const auto rest = robot::JointTrajectory::timeParametrised(names(n), k, vmax, 1.0, 0.1, amax);
    EXPECT_LT(tr.duration(), rest.duration()) << seed;
  }
}

TEST(BlendedTiming, KeepsToTheSegmentsOutsideTheBlends) {
  const std::vector<Eigen::VectorXd> k = {vec({0, 0}), vec({1, 0}), vec({1, 1})};
  std::vector<BlendInterval> blends;
  const auto tr = blendedTiming(names(2), k, {false, false, false}, vec({1, 1}), 2.0, {}, &blends);
  ASSERT_EQ(blends.size(), 3u);
  EXPECT_GT(blends[1].end, blends[1].begin);  // the corner is blended, not stopped at
  Eigen::VectorXd q, qd;
  tr.sample(0.5 * (blends[1].begin + blends[1].end), q, qd);
  EXPECT_GT(qd.norm(), 0.1);
  for (double t = 0.0; t <= tr.duration(); t += kSampleDt) {
    if (t > blends[1].begin && t < blends[1].end) continue;
    q = tr.positionAt(t);
    EXPECT_LT(std::min(distanceToSegment(q, k[0], k[1]), distanceToSegment(q, k[1], k[2])), kPathTol) << t;
  }
}

TEST(BlendedTiming, CollinearKeyframesNeedNoBlend) {
  // Three keyframes on a line: one constant cruise through the middle one, the line kept.
  const std::vector<Eigen::VectorXd> k = {vec({0, 0}), vec({1, 1}), vec({2, 2})};
  const auto tr = blendedTiming(names(2), k, {false, false, false}, vec({1, 1}), 1.0);
  for (double t = 0.0; t <= tr.duration(); t += kSampleDt)
    EXPECT_LT(distanceToSegment(tr.positionAt(t), k[0], k[2]), kPathTol) << t;
  EXPECT_NEAR(tr.duration(), 2.0 / 1.0 + 1.0 / 1.0, kTimeTol);  // one trapezoid over the whole line
}

TEST(BlendedTiming, StoppingEverywhereKeepsThePolyline) {
  const std::vector<Eigen::VectorXd> k = {vec({0, 0}), vec({1, 0}), vec({1, 1}), vec({0, 1})};
  const auto tr = blendedTiming(names(2), k, std::vector<bool>(k.size(), true), vec({1, 1}), 2.0);
  for (double t = 0.0; t <= tr.duration(); t += kSampleDt) {
    const Eigen::VectorXd q = tr.positionAt(t);
    double d = 1e9;
    for (std::size_t i = 1; i < k.size(); ++i) d = std::min(d, distanceToSegment(q, k[i - 1], k[i]));
    EXPECT_LT(d, kPathTol) << t;
  }
}

TEST(BlendedTiming, MergesRepeatedKeyframesAndHoldsStillOnes) {
  const auto tr = blendedTiming(names(1), {vec({0}), vec({0}), vec({1})}, {false, true, false}, vec({1}), 1.0);
  EXPECT_NEAR(tr.duration(), 2.0, 2.0 * kPieceTime);  // the triangle over 1 rad
  const auto still = blendedTiming(names(1), {vec({0.5}), vec({0.5})}, {false, false}, vec({1}), 1.0);
  EXPECT_GT(still.duration(), 0.0);
  EXPECT_LT((still.positionAt(0.5 * still.duration()) - vec({0.5})).norm(), kPathTol);
}

TEST(BlendedTiming, MinSegmentTimeBoundsEachSegment) {
  BlendedTimingOptions o;
  o.min_segment_time = 2.0;
  const auto tr = blendedTiming(names(1), {vec({0}), vec({0.01})}, {false, false}, vec({1}), 100.0, o);
  EXPECT_GE(tr.duration(), 2.0 - kTimeTol);
}

TEST(BlendedTiming, RefusesBadInputNamingIt) {
  const std::vector<Eigen::VectorXd> k = {vec({0}), vec({1})};
  auto expectThrow = [](auto f, const std::string& what) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectThrow([&] { blendedTiming(names(1), {}, {}, vec({1}), 1.0); }, "no keyframes");
  expectThrow([&] { blendedTiming(names(1), k, {false}, vec({1}), 1.0); }, "stops");
  expectThrow([&] { blendedTiming(names(1), k, {false, false}, vec({0}), 1.0); }, "velocity limits");
  expectThrow([&] { blendedTiming(names(1), k, {false, false}, vec({1}), 0.0); }, "acceleration_limit");
  expectThrow([&] { blendedTiming(names(1), {vec({0}), vec({1, 2})}, {false, false}, vec({1}), 1.0); }, "keyframe 1");
}

TEST(Timing, NamesRoundTripAndUnknownOnesAreRefused) {
  for (const Timing t : {Timing::kRestToRest, Timing::kContinuous}) EXPECT_EQ(timingFromString(toString(t)), t);
  try {
    timingFromString("fast");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("continuous"), std::string::npos);
  }
}

}  // namespace
}  // namespace dualpick::planning
