#include "dualpick/core/shape/bar_refinement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace dualpick::shape {
namespace {

constexpr double kBarRadius = 0.012;     // m, a can's rear handle
constexpr double kNoise = 0.001;         // m, per point and axis
constexpr double kContactTol = 0.003;    // m, refined palm contact from the true one
constexpr double kMinSuccessRate = 0.9;  // of the seeds
constexpr int kSeeds = 20;

// The true grasp: the bar along y through (kBarRadius, 0, 0), the palm touching it at the origin.
const Eigen::Vector3d kPalmContact = Eigen::Vector3d::Zero();

// Points of the seen side of the bar (the camera along -x sees the arc facing it, `arc` rad
// about -x), `n` of them over 6 cm of its length, plus a wall (a can body) 5 cm behind it.
Eigen::MatrixXd barView(unsigned seed, double arc = 2.4, int n = 300, bool wall = true) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(-0.03, 0.03), angle(-0.5 * arc, 0.5 * arc);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = M_PI + angle(rng);  // about the bar's centre, from +x
    pts.emplace_back(kBarRadius + kBarRadius * std::cos(a) + noise(rng), along(rng), kBarRadius * std::sin(a) + noise(rng));
  }
  if (wall)
    for (int i = 0; i < n; ++i) pts.emplace_back(0.06 + 2 * kBarRadius + noise(rng), along(rng), 2.0 * along(rng));
  Eigen::MatrixXd m(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return m;
}

// The true grasp moved by `error` (palm frame).
Eigen::Isometry3d predicted(const Eigen::Vector3d& error) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = error;
  return T;
}

TEST(BarRefinement, MovesThePalmOntoTheSeenBarAcrossItOnly) {
  int good = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(100 + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> off(-0.015, 0.015);
    const Eigen::Vector3d error(off(rng), off(rng), off(rng));
    const Eigen::Isometry3d G = predicted(error);
    const BarRefinement r = refineBarGrasp(barView(static_cast<unsigned>(seed)), G, kPalmContact);
    if (!r.refined()) continue;
    EXPECT_NEAR(r.shift.y(), 0.0, 1e-12) << "moved along the bar";
    const Eigen::Vector3d contact = G * kPalmContact + r.shift;
    good += std::hypot(contact.x(), contact.z()) < kContactTol && std::abs(r.radius - kBarRadius) < kContactTol ? 1 : 0;
  }
  EXPECT_GE(good, kMinSuccessRate * kSeeds);
}

TEST(BarRefinement, LeavesABodySurfaceAlone) {
  // A can body of radius 8 cm where the bar was predicted: no bar with room for the fingers.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> along(-0.03, 0.03), angle(-0.6, 0.6);
  std::normal_distribution<double> noise(0.0, kNoise);
  Eigen::MatrixXd pts(400, 3);
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    const double a = M_PI + angle(rng);
    pts.row(i) << 0.08 + 0.08 * std::cos(a) + noise(rng), along(rng), 0.08 * std::sin(a) + noise(rng);
  }
  const BarRefinement r = refineBarGrasp(pts, predicted(Eigen::Vector3d::Zero()), kPalmContact);
  EXPECT_EQ(r.status, BarRefinementStatus::kNoBar) << r.reason;
  EXPECT_EQ(r.shift, Eigen::Vector3d::Zero());
}

TEST(BarRefinement, ABarOutOfViewOrTooFarIsNotRefined) {
  // No points near the prediction (the bar nearer the Kinect than its 0.5 m).
  const BarRefinement none = refineBarGrasp(barView(1).rowwise() + Eigen::RowVector3d(0.0, 0.0, 0.2),
                                            predicted(Eigen::Vector3d::Zero()), kPalmContact);
  EXPECT_EQ(none.status, BarRefinementStatus::kTooFewPoints);
  EXPECT_FALSE(none.reason.empty());
  // The bar 4 cm across from the prediction: beyond max_shift, another part.
  const BarRefinement far = refineBarGrasp(barView(1, 2.4, 300, false), predicted(Eigen::Vector3d(0.0, 0.0, 0.04)),
                                           kPalmContact);
  EXPECT_FALSE(far.refined()) << far.shift.transpose();
  EXPECT_EQ(far.shift, Eigen::Vector3d::Zero());
}

// A handle's grip: the seen side of the bar over y in [-kGripHalf, kGripHalf] with a post at each
// end (a tube of the same radius along +x, towards the body), as the cans' rear and top handles.
constexpr double kGripHalf = 0.04;
constexpr double kAlongTol = 0.004;  // m: each end is found to a slice (5 mm)

// grip_half, post_radius, post_points: a shorter grip, thinner or denser posts (a can's rear loop).
Eigen::MatrixXd handleView(unsigned seed, int n = 600, double grip_half = kGripHalf, double post_radius = kBarRadius,
                           int post_points = 200) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(-grip_half, grip_half), angle(-1.2, 1.2), out(0.0, 0.06), phi(-M_PI, M_PI);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = M_PI + angle(rng);
    pts.emplace_back(kBarRadius + kBarRadius * std::cos(a) + noise(rng), along(rng), kBarRadius * std::sin(a) + noise(rng));
  }
  for (const double end : {-grip_half, grip_half})
    for (int i = 0; i < post_points; ++i) {
      const double f = phi(rng);
      pts.emplace_back(kBarRadius + out(rng), end + post_radius * std::cos(f) + noise(rng), post_radius * std::sin(f) + noise(rng));
    }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return m;
}

TEST(BarRefinement, MovesTheHandAlongTheBarToItsFraction) {
  int good = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(200 + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> off(-0.02, 0.02), across(-0.008, 0.008);
    const Eigen::Vector3d error(across(rng), off(rng), across(rng));
    const Eigen::Isometry3d G = predicted(error);
    const BarRefinement r = refineBarGrasp(handleView(static_cast<unsigned>(seed)), G, kPalmContact, {}, 0.5);
    const Eigen::Vector3d contact = G * kPalmContact + r.shift;
    if (r.extent != BarExtentStatus::kFound) continue;
    good += contact.norm() < kAlongTol ? 1 : 0;
  }
  EXPECT_GE(good, kMinSuccessRate * kSeeds);
}

TEST(BarRefinement, MeasuresTheFractionWithoutMovingAlong) {
  // The contact 1 cm up the grip: its fraction of the grip's straight length, and no move along.
  const BarRefinement r = refineBarGrasp(handleView(7), predicted(Eigen::Vector3d(0.0, 0.01, 0.0)), kPalmContact);
  ASSERT_EQ(r.extent, BarExtentStatus::kFound) << r.extent_reason;
  EXPECT_NEAR(r.contactFraction(), 0.5 + 0.01 / (2 * (kGripHalf - kBarRadius)), 0.1);
  EXPECT_FALSE(r.movedAlong());
  EXPECT_NEAR(r.shift.y(), 0.0, 1e-12);
}

TEST(BarRefinement, ABarEndOutOfViewLeavesTheHandAlongItsBar) {
  // barView's bar stops in free air at +-3 cm: no part ends it there, so neither end is known.
  const BarRefinement r = refineBarGrasp(barView(2), predicted(Eigen::Vector3d(0.0, 0.01, 0.0)), kPalmContact, {}, 0.5);
  ASSERT_TRUE(r.refined()) << r.reason;
  EXPECT_EQ(r.extent, BarExtentStatus::kOpen);
  EXPECT_FALSE(r.extent_reason.empty());
  EXPECT_TRUE(std::isnan(r.contactFraction()));
  EXPECT_NEAR(r.shift.y(), 0.0, 1e-12);
}

TEST(BarRefinement, AFarAlongMoveIsRefused) {
  BarRefinementOptions o;
  o.max_along_shift = 0.005;
  const BarRefinement r = refineBarGrasp(handleView(3), predicted(Eigen::Vector3d(0.0, 0.02, 0.0)), kPalmContact, o, 0.5);
  EXPECT_EQ(r.extent, BarExtentStatus::kTooFar) << r.extent_reason;
  EXPECT_NEAR(r.shift.y(), 0.0, 1e-12);
  EXPECT_THROW(refineBarGrasp(handleView(3), predicted(Eigen::Vector3d::Zero()), kPalmContact, {}, 1.5),
               std::invalid_argument);
}

// The rows of `points` below y = `cut` (the rest out of view), moved by `dy` along y.
Eigen::MatrixXd below(const Eigen::MatrixXd& points, double cut, double dy = 0.0) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    if (points(i, 1) < cut) keep.push_back(i);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) m.row(static_cast<Eigen::Index>(k)) = points.row(keep[k]);
  m.col(1).array() += dy;
  return m;
}

TEST(BarRefinement, OneSeenEndPlacesTheHandAtTheReconstructionsDistanceFromIt) {
  // The grip's top is out of view (a drill's grip under its body); the prediction is up to
  // 1.5 cm along it, and the reconstruction, of the same registration, has the handle where the
  // prediction has it. The hand keeps the reconstruction's distance from the lower post.
  int good = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(400 + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> off(-0.015, 0.015);
    const double e = off(rng);
    const Eigen::MatrixXd view = below(handleView(static_cast<unsigned>(seed)), 0.025);
    const Eigen::MatrixXd rebuilt = below(handleView(1000 + static_cast<unsigned>(seed)), 1.0, e);
    const Eigen::Isometry3d G = predicted(Eigen::Vector3d(0.0, e, 0.0));
    const BarRefinement r = refineBarGrasp(view, G, kPalmContact, {}, std::nan(""), &rebuilt);
    const Eigen::Vector3d contact = G * kPalmContact + r.shift;
    good += r.extent == BarExtentStatus::kOneEnd && std::abs(contact.y()) < kAlongTol ? 1 : 0;
    // Without the reconstruction the hand stays along its bar.
    const BarRefinement alone = refineBarGrasp(view, G, kPalmContact, {}, std::nan(""));
    EXPECT_EQ(alone.extent, BarExtentStatus::kOpen) << alone.extent_reason;
    EXPECT_NEAR(alone.shift.y(), 0.0, 1e-12);
  }
  EXPECT_GE(good, kMinSuccessRate * kSeeds);
  // Farther than max_end_shift: refused.
  BarRefinementOptions o;
  o.max_end_shift = 0.004;
  const Eigen::MatrixXd rebuilt = below(handleView(5), 1.0, 0.015);
  const BarRefinement far = refineBarGrasp(below(handleView(5), 0.025), predicted(Eigen::Vector3d(0.0, 0.015, 0.0)),
                                           kPalmContact, o, std::nan(""), &rebuilt);
  EXPECT_EQ(far.extent, BarExtentStatus::kTooFar) << far.extent_reason;
  EXPECT_NEAR(far.shift.y(), 0.0, 1e-12);
  // A bar thicker than max_end_radius (a body's tapered end): not placed from its end.
  BarRefinementOptions thin;
  thin.max_end_radius = 0.5 * kBarRadius;
  const BarRefinement body = refineBarGrasp(below(handleView(5), 0.025), predicted(Eigen::Vector3d(0.0, 0.01, 0.0)),
                                            kPalmContact, thin, std::nan(""), &rebuilt);
  ASSERT_TRUE(body.refined()) << body.reason;
  EXPECT_EQ(body.extent, BarExtentStatus::kOpen) << body.extent_reason;
  EXPECT_NEAR(body.shift.y(), 0.0, 1e-12);
}

TEST(BarRefinement, TurnsTheHandOntoTheBarsDirection) {
  // The prediction turned off the grip by up to 0.15 rad about the palm normal (x): the refined
  // hand's y lies along the grip, its contact on it. Turned about the fingers (z, the bar leaning
  // towards the palm) the hand keeps its approach, as objects::barGrasp holds such a bar. A
  // prediction along the grip stays within kTiltTol of it.
  constexpr double kTiltTol = 0.03;  // rad
  int good = 0, straight = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(300 + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> turn(-0.15, 0.15);
    Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
    const double about_x = turn(rng), about_z = turn(rng);
    G.linear() = (Eigen::AngleAxisd(about_x, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(about_z, Eigen::Vector3d::UnitZ()))
                     .toRotationMatrix();
    const Eigen::MatrixXd view = handleView(static_cast<unsigned>(seed));
    const BarRefinement r = refineBarGrasp(view, G, kPalmContact);
    const Eigen::Isometry3d refined = r.correction * G;
    // What is left of the turn about x, and the palm normal unchanged.
    const Eigen::Vector3d y = refined.linear().col(1);
    const double off = std::abs(std::atan2(y.z(), y.y()));
    EXPECT_NEAR((refined.linear().col(0) - G.linear().col(0)).norm(), 0.0, 1e-9) << "the approach changed";
    const Eigen::Vector3d contact = refined * kPalmContact;
    good += r.tilt > 0.0 && off < kTiltTol && std::hypot(contact.x(), contact.z()) < kContactTol ? 1 : 0;
    const BarRefinement s0 = refineBarGrasp(view, predicted(Eigen::Vector3d::Zero()), kPalmContact);
    straight += s0.tilt < kTiltTol ? 1 : 0;
  }
  EXPECT_GE(good, kMinSuccessRate * kSeeds);
  EXPECT_GE(straight, kMinSuccessRate * kSeeds);
  // Off: the hand keeps its direction.
  BarRefinementOptions o;
  o.tilt = false;
  Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
  G.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const BarRefinement r = refineBarGrasp(handleView(1), G, kPalmContact, o);
  EXPECT_EQ(r.tilt, 0.0);
  EXPECT_TRUE(r.correction.linear().isIdentity(1e-12));
}

// A feature's ablation on one view: the refinement with `with` (the default options unless
// given), whether it put the palm onto the true contact (across the bar), and whether the
// options without the feature refine.
struct Ablation {
  BarRefinement with;
  bool onto_contact = false, without_refined = false;
};
Ablation refineWithAndWithout(const Eigen::MatrixXd& view, const Eigen::Vector3d& error,
                              const BarRefinementOptions& without, const BarRefinementOptions& with = {}) {
  Ablation a;
  a.with = refineBarGrasp(view, predicted(error), kPalmContact, with);
  const Eigen::Vector3d contact = predicted(error) * kPalmContact + a.with.shift;
  a.onto_contact = a.with.refined() && std::hypot(contact.x(), contact.z()) < kContactTol;
  a.without_refined = refineBarGrasp(view, predicted(error), kPalmContact, without).refined();
  return a;
}

TEST(BarRefinement, APredictionOnTheHandlesPostFindsTheGripBesideIt) {
  // The contact predicted 5 mm past the grip's end, where the slab holds the post running to the
  // body: the grip's section is found in a slab along the bar, and the hand moved across onto it
  // (not along: the fraction is NaN). Without the search along, the post's slab has no bar.
  int good = 0, without = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(400 + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> across(-0.006, 0.006);
    const Eigen::Vector3d error(across(rng), kGripHalf + 0.005, across(rng));
    const Eigen::MatrixXd view = handleView(static_cast<unsigned>(seed));
    BarRefinementOptions here_only;
    here_only.slab_search = 0.0;
    const Ablation a = refineWithAndWithout(view, error, here_only);
    good += a.onto_contact ? 1 : 0;
    without += a.without_refined ? 1 : 0;
    EXPECT_NEAR(a.with.shift.y(), 0.0, 1e-12);
  }
  EXPECT_GE(good, kMinSuccessRate * kSeeds);
  EXPECT_LE(without, (1.0 - kMinSuccessRate) * kSeeds);
}

TEST(BarRefinement, AGripShorterThanTheSlabIsFoundInTheNarrowerSlabs) {
  // A 4 cm grip between posts 7 mm thick, 2.6 cm clear between them: every slab 3 cm wide holds
  // a post, the 2 cm one at the grip's middle does not. Without the narrower slabs the grip is
  // not refined.
  constexpr double kShortHalf = 0.02, kPostRadius = 0.007;
  constexpr int kPostPoints = 1200;
  int good = 0, without = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(500 + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> across(-0.006, 0.006), along(-0.002, 0.002);
    const Eigen::Vector3d error(across(rng), along(rng), across(rng));
    const Eigen::MatrixXd view = handleView(static_cast<unsigned>(seed), 450, kShortHalf, kPostRadius, kPostPoints);
    BarRefinementOptions wide_only;
    wide_only.fallback_half_length = 0.0;
    const Ablation a = refineWithAndWithout(view, error, wide_only);
    good += a.onto_contact ? 1 : 0;
    without += a.without_refined ? 1 : 0;
  }
  EXPECT_GE(good, kMinSuccessRate * kSeeds);
  EXPECT_LE(without, (1.0 - kMinSuccessRate) * kSeeds);
}

TEST(BarRefinement, ABarFarFromThePredictionIsFoundByTheWiderSearch) {
  // The bar 5.5 cm off along the fingers, nothing else near: found with a wider search
  // (8 cm / 6.5 cm), not without it.
  constexpr double kFarOff = 0.055;
  BarRefinementOptions wider;
  wider.wide_search_radius = 0.08;
  wider.wide_max_shift = 0.065;
  int good = 0, without = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(600 + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> across(-0.006, 0.006);
    const Eigen::Vector3d error(across(rng), across(rng), kFarOff + across(rng));
    const Ablation a = refineWithAndWithout(barView(static_cast<unsigned>(seed), 2.4, 300, false), error, {}, wider);
    good += a.onto_contact ? 1 : 0;
    without += a.without_refined ? 1 : 0;
  }
  EXPECT_GE(good, kMinSuccessRate * kSeeds);
  EXPECT_LE(without, (1.0 - kMinSuccessRate) * kSeeds);
}

TEST(BarRefinement, DisabledChangesNothing) {
  BarRefinementOptions o;
  o.enabled = false;
  const BarRefinement r = refineBarGrasp(barView(1), predicted(Eigen::Vector3d(0.01, 0, 0)), kPalmContact, o);
  EXPECT_EQ(r.status, BarRefinementStatus::kDisabled);
  EXPECT_EQ(r.shift, Eigen::Vector3d::Zero());
}

TEST(BarRefinement, BadOptionsNameTheField) {
  BarRefinementOptions radii;
  radii.max_radius = radii.min_radius;
  BarRefinementOptions narrower;  // a "wider" search inside the usual one
  narrower.wide_search_radius = 0.5 * narrower.search_radius;
  narrower.wide_max_shift = 2.0 * narrower.max_shift;
  for (const auto& [o, field] : {std::make_pair(radii, "max_radius"), std::make_pair(narrower, "wide_search_radius")}) {
    try {
      refineBarGrasp(barView(1), predicted(Eigen::Vector3d::Zero()), kPalmContact, o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace dualpick::shape
