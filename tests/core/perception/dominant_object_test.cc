#include "dualpick/core/perception/dominant_object.h"

#include <gtest/gtest.h>

namespace dualpick::perception {
namespace {

constexpr int kW = 64, kH = 48;

robot::RgbdFrame flatFrame(float depth) {
  robot::RgbdFrame f;
  f.intrinsics.width = kW;
  f.intrinsics.height = kH;
  f.rgb.assign(3 * kW * kH, 128);
  f.depth.assign(kW * kH, depth);
  return f;
}

LabelImage blank() { return LabelImage{kW, kH, std::vector<std::uint8_t>(kW * kH, 0)}; }

void fill(LabelImage& l, int u0, int v0, int u1, int v1, std::uint8_t label) {
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) l.labels[static_cast<size_t>(v * kW + u)] = label;
}

TEST(DominantObject, KeepsTheLargestRegionOfTheCategory) {
  LabelImage l = blank();
  fill(l, 2, 2, 12, 12, 2);    // 100 px drill
  fill(l, 30, 10, 50, 30, 2);  // 400 px drill: dominant
  fill(l, 5, 30, 30, 45, 1);   // larger, but a watering can
  DominantObjectOptions o;
  o.min_pixels = 50;
  o.edge_erosion_px = 0;
  const ObjectMask m = findDominantObject(l, flatFrame(1.0f), "drill", o);
  ASSERT_TRUE(m.ok()) << m.reason;
  EXPECT_EQ(m.regions, 2);
  EXPECT_EQ(m.region_pixels, 400);
  EXPECT_EQ(m.pixels, 400);
  EXPECT_EQ(m.mask[static_cast<size_t>(20 * kW + 40)], 1);
  EXPECT_EQ(m.mask[static_cast<size_t>(5 * kW + 5)], 0);
  ASSERT_EQ(m.contour.size(), 1u);
}

TEST(DominantObject, ErodesAtDepthEdgesAndInvalidDepth) {
  LabelImage l = blank();
  fill(l, 10, 10, 40, 40, 1);
  robot::RgbdFrame f = flatFrame(1.0f);
  for (int v = 10; v < 40; ++v)
    for (int u = 25; u < 40; ++u) f.depth[static_cast<size_t>(v * kW + u)] = 1.3f;  // a step at u = 25
  f.depth[static_cast<size_t>(20 * kW + 15)] = 0.0f;                               // one invalid pixel
  DominantObjectOptions o;
  o.edge_erosion_px = 2;
  const ObjectMask m = findDominantObject(l, f, "watering_can", o);
  ASSERT_TRUE(m.ok()) << m.reason;
  EXPECT_EQ(m.region_pixels, 900);
  EXPECT_LT(m.pixels, 900);
  EXPECT_EQ(m.mask[static_cast<size_t>(20 * kW + 25)], 0);  // at the step
  EXPECT_EQ(m.mask[static_cast<size_t>(20 * kW + 15)], 0);  // invalid
  EXPECT_EQ(m.mask[static_cast<size_t>(30 * kW + 18)], 1);  // away from both
  EXPECT_EQ(m.mask[static_cast<size_t>(30 * kW + 33)], 1);
}

TEST(DominantObject, EmptyOrMismatchedInputsGiveAReason) {
  const ObjectMask empty = findDominantObject(LabelImage{}, flatFrame(1.0f), "drill");
  EXPECT_EQ(empty.status, ObjectMaskStatus::kEmptyLabels);
  EXPECT_FALSE(empty.reason.empty());
  const ObjectMask none = findDominantObject(blank(), flatFrame(1.0f), "drill");
  EXPECT_EQ(none.status, ObjectMaskStatus::kNoObject);
  EXPECT_NE(none.reason.find("drill"), std::string::npos);
  LabelImage small{8, 8, std::vector<std::uint8_t>(64, 2)};
  EXPECT_EQ(findDominantObject(small, flatFrame(1.0f), "drill").status, ObjectMaskStatus::kBadInput);
  EXPECT_THROW(findDominantObject(blank(), flatFrame(1.0f), "mug"), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::perception
