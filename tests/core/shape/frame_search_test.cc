#include "dualpick/core/shape/frame_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/triangle_mesh.h"
#include "dualpick_test_paths.h"

namespace dualpick::shape {
namespace {

constexpr double kMillimetre = 0.001;     // the test files' unit
constexpr double kRotationTol = 1e-9;      // the axis-aligned rotations are exact
constexpr double kScaleSpread = 1.15;      // a searched scale: within the family's size spread
constexpr double kMinConfidence = 0.2;  // training instances in millimetres, turned: measured 0.24-0.83
constexpr int kSamples = 3000;

class FrameSearchTest : public ::testing::Test {
 protected:
  static ShapeSpaceModel model(const std::string& category) {
    return loadShapeSpace(std::string(test::kModelsDir) + "/shape_spaces/" + category + ".json");
  }
  // A training instance's surface as a file would hold it: in millimetres, its up axis along
  // `rotation`'s up and its forward along its forward.
  static Eigen::MatrixXd fileCloud(const std::string& category, int index, const AxisRotation& rotation) {
    const objects::ObjectInstance o =
        objects::category(category).generate(objects::GenerateOptions{}, objects::Split::kTrain, index);
    const auto samples = objects::sampleSurface(o.surface, kSamples, 5);
    Eigen::MatrixXd P(samples.size(), 3);
    // canonical = R p  =>  p = R^T canonical
    for (std::size_t i = 0; i < samples.size(); ++i)
      P.row(i) = (rotation.rotation.transpose() * samples[i] / kMillimetre).transpose();
    return P;
  }
  static Eigen::Vector3d axis(const std::string& name) {
    const Eigen::Vector3d v = Eigen::Vector3d::Unit(name.back() - 'x');
    return name[0] == '-' ? Eigen::Vector3d(-v) : v;
  }
  static AxisRotation axes(const std::string& up, const std::string& forward) {
    for (const AxisRotation& a : axisAlignedRotations())
      if (a.up == up && a.forward == forward) return a;
    ADD_FAILURE() << up << "/" << forward;
    return {};
  }
};

TEST_F(FrameSearchTest, TheAxisAlignedRotationsAreTheTwentyFourProperOnes) {
  const auto all = axisAlignedRotations();
  ASSERT_EQ(all.size(), 24u);
  std::set<std::string> names;
  for (const AxisRotation& a : all) {
    EXPECT_NEAR(a.rotation.determinant(), 1.0, kRotationTol);
    EXPECT_TRUE((a.rotation.transpose() * a.rotation).isIdentity(kRotationTol));
    EXPECT_TRUE((a.rotation * axis(a.up)).isApprox(Eigen::Vector3d::UnitZ())) << a.up;
    EXPECT_TRUE((a.rotation * axis(a.forward)).isApprox(Eigen::Vector3d::UnitX())) << a.forward;
    names.insert(a.up + "/" + a.forward);
  }
  EXPECT_EQ(names.size(), 24u);
}

TEST_F(FrameSearchTest, FindsTheAxesOfMillimetreFilesTurnedAnyWay) {
  struct Case {
    const char* category;
    int index;
    const char* up;
    const char* forward;
  };
  for (const Case& c : {Case{"watering_can", 2, "-y", "z"}, Case{"watering_can", 9, "x", "-z"},
                        Case{"drill", 4, "-z", "y"}, Case{"drill", 7, "y", "-x"}}) {
    SCOPED_TRACE(std::string(c.category) + " " + std::to_string(c.index));
    FrameSearchOptions o;
    o.scale_range = {kMillimetre, kMillimetre};
    const FrameSearchResult r = findFrame(model(c.category), fileCloud(c.category, c.index, axes(c.up, c.forward)), o);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_EQ(r.best.up, c.up);
    EXPECT_EQ(r.best.forward, c.forward);
    EXPECT_DOUBLE_EQ(r.best.scale, kMillimetre);
    EXPECT_GT(r.confidence, kMinConfidence);
    EXPECT_LT(r.best.fit_error, o.max_fit_error);
    // The refined rotation stays near the exact one.
    const Eigen::Matrix3d d = r.best.rotation * axes(c.up, c.forward).rotation.transpose();
    EXPECT_LT(std::acos(std::clamp(0.5 * (d.trace() - 1.0), -1.0, 1.0)), 0.1);
  }
}

TEST_F(FrameSearchTest, FindsTheUnitInAWideScaleRange) {
  FrameSearchOptions o;
  o.scale_range = {1e-4, 1.0};
  const FrameSearchResult r = findFrame(model("drill"), fileCloud("drill", 4, axes("x", "y")), o);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.best.up, "x");
  EXPECT_EQ(r.best.forward, "y");
  EXPECT_LT(std::max(r.best.scale, kMillimetre) / std::min(r.best.scale, kMillimetre), kScaleSpread);
}

TEST_F(FrameSearchTest, RefusesAnObjectOfAnotherCategory) {
  FrameSearchOptions o;
  o.scale_range = {kMillimetre, kMillimetre};
  const FrameSearchResult r = findFrame(model("watering_can"), fileCloud("drill", 4, axes("z", "x")), o);
  EXPECT_EQ(r.status, FrameSearchStatus::kNotConfident) << "fit " << r.best.fit_error << " confidence " << r.confidence;
  EXPECT_FALSE(r.reason.empty());
}

TEST_F(FrameSearchTest, BadInputIsNamed) {
  const ShapeSpaceModel m = model("drill");
  const FrameSearchResult few = findFrame(m, Eigen::MatrixXd::Zero(10, 3));
  EXPECT_EQ(few.status, FrameSearchStatus::kInvalidInput);
  EXPECT_NE(few.reason.find("points"), std::string::npos);
  FrameSearchOptions o;
  o.scale_range = {1.0, 0.5};
  const FrameSearchResult bad = findFrame(m, Eigen::MatrixXd::Random(100, 3), o);
  EXPECT_EQ(bad.status, FrameSearchStatus::kInvalidInput);
  EXPECT_NE(bad.reason.find("scale_range"), std::string::npos);
}

}  // namespace
}  // namespace dualpick::shape
