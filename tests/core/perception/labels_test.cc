#include "dualpick/core/perception/labels.h"

#include <gtest/gtest.h>

namespace dualpick::perception {
namespace {

TEST(Labels, NamesAndIndicesAgree) {
  ASSERT_EQ(classCount(), 4);
  EXPECT_EQ(labelOf("background"), kBackgroundLabel);
  EXPECT_EQ(labelOf("watering_can"), 1);
  EXPECT_EQ(labelOf("drill"), 2);
  EXPECT_EQ(labelOf("distractor"), kDistractorLabel);
  try {
    labelOf("mug");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mug"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("drill"), std::string::npos);
  }
}

TEST(Labels, IouCountsIntersectionOverUnion) {
  LabelImage a{4, 1, {1, 1, 0, 2}}, b{4, 1, {1, 0, 1, 2}};
  EXPECT_DOUBLE_EQ(classIou(a, b, 1), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(classIou(a, b, 2), 1.0);
  EXPECT_DOUBLE_EQ(classIou(a, b, 3), 1.0);  // absent from both
  LabelImage c{2, 1, {0, 0}};
  EXPECT_THROW(classIou(a, c, 1), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::perception
