// Canonical grasping motion files: round trip, every malformed input named, the committed files
// consistent with their shape spaces.
#include "dualpick/core/shape/grasp_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "dualpick/core/objects/categories.h"
#include "dualpick_test_paths.h"

namespace dualpick::shape {
namespace {

constexpr double kWrittenTolerance = 1e-8;  // m, rad: ten significant digits

class GraspFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = ::testing::TempDir() + "/grasp_file_test_" + test->name() + "_" + std::to_string(static_cast<long>(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  std::string write(const std::string& text) const {
    const std::string path = dir_ + "/grasps.yaml";
    std::ofstream(path) << text;
    return path;
  }
  static CanonicalGrasps example() {
    CanonicalGrasps g;
    g.category = "watering_can";
    g.canonical_instance = "watering_can_train_09";
    CanonicalVariant v;
    v.name = "top_handle+rear_handle";
    v.designed_on = "watering_can_train_09";
    v.left.region = "top_handle";
    v.left.function = GraspFunction::kRegion;
    v.left.T_canonical_grasp.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    v.left.T_canonical_grasp.translation() = Eigen::Vector3d(0.01, 0.02, 0.3);
    v.left.T_canonical_pregrasp = v.left.T_canonical_grasp * Eigen::Translation3d(-0.1, 0, 0);
    v.left.anchor = Eigen::Vector3d(0.0, 0.0, 0.29);
    v.right.region = "rear_handle";
    v.right.posture = "pistol";
    v.right.function = GraspFunction::kHold;
    v.right.anchor = Eigen::Vector3d(-0.15, 0.0, 0.14);
    g.variants.push_back(v);
    return g;
  }
  // The example's text with `from` replaced by `to` (once).
  std::string exampleWith(const std::string& from, const std::string& to) const {
    std::string text = canonicalGraspsYaml(example());
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return write(text.replace(at, from.size(), to));
  }
  void expectError(const std::string& path, const std::string& what) const {
    try {
      loadCanonicalGrasps(path);
      ADD_FAILURE() << "no error for " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  std::string dir_;
};

TEST_F(GraspFileTest, RoundTrip) {
  const CanonicalGrasps g = example();
  const CanonicalGrasps back = loadCanonicalGrasps(write(canonicalGraspsYaml(g, "a comment\nof two lines")));
  ASSERT_EQ(back.variants.size(), 1u);
  EXPECT_EQ(back.category, g.category);
  EXPECT_EQ(back.canonical_instance, g.canonical_instance);
  const CanonicalVariant &a = g.variants[0], &b = back.variants[0];
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.right.posture, "pistol");
  EXPECT_EQ(b.left.function, GraspFunction::kRegion);
  EXPECT_EQ(b.right.function, GraspFunction::kHold);
  EXPECT_TRUE(b.left.T_canonical_grasp.isApprox(a.left.T_canonical_grasp, kWrittenTolerance));
  EXPECT_TRUE(b.left.T_canonical_pregrasp.isApprox(a.left.T_canonical_pregrasp, kWrittenTolerance));
  EXPECT_TRUE(b.right.anchor.isApprox(a.right.anchor, kWrittenTolerance));
  // The anchored grasp keeps each anchor's offset in its hand.
  const AnchoredGrasp anchored = b.anchored();
  EXPECT_TRUE(anchored.anchors.left_grasp.translation().isApprox(a.left.anchor, kWrittenTolerance));
  EXPECT_TRUE(handPoses(anchored).left_grasp.isApprox(a.left.T_canonical_grasp, kWrittenTolerance));
  EXPECT_THROW(back.variant("side_handle+grip"), std::invalid_argument);
}

TEST_F(GraspFileTest, MalformedInputIsNamed) {
  expectError(exampleWith("designed_on:", "designed_by: x\n    designed_on:"), "variants[0].designed_by");
  expectError(exampleWith("function: region", "function: pull"), "variants[0].left.function");
  expectError(exampleWith("function: region", "function: hold"), "no functional constraint");
  expectError(exampleWith("quaternion: [1, 0, 0, 0]", "quaternion: [2, 0, 0, 0]"), "quaternion");
  expectError(exampleWith("anchor: [0, 0, 0.29]", "anchor: [0, 0]"), "variants[0].left.anchor");
  expectError(exampleWith("format_version: 1", "format_version: 7"), "format_version");
  std::string text = canonicalGraspsYaml(example());
  expectError(write(text.substr(0, text.find("    right:"))), "variants[0].right: missing");
  const std::string variant = text.substr(text.find("  - name:"));
  expectError(write(text + variant), "given twice");
  expectError(dir_ + "/none.yaml", "cannot open");
}

TEST_F(GraspFileTest, AnchorsMustLieOnTheInstance) {
  const objects::ObjectInstance can = objects::category("watering_can").generate({}, objects::Split::kTrain, 9);
  CanonicalGrasps g = example();
  EXPECT_NO_THROW(checkAgainst(g, can, "example"));
  g.variants[0].right.anchor.x() = -1.0;
  EXPECT_THROW(checkAgainst(g, can, "example"), std::runtime_error);
  g = example();
  g.variants[0].left.region = "spout";
  EXPECT_THROW(checkAgainst(g, can, "example"), std::runtime_error);
  // Given as points (a category trained from files): the bounding box only, no regions.
  EXPECT_NO_THROW(checkAnchors(g, can.surface.vertices, can.name, "example"));
  g.variants[0].left.anchor.z() = 2.0;
  try {
    checkAnchors(g, can.surface.vertices, can.name, "example");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("left hand"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(can.name), std::string::npos) << e.what();
  }
  EXPECT_THROW(checkAnchors(g, {}, "empty", "example"), std::runtime_error);
}

// Every committed grasp file loads, names its shape space's canonical instance and has a
// variant for each of that model's grasp variants.
TEST_F(GraspFileTest, CommittedFilesMatchTheirShapeSpaces) {
  int files = 0;
  for (const auto& c : objects::categories()) {
    const std::string path = std::string(test::kModelsDir) + "/grasps/" + c.name + ".yaml";
    if (!std::filesystem::exists(path)) continue;
    ++files;
    const CanonicalGrasps g = loadCanonicalGrasps(path);
    const ShapeSpaceModel m = loadShapeSpace(std::string(test::kModelsDir) + "/shape_spaces/" + c.name + ".json");
    EXPECT_EQ(g.category, c.name);
    EXPECT_EQ(g.canonical_instance, m.canonical_instance) << path;
    for (const auto& r : m.grasp_regressions) EXPECT_NO_THROW(g.variant(r.variant)) << path << ": " << r.variant;
  }
  EXPECT_GE(files, 3);
}

}  // namespace
}  // namespace dualpick::shape
