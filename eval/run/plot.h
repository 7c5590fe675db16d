// A small rasteriser for the report's plots: an RGB canvas, a built-in 3x5 bitmap font, a
// horizontal bar chart with optional whiskers, and PNG output (libpng). Values, not thread-shared.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dualpick::eval {

using Rgb = std::array<std::uint8_t, 3>;

class Canvas {
 public:
  Canvas(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }
  Rgb at(int x, int y) const;
  // Pixels outside the canvas are clipped.
  void fill(int x0, int y0, int x1, int y1, Rgb colour);  // [x0, x1) x [y0, y1)
  void hline(int x0, int x1, int y, Rgb colour) { fill(x0, y, x1 + 1, y + 1, colour); }
  void vline(int x, int y0, int y1, Rgb colour) { fill(x, y0, x + 1, y1 + 1, colour); }
  // Text from the top-left corner; lower case is drawn as upper case, unknown characters as '?'.
  // Each glyph is 3x5 cells of `scale` pixels, advancing 4 cells.
  void text(int x, int y, const std::string& s, Rgb colour, int scale = 2);
  static int textWidth(const std::string& s, int scale = 2) { return static_cast<int>(s.size()) * 4 * scale; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

struct Bar {
  std::string label;
  double value = 0.0;     // NaN: no bar, "n/a"
  double whisker = 0.0;   // drawn as value +- whisker when > 0
  std::string value_text; // printed after the bar
};

struct BarChartOptions {
  std::string title;
  std::string axis_label;
  double max_value = 0.0;  // 0: from the data (with whiskers), rounded up to a nice number
  int width = 900;
  int row_height = 28;
  Rgb bar_colour = {66, 120, 190};
};

// One horizontal bar per row, labels on the left, ticks along the bottom.
Canvas barChart(const std::vector<Bar>& bars, const BarChartOptions& options);

// Writes an 8-bit RGB PNG atomically (temp file + rename); throws naming the path on failure.
void writePng(const std::string& path, const Canvas& canvas);

}  // namespace dualpick::eval
