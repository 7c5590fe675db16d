#include "run/plot.h"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace dualpick::eval {

namespace {

// 3x5 glyphs: five rows, top first, each an octal digit whose bits 4, 2, 1 are the left, middle
// and right cells.
const std::map<char, const char*>& font() {
  static const std::map<char, const char*> f = {
      {'0', "75557"}, {'1', "26227"}, {'2', "71747"}, {'3', "71317"}, {'4', "55711"}, {'5', "74717"},
      {'6', "74757"}, {'7', "71122"}, {'8', "75757"}, {'9', "75717"}, {'A', "25755"}, {'B', "65656"},
      {'C', "34443"}, {'D', "65556"}, {'E', "74647"}, {'F', "74644"}, {'G', "34553"}, {'H', "55755"},
      {'I', "72227"}, {'J', "11152"}, {'K', "55655"}, {'L', "44447"}, {'M', "57755"}, {'N', "65555"},
      {'O', "25552"}, {'P', "65644"}, {'Q', "25563"}, {'R', "65655"}, {'S', "34216"}, {'T', "72222"},
      {'U', "55557"}, {'V', "55552"}, {'W', "55775"}, {'X', "55255"}, {'Y', "55222"}, {'Z', "71247"},
      {'_', "00007"}, {'-', "00700"}, {'+', "02720"}, {'.', "00002"}, {'%', "51245"}, {' ', "00000"},
      {'(', "12221"}, {')', "42224"}, {'/', "11244"}, {':', "02020"}, {'=', "07070"}, {'?', "71302"},
      {',', "00024"}, {'#', "57575"}, {'<', "12421"}, {'>', "42124"}, {'*', "05250"}, {'\'', "22000"}};
  return f;
}

// 1, 2 or 5 times a power of ten, at least v.
double niceCeil(double v) {
  if (!(v > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v * (1 - 1e-12)) return m * p;
  return 10 * p;
}

std::string tickText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

const Rgb kInk = {30, 30, 30}, kGrid = {220, 220, 220}, kWhisker = {20, 20, 20};

}  // namespace

Canvas::Canvas(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("Canvas: size must be positive");
  rgb_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) std::copy(background.begin(), background.end(), rgb_.begin() + i);
}

Rgb Canvas::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) throw std::out_of_range("Canvas::at outside the canvas");
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Canvas::fill(int x0, int y0, int x1, int y1, Rgb c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, width_), y1 = std::min(y1, height_);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
      rgb_[i] = c[0], rgb_[i + 1] = c[1], rgb_[i + 2] = c[2];
    }
}

void Canvas::text(int x, int y, const std::string& s, Rgb colour, int scale) {
  for (std::size_t k = 0; k < s.size(); ++k) {
    const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(s[k])));
    const auto it = font().find(ch);
    const char* rows = it == font().end() ? font().at('?') : it->second;
    const int gx = x + static_cast<int>(k) * 4 * scale;
    for (int row = 0; row < 5; ++row) {
      const int bits = rows[row] - '0';
      for (int col = 0; col < 3; ++col)
        if (bits & (4 >> col)) fill(gx + col * scale, y + row * scale, gx + (col + 1) * scale, y + (row + 1) * scale, colour);
    }
  }
}

Canvas barChart(const std::vector<Bar>& bars, const BarChartOptions& o) {
  constexpr int kScale = 2, kGlyphH = 5 * kScale, kTop = 40, kTicks = 5;
  int label_w = 80, value_w = 40;
  double max_v = 0;
  for (const auto& b : bars) {
    label_w = std::max(label_w, Canvas::textWidth(b.label) + 24);
    value_w = std::max(value_w, Canvas::textWidth(b.value_text.empty() ? "n/a" : b.value_text) + 16);
    if (std::isfinite(b.value)) max_v = std::max(max_v, b.value + std::max(0.0, b.whisker));
  }
  max_v = o.max_value > 0 ? o.max_value : niceCeil(max_v);
  const int rows = std::max<int>(1, static_cast<int>(bars.size()));
  const int x0 = label_w, x1 = std::max(x0 + 100, o.width - value_w), axis_y = kTop + rows * o.row_height;
  Canvas c(x1 + value_w, axis_y + 56);
  const auto xOf = [&](double v) { return x0 + static_cast<int>(std::lround(std::clamp(v / max_v, 0.0, 1.0) * (x1 - x0))); };

  c.text(10, 12, o.title, kInk);
  for (int t = 0; t <= kTicks; ++t) {
    const double v = max_v * t / kTicks;
    const int x = xOf(v);
    c.vline(x, kTop, axis_y, kGrid);
    c.vline(x, axis_y, axis_y + 4, kInk);
    const std::string s = tickText(v);
    c.text(x - Canvas::textWidth(s) / 2, axis_y + 8, s, kInk);
  }
  c.text(x0 + (x1 - x0 - Canvas::textWidth(o.axis_label)) / 2, axis_y + 32, o.axis_label, kInk);

  const int bar_h = o.row_height * 6 / 10;
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const Bar& b = bars[i];
    const int top = kTop + static_cast<int>(i) * o.row_height, mid = top + o.row_height / 2;
    c.text(x0 - 8 - Canvas::textWidth(b.label), mid - kGlyphH / 2, b.label, kInk);
    int end = x0;
    if (std::isfinite(b.value)) {
      end = xOf(b.value);
      c.fill(x0, mid - bar_h / 2, end, mid - bar_h / 2 + bar_h, o.bar_colour);
      if (b.whisker > 0) {
        const int lo = xOf(b.value - b.whisker), hi = xOf(b.value + b.whisker);
        c.fill(lo, mid - 1, hi + 1, mid + 1, kWhisker);
        c.fill(lo, mid - bar_h / 3, lo + 2, mid + bar_h / 3, kWhisker);
        c.fill(hi - 1, mid - bar_h / 3, hi + 1, mid + bar_h / 3, kWhisker);
        end = std::max(end, hi);
      }
    }
    c.text(end + 8, mid - kGlyphH / 2, b.value_text.empty() ? "n/a" : b.value_text, kInk);
  }
  c.vline(x0, kTop - 4, axis_y, kInk);
  c.hline(x0, x1, axis_y, kInk);
  return c;
}

namespace {

// The libpng calls alone, so that no local is live across its longjmp.
bool writePngRows(png_structp png, png_infop info, FILE* f, const Canvas& canvas) {
  if (setjmp(png_jmpbuf(png))) return false;  // libpng reports errors by longjmp
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(canvas.width()), static_cast<png_uint_32>(canvas.height()), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < canvas.height(); ++y)
    png_write_row(png, canvas.rgb().data() + static_cast<std::size_t>(y) * canvas.width() * 3);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

void writePng(const std::string& path, const Canvas& canvas) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = png && info && writePngRows(png, info, f, canvas);
  png_destroy_write_struct(&png, &info);
  ok = (std::fclose(f) == 0) && ok;
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write '" + path + "'");
  }
}

}  // namespace dualpick::eval
