// Tests of PNG output (round trips, atomic replacement) and of the ffmpeg video recorder.
#include "dualpick/sim/image_io.h"
#include "dualpick/sim/video_recorder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

namespace dualpick::sim {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kSeed = 99;
constexpr float kMillimetre = 1e-3f;

class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dualpick_image_io_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::vector<unsigned char> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t bigEndian32(const std::vector<unsigned char>& b, size_t at) {
  return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) | (std::uint32_t(b[at + 2]) << 8) | b[at + 3];
}

// Checks the PNG signature and the IHDR chunk by hand, independently of the reader.
void expectHeader(const std::string& path, std::uint32_t width, std::uint32_t height, int bit_depth, int colour_type) {
  const std::vector<unsigned char> b = fileBytes(path);
  ASSERT_GT(b.size(), 33u);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, b.begin()));
  EXPECT_EQ(std::string(b.begin() + 12, b.begin() + 16), "IHDR");
  EXPECT_EQ(bigEndian32(b, 16), width);
  EXPECT_EQ(bigEndian32(b, 20), height);
  EXPECT_EQ(b[24], bit_depth);
  EXPECT_EQ(b[25], colour_type);
}

TEST_F(ImageIoTest, RgbRoundTrip) {
  constexpr int kW = 37, kH = 23;  // odd sizes catch row-stride mistakes
  std::mt19937_64 rng(kSeed);
  std::vector<std::uint8_t> rgb(kW * kH * 3);
  for (auto& x : rgb) x = static_cast<std::uint8_t>(rng() & 0xff);
  writePngRgb(path("a.png"), kW, kH, rgb);
  expectHeader(path("a.png"), kW, kH, 8, 2);
  int w = 0, h = 0;
  EXPECT_EQ(readPngRgb(path("a.png"), w, h), rgb);
  EXPECT_EQ(w, kW);
  EXPECT_EQ(h, kH);
  EXPECT_FALSE(fs::exists(path("a.png.tmp")));
}

TEST_F(ImageIoTest, Depth16RoundTripInMillimetres) {
  constexpr int kW = 5, kH = 3;
  std::vector<float> depth = {0.5f, 1.2344f, 1.2346f, 4.5f, 0.0f, -1.0f, 70.0f, 2.0f, 3.0f, 0.001f,
                              1.0f, 1.5f,    2.5f,    3.5f, 0.25f};
  writePngDepth16(path("d.png"), kW, kH, depth);
  expectHeader(path("d.png"), kW, kH, 16, 0);
  int w = 0, h = 0;
  const std::vector<float> back = readPngDepth16(path("d.png"), w, h);
  ASSERT_EQ(back.size(), depth.size());
  EXPECT_NEAR(back[1], 1.234f, 1e-6);
  EXPECT_NEAR(back[2], 1.235f, 1e-6);
  EXPECT_EQ(back[4], 0.0f);   // invalid stays invalid
  EXPECT_EQ(back[5], 0.0f);   // negative is invalid
  EXPECT_NEAR(back[6], 65.535f, 1e-6);  // saturates
  for (size_t i : {0u, 3u, 7u, 8u, 9u, 10u, 11u, 12u, 13u, 14u}) EXPECT_NEAR(back[i], depth[i], 0.5f * kMillimetre) << i;

  robot::RgbdFrame frame;
  frame.intrinsics.width = kW;
  frame.intrinsics.height = kH;
  frame.depth = depth;
  writePngDepth16(path("f.png"), frame);
  EXPECT_EQ(fileBytes(path("f.png")), fileBytes(path("d.png")));
}

TEST_F(ImageIoTest, FailedWriteThrowsNamingThePathAndKeepsTheOldFile) {
  const std::vector<std::uint8_t> rgb(4 * 4 * 3, 200);
  const std::string missing_dir = path("no/such/dir/x.png");
  try {
    writePngRgb(missing_dir, 4, 4, rgb);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing_dir), std::string::npos) << e.what();
  }
  // An existing file survives a write that fails (its temporary name is blocked by a folder;
  // permissions would not stop root).
  const std::string target = path("keep.png");
  writePngRgb(target, 4, 4, rgb);
  const std::vector<unsigned char> before = fileBytes(target);
  fs::create_directory(target + ".tmp");
  const std::vector<std::uint8_t> other(4 * 4 * 3, 10);
  EXPECT_THROW(writePngRgb(target, 4, 4, other), std::runtime_error);
  EXPECT_THROW(writePngDepth16(target, 4, 4, std::vector<float>(16, 1.0f)), std::runtime_error);
  EXPECT_EQ(fileBytes(target), before);
}

TEST_F(ImageIoTest, RejectsWrongSizesAndNonPngs) {
  EXPECT_THROW(writePngRgb(path("x.png"), 4, 4, std::vector<std::uint8_t>(10)), std::invalid_argument);
  EXPECT_THROW(writePngDepth16(path("x.png"), 0, 4, {}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path("x.png")));
  std::ofstream(path("text.png")) << "not a png";
  int w = 0, h = 0;
  try {
    readPngRgb(path("text.png"), w, h);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("text.png"), std::string::npos) << e.what();
  }
  writePngDepth16(path("depth.png"), 2, 2, {1, 1, 1, 1});
  EXPECT_THROW(readPngRgb(path("depth.png"), w, h), std::runtime_error);
}

TEST_F(ImageIoTest, ColourizedDepthIsBlackWhereInvalidAndOrderedByDepth) {
  const std::vector<float> depth = {0.0f, 0.5f, 2.5f, 4.5f, std::nanf("")};
  const std::vector<std::uint8_t> rgb = colourizeDepth(depth, 0.5, 4.5);
  ASSERT_EQ(rgb.size(), 15u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(rgb[c], 0);
    EXPECT_EQ(rgb[12 + c], 0);
  }
  EXPECT_GT(rgb[3 + 2], rgb[3 + 0]);  // near: blue over red
  EXPECT_GT(rgb[9 + 0], rgb[9 + 2]);  // far: red over blue
  EXPECT_THROW(colourizeDepth(depth, 2.0, 1.0), std::invalid_argument);

  robot::RgbdFrame frame;
  frame.intrinsics.width = 3;
  frame.intrinsics.height = 2;
  frame.depth = {1, 2, 3, 0, 0, 4};
  frame.rgb.assign(18, 77);
  writePngSideBySide(path("sbs.png"), frame);
  int w = 0, h = 0;
  const auto sbs = readPngRgb(path("sbs.png"), w, h);
  EXPECT_EQ(w, 6);
  EXPECT_EQ(h, 2);
  EXPECT_EQ(sbs[0], 77);
  const std::vector<std::uint8_t> one_metre = colourizeDepth({1.0f}, frame.intrinsics.min_depth, frame.intrinsics.max_depth);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(sbs[3 * 3 + c], one_metre[c]);  // row 0, first depth pixel
  EXPECT_EQ(sbs[3 * (6 + 3)], 0);  // row 1, first depth pixel is invalid: black
}

TEST_F(ImageIoTest, VideoOfTenFrames) {
  if (!VideoRecorder::ffmpegAvailable()) GTEST_SKIP() << "ffmpeg not installed";
  constexpr int kW = 64, kH = 48, kFrames = 10;
  const std::string video = path("clip.mp4");
  {
    VideoRecorder rec(video, kW, kH, 10.0);
    for (int f = 0; f < kFrames; ++f) {
      std::vector<std::uint8_t> rgb(kW * kH * 3);
      for (int i = 0; i < kW * kH; ++i) {
        rgb[3 * i] = static_cast<std::uint8_t>(25 * f);
        rgb[3 * i + 1] = static_cast<std::uint8_t>(i % kW * 4);
        rgb[3 * i + 2] = 128;
      }
      rec.addFrame(rgb);
    }
    EXPECT_THROW(rec.addFrame(std::vector<std::uint8_t>(5)), std::invalid_argument);
    EXPECT_FALSE(fs::exists(video));  // only a temporary until finish()
    rec.finish();
    EXPECT_EQ(rec.frames(), kFrames);
  }
  ASSERT_TRUE(fs::exists(video));
  const std::vector<unsigned char> b = fileBytes(video);
  ASSERT_GT(b.size(), 12u);
  EXPECT_EQ(std::string(b.begin() + 4, b.begin() + 8), "ftyp");
  // Only the video is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);

  if (VideoRecorder::ffmpegAvailable("ffprobe")) {
    const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                            "-of default=nokey=1:noprint_wrappers=1 '" + video + "'";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    int frames = -1;
    EXPECT_EQ(std::fscanf(p, "%d", &frames), 1);
    pclose(p);
    EXPECT_EQ(frames, kFrames);
  }
}

TEST_F(ImageIoTest, VideoRecorderRejectsBadInputs) {
  EXPECT_THROW(VideoRecorder(path("v.mp4"), 63, 48, 10.0), std::invalid_argument);
  EXPECT_THROW(VideoRecorder(path("v.mp4"), 64, 48, 0.0), std::invalid_argument);
  try {
    VideoRecorder rec(path("v.mp4"), 64, 48, 10.0, "/nonexistent/ffmpeg");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ffmpeg"), std::string::npos) << e.what();
  }
  if (!VideoRecorder::ffmpegAvailable()) return;
  // A recording abandoned without finish() leaves nothing behind, and an existing file is kept.
  std::ofstream(path("old.mp4")) << "old";
  { VideoRecorder rec(path("old.mp4"), 64, 48, 10.0); rec.addFrame(std::vector<std::uint8_t>(64 * 48 * 3, 1)); }
  EXPECT_EQ(fileBytes(path("old.mp4")), std::vector<unsigned char>({'o', 'l', 'd'}));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  VideoRecorder empty(path("e.mp4"), 64, 48, 10.0);
  EXPECT_THROW(empty.finish(), std::runtime_error);
  // An encoder that fails: its exit code is reported, by addFrame (pipe closed) or finish().
  if (access("/bin/false", X_OK) == 0) {
    VideoRecorder failing(path("f.mp4"), 64, 48, 10.0, "/bin/false");
    try {
      for (int i = 0; i < 50; ++i) failing.addFrame(std::vector<std::uint8_t>(64 * 48 * 3, 1));
      failing.finish();
      FAIL() << "no throw";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("exit"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path("f.mp4")));
  }
}

}  // namespace
}  // namespace dualpick::sim
