#include "dualpick/core/perception/segmentation_training.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

namespace dualpick::perception {
namespace {

constexpr int kW = 64, kH = 48;

NetworkConfig tinyConfig() {
  NetworkConfig c;
  c.stem_width = 8;
  c.block_widths = {8, 12, 16, 16};
  c.refine_width = 8;
  return c;
}

// A disk (watering can) nearer than a textured background, with a small square (drill).
LabelledFrame disk(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pos(14, 50), noise(0, 60);
  const int cu = pos(rng), cv = std::min(pos(rng), 34), r = 8;
  LabelledFrame f;
  f.frame.intrinsics.width = kW;
  f.frame.intrinsics.height = kH;
  f.frame.rgb.resize(3 * kW * kH);
  f.frame.depth.resize(kW * kH);
  f.labels = LabelImage{kW, kH, std::vector<std::uint8_t>(kW * kH, 0)};
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const size_t i = static_cast<size_t>(v * kW + u);
      const bool in = (u - cu) * (u - cu) + (v - cv) * (v - cv) < r * r;
      const bool sq = !in && u >= 2 && u < 10 && v >= 2 && v < 10;
      for (int c = 0; c < 3; ++c) f.frame.rgb[3 * i + static_cast<size_t>(c)] = static_cast<std::uint8_t>(in ? 200 : sq ? 40 : 90 + noise(rng));
      f.frame.depth[i] = in ? 0.9f : 1.2f;
      f.labels.labels[i] = in ? 1 : sq ? 2 : 0;
    }
  }
  return f;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("dualpick_seg_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(SegmentationTraining, AFewStepsLowerTheLoss) {
  std::vector<LabelledFrame> data;
  for (unsigned s = 0; s < 6; ++s) data.push_back(disk(s));
  Segmenter net = Segmenter::untrained(tinyConfig(), 3);
  SegmentationTrainOptions o;
  o.iterations = 40;
  o.batch = 4;
  o.crop = 24;
  o.threads = 1;
  o.log_every = 10;
  o.learning_rate = 1e-2;
  std::vector<double> losses;
  const SegmentationTrainResult r = trainSegmenter(net, data, {data[0]}, o, [&](int, double l) { losses.push_back(l); });
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(r.iterations_done, 40);
  ASSERT_EQ(r.log.size(), 4u);
  EXPECT_LT(r.log.back().loss, 0.7 * r.log.front().loss);
  ASSERT_EQ(r.log.back().iou.size(), 4u);
}

TEST(SegmentationTraining, EmptyOrInconsistentSetsGiveAReason) {
  Segmenter net = Segmenter::untrained(tinyConfig(), 3);
  EXPECT_FALSE(trainSegmenter(net, {}, {}, {}).ok);
  LabelledFrame bad = disk(1);
  bad.frame.depth.pop_back();
  const SegmentationTrainResult r = trainSegmenter(net, {disk(0), bad}, {}, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("frame 1"), std::string::npos);
}

TEST(SegmentationWeights, RoundTripGivesTheSameLabels) {
  const Segmenter a = Segmenter::untrained(tinyConfig(), 5);
  const std::string path = tempPath("roundtrip.pt");
  saveSegmenter(a, path, "test");
  const Segmenter b = Segmenter::load(path);
  std::filesystem::remove(path);
  EXPECT_EQ(b.config().stem_width, 8);
  const LabelledFrame f = disk(2);
  const SegmentationResult ra = a.segment(f.frame), rb = b.segment(f.frame);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_EQ(ra.labels.labels, rb.labels.labels);
}

void expectLoadError(const std::string& path, const std::string& fragment) {
  try {
    Segmenter::load(path);
    FAIL() << "no throw for " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SegmentationWeights, MissingCorruptOrWrongVersionFilesAreNamed) {
  expectLoadError(tempPath("missing.pt"), "cannot open");
  const std::string garbage = tempPath("garbage.pt");
  std::ofstream(garbage) << "not a weights file\n";
  expectLoadError(garbage, "no JSON header");
  const std::string version = tempPath("version.pt");
  std::ofstream(version) << R"({"format":"dualpick-segmentation","version":99})" << "\n";
  expectLoadError(version, "version 99");
  const std::string truncated = tempPath("truncated.pt");
  saveSegmenter(Segmenter::untrained(tinyConfig(), 5), truncated);
  std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) / 2);
  expectLoadError(truncated, "tensors");
  for (const auto& p : {garbage, version, truncated}) std::filesystem::remove(p);
}

TEST(Segmenter, BadFramesGiveAReasonAndInvalidDepthIsSegmented) {
  const Segmenter s = Segmenter::untrained(tinyConfig(), 5);
  LabelledFrame f = disk(3);
  f.frame.rgb.resize(10);
  const SegmentationResult bad = s.segment(f.frame);
  EXPECT_EQ(bad.status, SegmentationStatus::kBadFrame);
  EXPECT_NE(bad.reason.find("rgb"), std::string::npos);
  LabelledFrame g = disk(3);
  std::fill(g.frame.depth.begin(), g.frame.depth.end(), 0.0f);
  const SegmentationResult r = s.segment(g.frame);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.labels.labels.size(), static_cast<size_t>(kW * kH));
}

}  // namespace
}  // namespace dualpick::perception
