// Every generated instance is a valid MuJoCo model and rests stably on the table.
#include <gtest/gtest.h>

#include <filesystem>

#include "dualpick/core/objects/categories.h"
#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/rest_check.h"
#include "dualpick_test_paths.h"

namespace dualpick::sim {
namespace {

class GeneratedObjectsTest : public ::testing::TestWithParam<const char*> {};

TEST_P(GeneratedObjectsTest, EveryInstanceCompilesAndRestsOnTheTable) {
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP();
  const auto& category = objects::category(GetParam());
  for (const objects::Split split : {objects::Split::kTrain, objects::Split::kTest}) {
    for (const auto& o : objects::generateSplit(category, objects::GenerateOptions{}, split)) {
      SCOPED_TRACE(o.name);
      const ModelPtr m = loadModelFromXmlString(standaloneMjcf(o), o.name);
      EXPECT_EQ(m->nbody, 2 + static_cast<int>(o.triggers.size()));  // world, the object and its triggers
      const RestResult rest = checkRestsOnTable(o);  // drift < 2 mm over 2 s, tilt < 0.02 rad
      EXPECT_TRUE(rest.ok) << rest.reason;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Families, GeneratedObjectsTest, ::testing::Values("watering_can", "drill", "spray_bottle"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param); });

}  // namespace
}  // namespace dualpick::sim
