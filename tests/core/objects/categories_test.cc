// The generated families: valid closed surfaces, plausible masses, novel test instances,
// grasps that face their handles from outside the collision model, byte-identical output.
#include "dualpick/core/objects/categories.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dualpick/core/objects/convex_decomposition.h"
#include "dualpick/core/objects/object_io.h"
#include "dualpick/core/shape/shape_space.h"

namespace dualpick::objects {
namespace {

constexpr double kGraspReach = 0.14;      // m: palm origin to the grasped region's centre (the SVH seats a bar 12.5 cm out)
constexpr double kSurfaceReach = 0.11;    // m: palm origin (the palm's base) to the object's surface (a spray bottle's
                                          // neck stands clear of the rest: its SVH palm base is 10.3-10.5 cm off)
constexpr double kContactTol = 0.01;      // m: the palm's bar contact point to the handle surface
constexpr double kPregraspBackoff = 0.05; // m: the pre-grasp is at least this much farther from the surface
constexpr double kCoverageTol = 0.004;    // m: surface to collision model (blend fillets stick out a little)
constexpr double kVolumeRelTol = 0.02;    // the surface's enclosed volume vs the convex parts' (upper bound)

struct MassRange {
  const char* category;
  double lo, hi;  // kg, plausible real masses: cans 0.3-1.5 empty, drills 1-3, spray bottles 0.3-0.9
};

void PrintTo(const MassRange& r, std::ostream* os) { *os << r.category; }

class CategoryTest : public ::testing::TestWithParam<MassRange> {
 protected:
  static const std::vector<ObjectInstance>& instances(const std::string& name, Split split) {
    static std::map<std::pair<std::string, int>, std::vector<ObjectInstance>> cache;
    auto& entry = cache[{name, static_cast<int>(split)}];
    if (entry.empty()) entry = generateSplit(category(name), GenerateOptions{}, split);
    return entry;
  }
};

const FunctionalRegion* regionNamed(const ObjectInstance& o, const std::string& name) {
  for (const auto& f : o.functional)
    if (f.name == name) return &f;
  return nullptr;
}

TEST_P(CategoryTest, InstancesAreClosedPlausibleAndCovered) {
  for (const Split split : {Split::kTrain, Split::kTest}) {
    const auto& all = instances(GetParam().category, split);
    ASSERT_EQ(all.size(), split == Split::kTrain ? 12u : 6u);
    for (const auto& o : all) {
      SCOPED_TRACE(o.name);
      EXPECT_TRUE(isClosedManifold(o.surface));
      EXPECT_EQ(connectedComponents(o.surface), 1);
      EXPECT_GE(o.mass, GetParam().lo);
      EXPECT_LE(o.mass, GetParam().hi);
      EXPECT_NEAR(o.surface.bounds().min().z(), 0.0, GenerateOptions{}.mesh_cell);  // rests on z = 0
      EXPECT_GT(o.com.z(), 0.0);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(o.inertia);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
      EXPECT_LT(coverageDistance(o.surface, o.collision, 2000, 3), kCoverageTol);
      // The parts follow the surface: their volume exceeds it only by the fillets and overlaps.
      EXPECT_GT(massFromParts(o.collision).volume, (1.0 - kVolumeRelTol) * massProperties(o.surface).volume);
    }
  }
}

TEST_P(CategoryTest, GraspsFaceTheirHandleFromOutside) {
  for (const auto& o : instances(GetParam().category, Split::kTrain)) {
    for (const HandGrasp* g : {&o.left, &o.right}) {
      SCOPED_TRACE(o.name + " " + g->region);
      const FunctionalRegion* region = regionNamed(o, g->region);
      const bool is_body = g->region == "body";  // a pistol drill's support grasp
      ASSERT_TRUE(region || is_body) << "grasp region without a functional region";
      const Eigen::Vector3d palm = g->T_object_grasp.translation();
      for (const auto& part : o.collision) EXPECT_GT(partHull(part).distance(palm), 0.0) << part.name;
      const double d_grasp = distanceToSurface(o.surface, palm);
      EXPECT_LT(distanceToSurface(o.surface, graspAnchor(*g)), kContactTol);
      EXPECT_LT(d_grasp, kSurfaceReach);
      EXPECT_GT(distanceToSurface(o.surface, g->T_object_pregrasp.translation()), d_grasp + kPregraspBackoff);
      if (region) {
        const Eigen::Vector3d in_palm = g->T_object_grasp.inverse() * region->centre;
        EXPECT_GT(in_palm.z(), 0.0);  // towards the fingers
        EXPECT_LT(in_palm.norm(), kGraspReach);
      }
      EXPECT_LT((g->T_object_grasp.linear().transpose() * g->T_object_grasp.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    }
  }
}

TEST_P(CategoryTest, PregraspsBackOffTheWayEachHandTakesItsBar) {
  // The SVH (right) closes from its palm, so it comes along the palm normal; the HERI (left)
  // takes the bar between its finger row and its thumb, so it slides on along its fingers.
  constexpr double kAlignedTol = 1e-9;
  for (const auto& o : instances(GetParam().category, Split::kTrain)) {
    for (const HandGrasp* g : {&o.left, &o.right}) {
      SCOPED_TRACE(o.name + " " + g->region);
      const Eigen::Vector3d back = g->T_object_grasp.inverse() * g->T_object_pregrasp.translation();
      const Eigen::Vector3d expected = g == &o.right ? -Eigen::Vector3d::UnitX() : -Eigen::Vector3d::UnitZ();
      EXPECT_LT((back.normalized() - expected).norm(), kAlignedTol);
      EXPECT_LT((g->T_object_pregrasp.linear() - g->T_object_grasp.linear()).norm(), kAlignedTol);
    }
  }
}

// The refinement's range of a hand's bar radius (Category::bar_radius) must keep the category's
// own bars: every instance's bar for that hand (parameter "<region>_radius") is within it.
TEST_P(CategoryTest, TheBarRadiusRangeKeepsEveryInstancesBars) {
  const Category& c = category(GetParam().category);
  for (const Split split : {Split::kTrain, Split::kTest})
    for (const auto& o : instances(GetParam().category, split))
      for (const auto& [hand, grasp] : {std::make_pair(0, &o.left), std::make_pair(1, &o.right)}) {
        const auto [low, high] = c.bar_radius[static_cast<std::size_t>(hand)];
        if (low == 0.0 && high == 0.0) continue;
        const auto it = o.parameters.find(grasp->region + "_radius");
        ASSERT_NE(it, o.parameters.end()) << o.name << ": no parameter " << grasp->region << "_radius";
        if (low > 0.0) {
          EXPECT_GE(it->second, low) << o.name << " " << grasp->region;
        }
        if (high > 0.0) {
          EXPECT_LE(it->second, high) << o.name << " " << grasp->region;
        }
      }
}

TEST_P(CategoryTest, TestInstancesLeaveTheTrainingRange) {
  // Every test instance has a parameter outside the range all training instances span.
  const auto& train = instances(GetParam().category, Split::kTrain);
  for (const auto& o : instances(GetParam().category, Split::kTest)) {
    bool outside = false;
    for (const auto& [key, value] : o.parameters) {
      double lo = 1e300, hi = -1e300;
      for (const auto& t : train) {
        lo = std::min(lo, t.parameters.at(key));
        hi = std::max(hi, t.parameters.at(key));
      }
      outside = outside || value < lo || value > hi;
    }
    EXPECT_TRUE(outside) << o.name;
  }
}

TEST_P(CategoryTest, SameSeedGivesByteIdenticalFilesAndOtherSeedsDiffer) {
  const auto dir = std::filesystem::temp_directory_path() / ("dualpick_categories_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  GenerateOptions options;
  const ObjectInstance first = category(GetParam().category).generate(options, Split::kTest, 1);
  const ObjectInstance again = category(GetParam().category).generate(options, Split::kTest, 1);
  writeInstance((dir / "a").string(), first);
  writeInstance((dir / "b").string(), again);
  auto bytes = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  for (const char* ext : {".json", ".obj"})
    EXPECT_EQ(bytes(dir / "a" / (first.name + ext)), bytes(dir / "b" / (first.name + ext))) << ext;
  options.seed += 1;
  EXPECT_NE(category(GetParam().category).generate(options, Split::kTest, 1).parameters, first.parameters);

  const ObjectInstance back = readInstance((dir / "a" / (first.name + ".json")).string());
  EXPECT_EQ(back.parameters, first.parameters);
  EXPECT_EQ(back.surface.triangles.size(), first.surface.triangles.size());
  EXPECT_NEAR(back.mass, first.mass, 1e-12);
  EXPECT_LT((back.right.T_object_grasp.matrix() - first.right.T_object_grasp.matrix()).norm(), 1e-9);
  EXPECT_LT((back.right.palm_contact - first.right.palm_contact).norm(), 1e-12);
  EXPECT_LT((back.left.palm_contact - first.left.palm_contact).norm(), 1e-12);
  ASSERT_EQ(back.functional.size(), first.functional.size());
  for (std::size_t r = 0; r < first.functional.size(); ++r) {
    EXPECT_EQ(back.functional[r].name, first.functional[r].name);
    ASSERT_EQ(back.functional[r].path.size(), first.functional[r].path.size()) << first.functional[r].name;
    for (std::size_t k = 0; k < first.functional[r].path.size(); ++k)
      EXPECT_LT((back.functional[r].path[k] - first.functional[r].path[k]).norm(), 1e-12);
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Families, CategoryTest,
                         ::testing::Values(MassRange{"watering_can", 0.3, 1.5}, MassRange{"drill", 1.0, 3.0},
                                           MassRange{"spray_bottle", 0.3, 0.9}),
                         [](const ::testing::TestParamInfo<MassRange>& p) { return std::string(p.param.category); });

TEST(Categories, RegistryNamesAndErrors) {
  ASSERT_EQ(categories().size(), 3u);
  EXPECT_EQ(category("drill").name, "drill");
  try {
    category("teapot");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("watering_can"), std::string::npos) << e.what();
  }
  EXPECT_THROW(splitFromString("validation"), std::invalid_argument);
  // Each entry names a canonical choice training knows.
  for (const Category& c : categories()) EXPECT_NO_THROW(shape::canonicalChoiceFromString(c.shape_space_canonical)) << c.name;
}

// A can's handles are tubes about their polylines, arms included: the middle of an arm is on the
// handle, a point of the body beside the handle is not; a drill's trigger is a ball.
TEST(FunctionalRegions, HandlesAreTubesAboutTheirWholePolyline) {
  constexpr double kTol = 1e-12;
  const ObjectInstance can = category("watering_can").generate(GenerateOptions{}, Split::kTest, 2);
  for (const FunctionalRegion& r : can.functional) {
    SCOPED_TRACE(r.name);
    ASSERT_EQ(r.path.size(), 4u);
    const Eigen::Vector3d arm_middle = 0.5 * (r.path[0] + r.path[1]);
    EXPECT_NEAR(r.distanceToCore(arm_middle), 0.0, kTol);
    EXPECT_NEAR(r.distanceToCore(arm_middle + 0.05 * Eigen::Vector3d::UnitY()), 0.05, kTol);  // the polyline lies in y = 0
    EXPECT_GT(r.distanceToCore(r.path[0]), -kTol);
  }
  FunctionalRegion ball{"trigger", Eigen::Vector3d(0.1, 0.0, 0.0), 0.01, {}};
  EXPECT_NEAR(ball.distanceToCore(Eigen::Vector3d(0.1, 0.03, 0.04)), 0.05, kTol);
  // Past the polyline's ends the distance is to the end point.
  FunctionalRegion bar{"bar", Eigen::Vector3d::Zero(), 0.01, {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()}};
  EXPECT_NEAR(bar.distanceToCore(Eigen::Vector3d(1.3, 0.4, 0.0)), 0.5, kTol);
  EXPECT_NEAR(bar.distanceToCore(Eigen::Vector3d(0.5, 0.0, -0.2)), 0.2, kTol);
}

TEST(ObjectIo, MalformedFileNamesTheField) {
  const auto path = std::filesystem::temp_directory_path() / ("dualpick_bad_object_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << R"({"name": "x", "category": "drill", "split": "train", "seed": 1, "parameters": {}, "density": 1,
                            "mass": -2})";
  try {
    readInstance(path.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}


// Categories trained from files: one per DIR/shape_spaces/NAME.json, the first folder's where a
// name is in several, never a built-in family's; no generator.
class CategoriesFromFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("dualpick_user_categories_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    for (const char* dir : {"a/shape_spaces", "b/shape_spaces"}) std::filesystem::create_directories(root_ / dir);
    for (const char* file : {"a/shape_spaces/mug.json", "a/shape_spaces/notes.txt", "b/shape_spaces/mug.json",
                             "b/shape_spaces/watering_can.json", "b/shape_spaces/jug.json"})
      std::ofstream(root_ / file) << "{}";
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  std::string dir(const char* name) const { return (root_ / name).string(); }
  std::filesystem::path root_;
};

TEST_F(CategoriesFromFilesTest, FoundByFileNameFirstFolderFirst) {
  const std::vector<Category> found = categoriesFromFiles({dir("missing"), dir("a"), dir("b")});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].name, "mug");
  EXPECT_EQ(found[0].models_directory, dir("a"));
  EXPECT_EQ(found[0].shapeSpaceFile(), dir("a") + "/shape_spaces/mug.json");
  EXPECT_EQ(found[0].graspFile(), dir("a") + "/grasps/mug.yaml");
  EXPECT_EQ(found[1].name, "jug");  // watering_can.json is the built-in family's name: not a new category
  for (const Category& c : found) EXPECT_FALSE(c.generated()) << c.name;
}

TEST_F(CategoriesFromFilesTest, NoGeneratorIsANamedError) {
  const std::vector<Category> found = categoriesFromFiles({dir("a")});
  ASSERT_EQ(found.size(), 1u);
  try {
    generateSplit(found[0], GenerateOptions{}, Split::kTest);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'mug'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("meshes"), std::string::npos) << e.what();
  }
}

TEST(Categories, BuiltInFamiliesHaveGeneratorsAndTheirModelFiles) {
  for (const char* name : {"watering_can", "drill", "spray_bottle"}) {
    const Category& c = category(name);
    EXPECT_TRUE(c.generated()) << name;
    EXPECT_TRUE(c.models_directory.empty()) << name;
    EXPECT_TRUE(std::filesystem::exists(c.shapeSpaceFile())) << c.shapeSpaceFile();
    EXPECT_TRUE(std::filesystem::exists(c.graspFile())) << c.graspFile();
  }
}

}  // namespace
}  // namespace dualpick::objects
