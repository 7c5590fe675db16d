#include "dualpick/sim/scene_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/perception/labels.h"

namespace dualpick::sim {
namespace {

constexpr double kBoxMargin = 0.015;      // m: Kinect noise and the label/depth edge
constexpr double kInBoxFraction = 0.95;   // of the target's labelled pixels with valid depth
constexpr int kScenes = 2;

std::vector<objects::ObjectInstance> targets() {
  return {objects::category("watering_can").generate({}, objects::Split::kTrain, 0),
          objects::category("drill").generate({}, objects::Split::kTrain, 0)};
}

TEST(SceneGenerator, LabelsMatchTheTargetsDepthAndAreDeterministic) {
  const std::vector<objects::ObjectInstance> objects = targets();
  const SceneGenerator generator(objects);
  int visible = 0;
  for (unsigned long long seed = 1; seed <= kScenes; ++seed) {
    const GeneratedScene s = generator.generate(seed);
    if (s.status == SceneStatus::kNotVisible) continue;
    ASSERT_TRUE(s.ok()) << s.reason;
    ++visible;
    const perception::LabelledFrame& f = s.sample;
    ASSERT_EQ(f.labels.labels.size(), f.frame.depth.size());
    const auto it = std::find_if(objects.begin(), objects.end(), [&](const auto& o) { return o.name == f.truth.instance; });
    ASSERT_NE(it, objects.end());
    Eigen::AlignedBox3d box = it->surface.bounds();
    box.min().array() -= kBoxMargin;
    box.max().array() += kBoxMargin;
    const std::uint8_t label = perception::labelOf(f.truth.category);
    const Eigen::Isometry3d T_object_camera = f.truth.T_base_object.inverse() * f.frame.T_base_camera;
    int inside = 0, counted = 0;
    for (int v = 0; v < f.frame.intrinsics.height; ++v) {
      for (int u = 0; u < f.frame.intrinsics.width; ++u) {
        const float z = f.frame.depthAt(u, v);
        if (f.labels.at(u, v) != label || !(z > 0.0f)) continue;
        ++counted;
        inside += box.contains(T_object_camera * f.frame.intrinsics.backProject(u, v, z));
      }
    }
    ASSERT_GT(counted, 100);
    EXPECT_GE(static_cast<double>(inside) / counted, kInBoxFraction) << "seed " << seed;
    EXPECT_EQ(s.target_pixels, static_cast<int>(std::count(f.labels.labels.begin(), f.labels.labels.end(), label)));

    if (seed != 1) continue;  // determinism: once (a scene takes seconds)
    const GeneratedScene again = generator.generate(seed);
    EXPECT_EQ(again.sample.labels.labels, f.labels.labels);
    EXPECT_EQ(again.sample.frame.depth, f.frame.depth);
    EXPECT_TRUE(again.sample.truth.T_base_object.isApprox(f.truth.T_base_object));
  }
  EXPECT_GE(visible, kScenes - 1);
}

constexpr double kSettleTol = 0.02;  // m and rad the target may move while settling

// A region of one placement: every scene puts the target there (bench perception --scenario).
TEST(SceneGenerator, TheTargetStandsInsideTheGivenRegion) {
  SceneGeneratorOptions o;
  o.x_min = o.x_max = 0.9;
  o.y_min = o.y_max = 0.1;
  o.yaw_min = o.yaw_max = 1.2;
  const std::vector<objects::ObjectInstance> objects = targets();
  const SceneGenerator generator(objects, o);
  const GeneratedScene a = generator.generate(3), b = generator.generate(4);
  ASSERT_TRUE(a.ok() && b.ok()) << a.reason << b.reason;
  for (const GeneratedScene* s : {&a, &b}) {
    const Eigen::Matrix3d R = s->sample.truth.T_base_object.linear();
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 1.2, kSettleTol);
  }
  // The base frame is the world's moved, not turned: the same origin in both scenes.
  EXPECT_NEAR((a.sample.truth.T_base_object.translation() - b.sample.truth.T_base_object.translation()).head<2>().norm(),
              0.0, kSettleTol);
  o.yaw_min = 1.3;
  EXPECT_THROW(SceneGenerator(objects, o), std::invalid_argument);
}

TEST(SceneGenerator, RejectsTargetsWithoutAClass) {
  std::vector<objects::ObjectInstance> objects = targets();
  objects[0].category = "mug";
  EXPECT_THROW(SceneGenerator{objects}, std::invalid_argument);
  EXPECT_THROW(SceneGenerator{{}}, std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::sim
