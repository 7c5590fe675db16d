// saveShapeSpace / loadShapeSpace: full-precision round trip, and every kind of bad file gives a
// std::runtime_error naming the file and the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/QR>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/shape/shape_space.h"
#include "dualpick_test_paths.h"

namespace dualpick::shape {
namespace {

using nlohmann::json;

// One folder per test and process: ctest -j runs this file's tests side by side, and a shared
// folder would let one test's good.json.tmp be renamed under another.
std::string tempDir() {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string dir = ::testing::TempDir() + "/shape_space_io_test_" + test->name() + "_" +
                          std::to_string(static_cast<long>(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 0.1;
  return T;
}

// A consistent model of random values (values with many significant digits on purpose).
ShapeSpaceModel randomModel(int M = 40, int q = 3, int n = 5) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  auto random = [&](Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd A(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) A(i, j) = g(rng) / 3.0;
    return A;
  };
  ShapeSpaceModel m;
  m.category = "watering_can";
  for (int i = 0; i < n; ++i) m.training_instances.push_back("watering_can_train_0" + std::to_string(i));
  m.canonical_instance = m.training_instances[2];
  m.canonical = random(M, 3);
  m.beta = 0.123456789012345678;
  m.normalisation.mean = random(3, 1);
  m.normalisation.scale = 0.1 + 1e-17;
  m.w_mean = random(3 * M, 1);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(random(3 * M, q));
  m.w_basis = qr.householderQ() * Eigen::MatrixXd::Identity(3 * M, q);
  m.latent_variances = random(q, 1).cwiseAbs();
  m.explained_ratio = random(q, 1).cwiseAbs() / 10.0;
  m.training_latents = random(n, q);
  // Two grasp variants, the second instance alone in its own.
  m.grasp_regressions = {{"top_handle+rear_handle", random(kGraspDescriptorSize, 1), random(kGraspDescriptorSize, q)},
                         {"body+grip", random(kGraspDescriptorSize, 1), random(kGraspDescriptorSize, q)}};
  m.grasp_regressions[0].bar_fraction = {0.5012345678901234, std::numeric_limits<double>::quiet_NaN()};
  for (int i = 0; i < n; ++i) {
    m.grasp_variants.push_back(i == 1 ? "body+grip" : "top_handle+rear_handle");
    AnchoredGrasp grasp;
    grasp.anchors = {randomPose(rng), randomPose(rng), randomPose(rng), randomPose(rng)};
    for (auto& a : grasp.anchor_in_hand) a = random(3, 1);
    m.canonical_grasps.push_back(grasp);
  }
  return m;
}

void expectPosesEqual(const ControlPoses& a, const ControlPoses& b) {
  EXPECT_EQ(a.left_pregrasp.matrix(), b.left_pregrasp.matrix());
  EXPECT_EQ(a.left_grasp.matrix(), b.left_grasp.matrix());
  EXPECT_EQ(a.right_pregrasp.matrix(), b.right_pregrasp.matrix());
  EXPECT_EQ(a.right_grasp.matrix(), b.right_grasp.matrix());
}

void expectGraspsEqual(const AnchoredGrasp& a, const AnchoredGrasp& b) {
  expectPosesEqual(a.anchors, b.anchors);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(a.anchor_in_hand[k], b.anchor_in_hand[k]);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

// loadShapeSpace(path) must throw std::runtime_error naming the path and `field`.
void expectLoadError(const std::string& path, const std::string& field) {
  try {
    loadShapeSpace(path);
    ADD_FAILURE() << "no error for field " << field;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

class ShapeSpaceIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tempDir();
    good_ = dir_ + "/good.json";
    saveShapeSpace(randomModel(), good_);
    doc_ = json::parse(readText(good_));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Writes a modified copy of the good file and returns its path.
  std::string variant(const std::string& name, const json& doc) {
    const std::string path = dir_ + "/" + name + ".json";
    writeText(path, doc.dump());
    return path;
  }
  std::string dir_, good_;
  json doc_;
};

TEST_F(ShapeSpaceIo, RoundTripIsExact) {
  const ShapeSpaceModel m = randomModel();
  const ShapeSpaceModel l = loadShapeSpace(good_);
  EXPECT_EQ(l.category, m.category);
  EXPECT_EQ(l.canonical_instance, m.canonical_instance);
  EXPECT_EQ(l.training_instances, m.training_instances);
  EXPECT_EQ(l.canonical, m.canonical);
  EXPECT_EQ(l.beta, m.beta);
  EXPECT_EQ(l.normalisation.mean, m.normalisation.mean);
  EXPECT_EQ(l.normalisation.scale, m.normalisation.scale);
  EXPECT_EQ(l.w_mean, m.w_mean);
  EXPECT_EQ(l.w_basis, m.w_basis);
  EXPECT_EQ(l.latent_variances, m.latent_variances);
  EXPECT_EQ(l.explained_ratio, m.explained_ratio);
  EXPECT_EQ(l.training_latents, m.training_latents);
  EXPECT_EQ(l.grasp_variants, m.grasp_variants);
  ASSERT_EQ(l.grasp_regressions.size(), m.grasp_regressions.size());
  for (std::size_t v = 0; v < m.grasp_regressions.size(); ++v) {
    EXPECT_EQ(l.grasp_regressions[v].variant, m.grasp_regressions[v].variant);
    EXPECT_EQ(l.grasp_regressions[v].offset, m.grasp_regressions[v].offset);
    EXPECT_EQ(l.grasp_regressions[v].matrix, m.grasp_regressions[v].matrix);
    for (std::size_t hand = 0; hand < 2; ++hand) {
      const double a = l.grasp_regressions[v].bar_fraction[hand], b = m.grasp_regressions[v].bar_fraction[hand];
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << v << " " << hand << ": " << a << " vs " << b;
    }
  }
  ASSERT_EQ(l.canonical_grasps.size(), m.canonical_grasps.size());
  for (std::size_t i = 0; i < m.canonical_grasps.size(); ++i) expectGraspsEqual(l.canonical_grasps[i], m.canonical_grasps[i]);
  // Saving the loaded model gives the same bytes; no temp file is left behind.
  const std::string again = dir_ + "/again.json";
  saveShapeSpace(l, again);
  EXPECT_EQ(readText(again), readText(good_));
  EXPECT_FALSE(std::filesystem::exists(again + ".tmp"));
  // The layout the header documents.
  EXPECT_EQ(doc_["format"], "dualpick-shape-space");
  EXPECT_EQ(doc_["version"], 4);
  EXPECT_EQ(doc_["grasp_regressions"][0]["bar_fraction"][0], 0.5012345678901234);
  EXPECT_TRUE(doc_["grasp_regressions"][0]["bar_fraction"][1].is_null());
  EXPECT_EQ(doc_["w_basis"].size(), 3u);          // columns
  EXPECT_EQ(doc_["w_basis"][0].size(), 120u);     // 3M each
  EXPECT_EQ(doc_["grasp_regressions"].size(), 2u);
  EXPECT_EQ(doc_["grasp_regressions"][1]["matrix"].size(), static_cast<std::size_t>(kGraspDescriptorSize));
  EXPECT_EQ(doc_["canonical_grasps"][1]["variant"], "body+grip");
  EXPECT_EQ(doc_["canonical_grasps"][1]["instance"], m.training_instances[1]);
}

TEST_F(ShapeSpaceIo, MissingFileNamesTheFile) {
  const std::string path = dir_ + "/absent.json";
  try {
    loadShapeSpace(path);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(ShapeSpaceIo, CorruptJsonNamesTheFile) {
  const std::string text = readText(good_);
  const std::string path = dir_ + "/truncated.json";
  writeText(path, text.substr(0, text.size() / 2));
  try {
    loadShapeSpace(path);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("JSON"), std::string::npos) << e.what();
  }
  writeText(path, "[1, 2, 3]");
  expectLoadError(path, "(document)");
}

TEST_F(ShapeSpaceIo, WrongFormatAndVersion) {
  json d = doc_;
  d["format"] = "dualpick-objects";
  expectLoadError(variant("format", d), "format");
  d = doc_;
  d["version"] = 1;  // hand poses without anchors
  expectLoadError(variant("version", d), "version");
  d = doc_;
  d["version"] = 2;  // one grasp regression for all variants
  expectLoadError(variant("version_2", d), "version");
  d = doc_;
  d["version"] = 3;  // no bar fractions
  expectLoadError(variant("version_3", d), "version");
  d = doc_;
  d["version"] = "1";
  expectLoadError(variant("version_string", d), "version");
}

TEST_F(ShapeSpaceIo, EveryMissingFieldIsNamed) {
  for (const auto& [key, value] : doc_.items()) {
    json d = doc_;
    d.erase(key);
    expectLoadError(variant("missing_" + key, d), key);
  }
  json d = doc_;
  d["normalisation"].erase("scale");
  expectLoadError(variant("missing_scale", d), "normalisation.scale");
  d = doc_;
  d["canonical_grasps"][3].erase("right_grasp");
  expectLoadError(variant("missing_pose", d), "canonical_grasps[3].right_grasp");
  d = doc_;
  d["canonical_grasps"][2]["left_grasp"].erase("anchor_in_hand");
  expectLoadError(variant("missing_anchor", d), "canonical_grasps[2].left_grasp.anchor_in_hand");
}

TEST_F(ShapeSpaceIo, InconsistentSizesAreNamed) {
  auto drop = [](json& array) { array.erase(array.size() - 1); };
  struct Case {
    const char* field;
    std::function<void(json&)> edit;
  };
  const std::vector<Case> cases = {
      {"canonical[0]", [&](json& d) { drop(d["canonical"][0]); }},
      {"w_mean", [&](json& d) { drop(d["w_mean"]); }},
      {"w_basis[1]", [&](json& d) { drop(d["w_basis"][1]); }},
      {"w_basis", [&](json& d) { d["w_basis"] = json::array(); }},
      {"latent_variances", [&](json& d) { drop(d["latent_variances"]); }},
      {"explained_ratio", [&](json& d) { d["explained_ratio"].push_back(0.1); }},
      {"training_latents", [&](json& d) { drop(d["training_latents"]); }},
      {"training_latents[2]", [&](json& d) { drop(d["training_latents"][2]); }},
      {"canonical_grasps[1].variant", [&](json& d) { drop(d["grasp_regressions"]); }},
      {"grasp_regressions", [&](json& d) { d["grasp_regressions"] = json::array(); }},
      {"grasp_regressions[0].offset", [&](json& d) { drop(d["grasp_regressions"][0]["offset"]); }},
      {"grasp_regressions[1].matrix[5]", [&](json& d) { d["grasp_regressions"][1]["matrix"][5].push_back(1.0); }},
      {"grasp_regressions[0].bar_fraction", [&](json& d) { d["grasp_regressions"][0].erase("bar_fraction"); }},
      {"grasp_regressions[0].bar_fraction", [&](json& d) { drop(d["grasp_regressions"][0]["bar_fraction"]); }},
      {"grasp_regressions[1].bar_fraction", [&](json& d) { d["grasp_regressions"][1]["bar_fraction"][0] = 1.5; }},
      {"grasp_regressions[1].bar_fraction", [&](json& d) { d["grasp_regressions"][1]["bar_fraction"][1] = "half"; }},
      {"grasp_regressions[1].variant", [&](json& d) { d["grasp_regressions"][1]["variant"] = "top_handle+rear_handle"; }},
      {"canonical_grasps[3].variant", [&](json& d) { d["canonical_grasps"][3]["variant"] = "unknown+grip"; }},
      {"canonical_grasps[2].variant", [&](json& d) { d["canonical_grasps"][2].erase("variant"); }},
      {"canonical_grasps", [&](json& d) { drop(d["canonical_grasps"]); }},
      {"canonical_grasps[0].left_grasp.rotation", [&](json& d) { d["canonical_grasps"][0]["left_grasp"]["rotation"][0][0] = 2.0; }},
      {"canonical_grasps[1].instance", [&](json& d) { d["canonical_grasps"][1]["instance"] = "other"; }},
      {"canonical_grasps[0].right_pregrasp.anchor_in_hand",
       [&](json& d) { drop(d["canonical_grasps"][0]["right_pregrasp"]["anchor_in_hand"]); }},
      {"normalisation.mean", [&](json& d) { drop(d["normalisation"]["mean"]); }},
      {"canonical_instance", [&](json& d) { d["canonical_instance"] = "not_trained"; }},
      {"beta", [&](json& d) { d["beta"] = -1.0; }},
      {"beta", [&](json& d) { d["beta"] = "wide"; }},
      {"w_mean[4]", [&](json& d) { d["w_mean"][4] = nullptr; }},
      {"w_basis", [&](json& d) { d["w_basis"][0][0] = 5.0; }},  // not orthonormal
  };
  int k = 0;
  for (const Case& c : cases) {
    json d = doc_;
    c.edit(d);
    expectLoadError(variant("size_" + std::to_string(k++), d), c.field);
  }
}

TEST_F(ShapeSpaceIo, SaveRefusesAnInconsistentModelAndKeepsTheOldFile) {
  const std::string before = readText(good_);
  ShapeSpaceModel m = randomModel();
  m.grasp_regressions[1].matrix.resize(kGraspDescriptorSize, 2);
  m.grasp_regressions[1].matrix.setZero();
  try {
    saveShapeSpace(m, good_);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(good_), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grasp_regressions[1].matrix"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readText(good_), before);
  m = randomModel();
  m.w_mean[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(saveShapeSpace(m, good_), std::runtime_error);
  EXPECT_EQ(readText(good_), before);
  // An unwritable place names the path.
  const std::string nowhere = dir_ + "/no/such/dir/model.json";
  try {
    saveShapeSpace(randomModel(), nowhere);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(nowhere), std::string::npos) << e.what();
  }
}

// The committed models (models/shape_spaces, written by `dualpick train shape-space`) load and
// evaluate: a format change that would orphan them fails here.
TEST(CommittedShapeSpaces, LoadAndEvaluate) {
  for (const std::string name : {"watering_can", "drill", "spray_bottle"}) {
    const std::string path = std::string(dualpick::test::kModelsDir) + "/shape_spaces/" + name + ".json";
    const ShapeSpaceModel m = loadShapeSpace(path);
    EXPECT_EQ(m.category, name);
    EXPECT_EQ(static_cast<int>(m.training_instances.size()), objects::category(name).shape_space_instances);
    EXPECT_GE(m.latentDimension(), 1);
    EXPECT_GE(m.explained_ratio.sum(), 0.95);
    const Eigen::VectorXd x = m.training_latents.row(0).transpose();
    const ControlPoses p = m.transferGrasp(x);
    EXPECT_TRUE(p.left_grasp.matrix().allFinite() && p.right_grasp.matrix().allFinite());
    EXPECT_TRUE(m.shape(x).allFinite());
  }
}

TEST(CommittedShapeSpaces, TheHandsPlacesAlongTheirBars) {
  // The cans' grasps are learned (train grasps) from a motion at the middle of each handle's
  // straight part: the top handle's stays there; the rear handle's learned places spread more than
  // ShapeSpaceOptions::max_bar_fraction_spread, so training keeps none (NaN) or a consistent one.
  // The drills' (the families' own) left hand 3/4 along the side handle (its middle, 1/4 of its
  // length out); a drill's grip is held just under the trigger, at an end of the grip's straight
  // part, which training drops.
  constexpr double kMiddleTol = 0.05;
  const std::string dir = std::string(dualpick::test::kModelsDir) + "/shape_spaces/";
  const ShapeSpaceModel cans = loadShapeSpace(dir + "watering_can.json");
  ASSERT_EQ(cans.grasp_regressions.size(), 1u);
  EXPECT_NEAR(cans.grasp_regressions[0].bar_fraction[0], 0.5, kMiddleTol);
  const double rear = cans.grasp_regressions[0].bar_fraction[1];
  const ShapeSpaceOptions defaults;
  EXPECT_TRUE(std::isnan(rear) || (rear >= defaults.min_bar_fraction && rear <= defaults.max_bar_fraction)) << rear;
  const ShapeSpaceModel drills = loadShapeSpace(dir + "drill.json");
  for (const GraspRegression& g : drills.grasp_regressions) {
    EXPECT_TRUE(std::isnan(g.bar_fraction[1])) << g.variant << ": the grip";
    if (g.variant == "side_handle+grip") {
      EXPECT_GT(g.bar_fraction[0], 0.5) << "the side handle's outer half";
    }
  }
}

}  // namespace
}  // namespace dualpick::shape
