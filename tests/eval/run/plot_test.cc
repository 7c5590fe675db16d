// Tests of the report's rasteriser: text, bars and whiskers land where they should; PNG output.
#include "run/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace dualpick::eval {
namespace {

namespace fs = std::filesystem;
const Rgb kRed = {200, 0, 0};

int countColour(const Canvas& c, Rgb colour) {
  int n = 0;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) n += c.at(x, y) == colour;
  return n;
}

TEST(PlotTest, TextDrawsGlyphCellsAndClips) {
  Canvas c(40, 20);
  c.text(0, 0, "1", kRed, 1);  // "1": 1 + 2 + 1 + 1 + 3 cells
  EXPECT_EQ(countColour(c, kRed), 8);
  c.text(38, 18, "8", kRed, 2);  // mostly outside: clipped, no crash
  EXPECT_EQ(Canvas::textWidth("abc", 2), 24);
}

TEST(PlotTest, BarLengthsAreProportionalToValues) {
  BarChartOptions o;
  o.max_value = 100;
  o.bar_colour = kRed;
  const Canvas full = barChart({{"a", 100, 0, "100 %"}}, o);
  const Canvas half = barChart({{"a", 50, 0, "50 %"}}, o);
  const Canvas none = barChart({{"a", std::nan(""), 0, ""}}, o);
  const int f = countColour(full, kRed), h = countColour(half, kRed);
  EXPECT_GT(f, 0);
  EXPECT_NEAR(static_cast<double>(h) / f, 0.5, 0.02);
  EXPECT_EQ(countColour(none, kRed), 0);
}

TEST(PlotTest, WhiskersExtendTheAxisBeyondTheBar) {
  BarChartOptions o;
  o.bar_colour = kRed;
  const Canvas c = barChart({{"x", 1.0, 0.5, ""}}, o);  // axis up to 1.5 -> nice 2
  int right = 0;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x)
      if (c.at(x, y) == kRed) right = std::max(right, x);
  EXPECT_LT(right, c.width() / 2 + 60);  // 1 of 2 on the axis: about half way
  EXPECT_GT(countColour(c, {20, 20, 20}), 0);
}

TEST(PlotTest, WritesAPngAndNamesAnUnwritablePath) {
  const fs::path p = fs::temp_directory_path() / ("dualpick_plot_test_" + std::to_string(getpid()) + ".png");
  writePng(p.string(), barChart({{"a", 1, 0, "1"}}, {}));
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  fs::remove(p);
  try {
    writePng("/nonexistent_dir/x.png", Canvas(2, 2));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace dualpick::eval
