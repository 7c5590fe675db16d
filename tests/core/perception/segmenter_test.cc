// The committed weights on a fixed rendered frame (test-split instances, a seed outside
// make-data's range).
#include "dualpick/core/perception/segmenter.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "dualpick/core/objects/categories.h"
#include "dualpick/sim/scene_generator.h"
#include "dualpick_test_paths.h"

namespace dualpick::perception {
namespace {

constexpr double kIouMin = 0.75;  // a fixed frame; the benchmark measures the mean over 100+
constexpr unsigned long long kSceneSeed = 2000000001ULL;

TEST(Segmenter, CommittedWeightsSegmentAFixedRenderedFrame) {
  const std::string weights = std::string(test::kModelsDir) + "/segmentation/refinenet_small.pt";
  ASSERT_TRUE(std::filesystem::exists(weights)) << weights;
  const Segmenter segmenter = Segmenter::load(weights);
  for (const char* category : {"watering_can", "drill"}) {
    const sim::SceneGenerator generator({objects::category(category).generate({}, objects::Split::kTest, 0)});
    sim::GeneratedScene scene = generator.generate(kSceneSeed);
    for (unsigned long long k = 1; !scene.ok() && k < 10; ++k) scene = generator.generate(kSceneSeed + k);
    ASSERT_TRUE(scene.ok()) << scene.reason;
    const SegmentationResult r = segmenter.segment(scene.sample.frame);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_GT(classIou(r.labels, scene.sample.labels, labelOf(category)), kIouMin) << category;
  }
}

}  // namespace
}  // namespace dualpick::perception
