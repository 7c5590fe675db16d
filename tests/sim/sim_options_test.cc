#include "dualpick/sim/sim_options.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace dualpick::sim {
namespace {

class SimOptionsTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("dualpick_sim_options_" + std::to_string(::getpid()) + "_" + std::to_string(count_++) + ".yaml");
    std::ofstream(path) << text;
    files_.push_back(path);
    return path.string();
  }
  void TearDown() override {
    for (const auto& f : files_) std::filesystem::remove(f);
  }
  std::string errorOf(const std::string& text) {
    try {
      loadSimOptions(write(text));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  int count_ = 0;
  std::vector<std::filesystem::path> files_;
};

TEST_F(SimOptionsTest, FieldsOverrideDefaultsAndOthersStay) {
  const SimOptions o = loadSimOptions(write("physics:\n  timestep: 0.001\ntable:\n  height: 0.9\nhome:\n  j_arm1_4: -1.0\n"));
  EXPECT_DOUBLE_EQ(o.physics.timestep, 0.001);
  EXPECT_DOUBLE_EQ(o.table.height, 0.9);
  EXPECT_DOUBLE_EQ(o.home.at("j_arm1_4"), -1.0);
  EXPECT_EQ(o.home.size(), 1u);  // a given map replaces the default
  EXPECT_DOUBLE_EQ(o.table.depth, SimOptions{}.table.depth);
}

TEST_F(SimOptionsTest, UnknownKeyIsNamedWithItsPath) {
  const std::string e = errorOf("table:\n  heigth: 0.9\n");
  EXPECT_NE(e.find("table.heigth"), std::string::npos) << e;
}

TEST_F(SimOptionsTest, WrongTypeAndBadValuesAreNamed) {
  EXPECT_NE(errorOf("physics:\n  timestep: fast\n").find("physics.timestep"), std::string::npos);
  EXPECT_NE(errorOf("physics:\n  timestep: -1\n").find("physics.timestep"), std::string::npos);
  EXPECT_NE(errorOf("physics:\n  integrator: verlet\n").find("physics.integrator"), std::string::npos);
  EXPECT_NE(errorOf("physics:\n  solver: jacobi\n").find("physics.solver"), std::string::npos);
  EXPECT_NE(errorOf("physics:\n  iterations: 0\n").find("physics.iterations"), std::string::npos);
  EXPECT_NE(errorOf("physics:\n  tolerance: -1e-6\n").find("physics.tolerance"), std::string::npos);
  EXPECT_NE(errorOf("hands:\n  left:\n    power: {}\n").find("open"), std::string::npos);
}

TEST_F(SimOptionsTest, MalformedYamlAndMissingFileNameTheFile) {
  const std::string path = write("physics: [unclosed\n");
  try {
    loadSimOptions(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(loadSimOptions("/nonexistent/options.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace dualpick::sim
