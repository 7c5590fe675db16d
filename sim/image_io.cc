#include "dualpick/sim/image_io.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace dualpick::sim {
namespace {

struct PngError {
  char message[256];
};

void pngErrorFn(png_structp png, png_const_charp msg) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  if (err) std::snprintf(err->message, sizeof(err->message), "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
void pngWarningFn(png_structp, png_const_charp) {}

// C-style: nothing with a destructor lives in this frame, so libpng's longjmp is safe.
bool pngWrite(FILE* fp, int width, int height, int bit_depth, int colour_type, png_bytep* rows, PngError* err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, pngErrorFn, pngWarningFn);
  if (!png) {
    std::snprintf(err->message, sizeof(err->message), "png_create_write_struct failed");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(err->message, sizeof(err->message), "png_create_info_struct failed");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth, colour_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

struct PngPixels {
  int width = 0;
  int height = 0;
  int bit_depth = 0;
  int colour_type = 0;
  int channels = 0;
  unsigned char* data = nullptr;  // malloc'd, rows packed as in the file (16 bit: big-endian)
};

bool pngRead(FILE* fp, PngPixels* out, PngError* err) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, err, pngErrorFn, pngWarningFn);
  if (!png) {
    std::snprintf(err->message, sizeof(err->message), "png_create_read_struct failed");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(err->message, sizeof(err->message), "png_create_info_struct failed");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::free(out->data);
    out->data = nullptr;
    return false;
  }
  png_init_io(png, fp);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  out->width = static_cast<int>(png_get_image_width(png, info));
  out->height = static_cast<int>(png_get_image_height(png, info));
  out->bit_depth = png_get_bit_depth(png, info);
  out->colour_type = png_get_color_type(png, info);
  out->channels = png_get_channels(png, info);
  const size_t row_bytes = png_get_rowbytes(png, info);
  png_bytepp rows = png_get_rows(png, info);
  out->data = static_cast<unsigned char*>(std::malloc(row_bytes * static_cast<size_t>(out->height)));
  if (!out->data) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::snprintf(err->message, sizeof(err->message), "out of memory");
    return false;
  }
  for (int r = 0; r < out->height; ++r) std::memcpy(out->data + row_bytes * static_cast<size_t>(r), rows[r], row_bytes);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

void checkSize(const char* what, const std::string& path, int width, int height, size_t got, size_t per_pixel) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument(std::string(what) + " '" + path + "': size " + std::to_string(width) + "x" +
                                std::to_string(height) + " must be positive");
  const size_t want = static_cast<size_t>(width) * static_cast<size_t>(height) * per_pixel;
  if (got != want)
    throw std::invalid_argument(std::string(what) + " '" + path + "': buffer has " + std::to_string(got) +
                                " values, " + std::to_string(width) + "x" + std::to_string(height) + " needs " +
                                std::to_string(want));
}

// Writes `bytes` (packed rows) as a PNG to path + ".tmp", then renames it onto path.
void writeAtomically(const std::string& path, int width, int height, int bit_depth, int colour_type,
                     std::vector<unsigned char>& bytes) {
  const std::string tmp = path + ".tmp";
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp)
    throw std::runtime_error("cannot write PNG '" + path + "': cannot open '" + tmp + "': " + std::strerror(errno));
  const size_t row_bytes = bytes.size() / static_cast<size_t>(height);
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int r = 0; r < height; ++r) rows[static_cast<size_t>(r)] = bytes.data() + row_bytes * static_cast<size_t>(r);
  PngError err{};
  const bool ok = pngWrite(fp, width, height, bit_depth, colour_type, rows.data(), &err);
  const bool flushed = std::fflush(fp) == 0;
  const bool closed = std::fclose(fp) == 0;
  if (!ok || !flushed || !closed) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write PNG '" + path + "': " + (ok ? std::string("write failed") : err.message));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write PNG '" + path + "': rename from '" + tmp + "' failed: " + why);
  }
}

PngPixels readAll(const std::string& path) {
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) throw std::runtime_error("cannot read PNG '" + path + "': " + std::strerror(errno));
  unsigned char sig[8] = {};
  const bool is_png = std::fread(sig, 1, 8, fp) == 8 && png_sig_cmp(sig, 0, 8) == 0;
  if (!is_png) {
    std::fclose(fp);
    throw std::runtime_error("cannot read PNG '" + path + "': not a PNG file");
  }
  std::rewind(fp);
  PngPixels px;
  PngError err{};
  const bool ok = pngRead(fp, &px, &err);
  std::fclose(fp);
  if (!ok) throw std::runtime_error("cannot read PNG '" + path + "': " + err.message);
  return px;
}

// A piecewise-linear approximation of a turbo-like map (dark blue, cyan, green, yellow, red).
void turbo(double t, std::uint8_t* rgb) {
  static const double kStops[][3] = {{48, 18, 59},   {50, 130, 246}, {27, 208, 213}, {97, 252, 108},
                                     {210, 233, 53}, {254, 155, 45}, {218, 57, 7},   {122, 4, 3}};
  constexpr int kLast = static_cast<int>(sizeof(kStops) / sizeof(kStops[0])) - 1;
  t = std::clamp(t, 0.0, 1.0) * kLast;
  const int i = std::min(static_cast<int>(t), kLast - 1);
  const double f = t - i;
  for (int c = 0; c < 3; ++c) rgb[c] = static_cast<std::uint8_t>(std::lround(kStops[i][c] * (1 - f) + kStops[i + 1][c] * f));
}

}  // namespace

void writePngRgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  checkSize("writePngRgb", path, width, height, rgb.size(), 3);
  std::vector<unsigned char> bytes(rgb.begin(), rgb.end());
  writeAtomically(path, width, height, 8, PNG_COLOR_TYPE_RGB, bytes);
}

void writePngDepth16(const std::string& path, int width, int height, const std::vector<float>& depth_m) {
  checkSize("writePngDepth16", path, width, height, depth_m.size(), 1);
  std::vector<unsigned char> bytes(depth_m.size() * 2);
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const double mm = std::isfinite(depth_m[i]) && depth_m[i] > 0 ? std::round(depth_m[i] * 1000.0) : 0.0;
    const auto v = static_cast<std::uint16_t>(std::min(mm, 65535.0));
    bytes[2 * i] = static_cast<unsigned char>(v >> 8);  // PNG stores 16-bit samples big-endian
    bytes[2 * i + 1] = static_cast<unsigned char>(v & 0xff);
  }
  writeAtomically(path, width, height, 16, PNG_COLOR_TYPE_GRAY, bytes);
}

void writePngDepth16(const std::string& path, const robot::RgbdFrame& frame) {
  writePngDepth16(path, frame.intrinsics.width, frame.intrinsics.height, frame.depth);
}

std::vector<std::uint8_t> colourizeDepth(const std::vector<float>& depth_m, double min_m, double max_m) {
  if (!(max_m > min_m))
    throw std::invalid_argument("colourizeDepth: max_m (" + std::to_string(max_m) + ") must exceed min_m (" +
                                std::to_string(min_m) + ")");
  std::vector<std::uint8_t> rgb(depth_m.size() * 3, 0);
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const float z = depth_m[i];
    if (!std::isfinite(z) || z <= 0) continue;
    turbo((z - min_m) / (max_m - min_m), &rgb[3 * i]);
  }
  return rgb;
}

void writePngSideBySide(const std::string& path, const robot::RgbdFrame& frame) {
  const int w = frame.intrinsics.width;
  const int h = frame.intrinsics.height;
  checkSize("writePngSideBySide", path, w, h, frame.depth.size(), 1);
  if (!frame.rgb.empty()) checkSize("writePngSideBySide", path, w, h, frame.rgb.size(), 3);
  const std::vector<std::uint8_t> depth_rgb =
      colourizeDepth(frame.depth, frame.intrinsics.min_depth, frame.intrinsics.max_depth);
  std::vector<std::uint8_t> out(static_cast<size_t>(2 * w) * static_cast<size_t>(h) * 3, 128);
  const size_t row = static_cast<size_t>(w) * 3;
  for (int r = 0; r < h; ++r) {
    unsigned char* dst = out.data() + 2 * row * static_cast<size_t>(r);
    if (!frame.rgb.empty()) std::memcpy(dst, frame.rgb.data() + row * static_cast<size_t>(r), row);
    std::memcpy(dst + row, depth_rgb.data() + row * static_cast<size_t>(r), row);
  }
  writePngRgb(path, 2 * w, h, out);
}

std::vector<std::uint8_t> readPngRgb(const std::string& path, int& width, int& height) {
  PngPixels px = readAll(path);
  std::unique_ptr<unsigned char, decltype(&std::free)> hold(px.data, &std::free);
  if (px.bit_depth != 8 || !(px.colour_type == PNG_COLOR_TYPE_RGB || px.colour_type == PNG_COLOR_TYPE_RGBA ||
                             px.colour_type == PNG_COLOR_TYPE_GRAY))
    throw std::runtime_error("cannot read PNG '" + path + "' as RGB: need 8-bit RGB, RGBA or grey (bit depth " +
                             std::to_string(px.bit_depth) + ", colour type " + std::to_string(px.colour_type) + ")");
  width = px.width;
  height = px.height;
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<std::uint8_t> rgb(n * 3);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      rgb[3 * i + static_cast<size_t>(c)] = px.channels == 1 ? px.data[i] : px.data[i * static_cast<size_t>(px.channels) + static_cast<size_t>(c)];
  return rgb;
}

std::vector<float> readPngDepth16(const std::string& path, int& width, int& height) {
  PngPixels px = readAll(path);
  std::unique_ptr<unsigned char, decltype(&std::free)> hold(px.data, &std::free);
  if (px.bit_depth != 16 || px.colour_type != PNG_COLOR_TYPE_GRAY)
    throw std::runtime_error("cannot read PNG '" + path + "' as depth: need 16-bit grey (bit depth " +
                             std::to_string(px.bit_depth) + ", colour type " + std::to_string(px.colour_type) + ")");
  width = px.width;
  height = px.height;
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<float> depth(n);
  for (size_t i = 0; i < n; ++i)
    depth[i] = static_cast<float>(((px.data[2 * i] << 8) | px.data[2 * i + 1]) * 1e-3);
  return depth;
}

}  // namespace dualpick::sim
