// readPcd: our own strict reader of PCD v0.5-0.7 (ascii, binary, binary_compressed). PCL
// 1.13's PCDReader reads past its buffers on malformed headers and data (tests/fuzz found
// several), so the header is parsed and every size checked here before any data is touched.
#include <pcl/io/lzf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dualpick/core/objects/training_clouds.h"
#include "raw_float.h"

namespace dualpick::objects {

namespace {

// A cloud this big is no object's (and its buffers would not fit in memory).
constexpr std::uint64_t kMaxPoints = 50'000'000;

struct PcdField {
  std::string name;
  std::uint32_t size = 4, count = 1;
  char type = 'F';
  std::uint64_t offset = 0;  // within a point's record (binary)
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_points = false, have_width = false;
  std::string data;
  std::uint64_t record = 0;  // bytes per point
};

class PcdError {
 public:
  explicit PcdError(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void operator()(const std::string& what) const { throw std::runtime_error("readPcd: " + path_ + ": " + what); }

 private:
  std::string path_;
};

std::uint64_t count(std::istringstream& words, const std::string& key, const PcdError& fail) {
  std::string w;
  if (!(words >> w) || w.find_first_not_of("0123456789") != std::string::npos || w.size() > 12)
    fail(key + " needs a non-negative integer, got '" + w + "'");
  return std::stoull(w);
}

// The header's lines up to and including DATA; `pos` is left at the first data byte.
PcdHeader parseHeader(const std::string& text, std::size_t& pos, const PcdError& fail) {
  PcdHeader h;
  std::vector<std::uint32_t> sizes, counts;
  std::vector<char> types;
  bool have_fields = false;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      h.fields.clear();
      for (std::string w; words >> w;) h.fields.push_back({w});
      have_fields = true;
    } else if (key == "SIZE") {
      for (std::string w; words >> w;) {
        if (w != "1" && w != "2" && w != "4" && w != "8") fail("SIZE '" + w + "' is not 1, 2, 4 or 8");
        sizes.push_back(static_cast<std::uint32_t>(std::stoul(w)));
      }
    } else if (key == "TYPE") {
      for (std::string w; words >> w;) {
        if (w != "F" && w != "I" && w != "U") fail("TYPE '" + w + "' is not F, I or U");
        types.push_back(w[0]);
      }
    } else if (key == "COUNT") {
      std::string w;
      while (words >> w) {
        std::istringstream one(w);
        const std::uint64_t c = count(one, "COUNT", fail);
        if (c < 1 || c > 1024) fail("COUNT " + w + " is not in [1, 1024]");
        counts.push_back(static_cast<std::uint32_t>(c));
      }
    } else if (key == "WIDTH") {
      h.width = count(words, "WIDTH", fail);
      h.have_width = true;
    } else if (key == "HEIGHT") {
      h.height = count(words, "HEIGHT", fail);
    } else if (key == "POINTS") {
      h.points = count(words, "POINTS", fail);
      h.have_points = true;
    } else if (key == "DATA") {
      if (!(words >> h.data) || (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed"))
        fail("DATA '" + h.data + "' is not ascii, binary or binary_compressed");
      break;
    } else {
      fail("unknown header line '" + key + "'");
    }
  }
  if (!have_fields || !h.have_points || h.data.empty())
    fail("not a PCD file (needs FIELDS, POINTS and DATA header lines)");
  const std::size_t n = h.fields.size();
  if (n == 0) fail("FIELDS names no field");
  if (counts.empty()) counts.assign(n, 1);
  if (sizes.size() != n || types.size() != n || counts.size() != n)
    fail("FIELDS names " + std::to_string(n) + " fields, SIZE " + std::to_string(sizes.size()) + ", TYPE " +
         std::to_string(types.size()) + ", COUNT " + std::to_string(counts.size()));
  for (std::size_t k = 0; k < n; ++k) {
    PcdField& f = h.fields[k];
    f.size = sizes[k];
    f.type = types[k];
    f.count = counts[k];
    if (f.type == 'F' && f.size != 4 && f.size != 8) fail("field '" + f.name + "' is F of " + std::to_string(f.size) + " bytes");
    f.offset = h.record;
    h.record += static_cast<std::uint64_t>(f.size) * f.count;
  }
  if (h.points > kMaxPoints) fail("POINTS " + std::to_string(h.points) + " is more than " + std::to_string(kMaxPoints));
  if (h.have_width && h.width * h.height != h.points && !(h.height == 0 && h.points == 0))
    fail("WIDTH x HEIGHT (" + std::to_string(h.width) + " x " + std::to_string(h.height) + ") is not POINTS " +
         std::to_string(h.points));
  return h;
}

const PcdField& coordinate(const PcdHeader& h, const char* name, const PcdError& fail) {
  for (const auto& f : h.fields)
    if (f.name == name) {
      if (f.type != 'F' || f.count != 1) fail(std::string("field '") + name + "' must be one F (float) value");
      return f;
    }
  fail(std::string("no '") + name + "' field");
}

}  // namespace

std::vector<Eigen::Vector3d> readPcd(const std::string& path) {
  const PcdError fail(path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error("readPcd: no such file: " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("readPcd: cannot open " + path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  const PcdHeader h = parseHeader(text, pos, fail);
  const PcdField* xyz[3] = {&coordinate(h, "x", fail), &coordinate(h, "y", fail), &coordinate(h, "z", fail)};
  std::vector<Eigen::Vector3d> points;
  const auto keep = [&](double x, double y, double z) {
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) points.emplace_back(x, y, z);
  };
  if (h.data == "ascii") {
    // Values in the order of the fields, COUNT of each, one point per line.
    std::vector<std::uint64_t> column(3);
    std::uint64_t values = 0;
    for (const auto& f : h.fields) {
      for (int c = 0; c < 3; ++c)
        if (&f == xyz[c]) column[c] = values;
      values += f.count;
    }
    std::istringstream data(text.substr(pos));
    std::string line;
    std::uint64_t read = 0;
    std::vector<double> v(values);
    while (read < h.points && std::getline(data, line)) {
      std::istringstream words(line);
      std::string w;
      std::uint64_t k = 0;
      for (; k < values && words >> w; ++k) {
        // "nan" is PCL's own way of writing an invalid point.
        char* end = nullptr;
        v[k] = std::strtod(w.c_str(), &end);
        if (end == w.c_str() || *end != '\0') fail("point " + std::to_string(read) + ": '" + w + "' is not a number");
      }
      if (k == 0) continue;  // a blank line
      if (k < values) fail("point " + std::to_string(read) + " has " + std::to_string(k) + " values, the fields need " + std::to_string(values));
      keep(v[column[0]], v[column[1]], v[column[2]]);
      ++read;
    }
    if (read < h.points) fail("holds " + std::to_string(read) + " points, POINTS says " + std::to_string(h.points));
    return points;
  }
  const std::uint64_t bytes = h.points * h.record;
  std::string planar;  // binary_compressed: field after field, each for every point
  const char* data = nullptr;
  if (h.data == "binary") {
    if (text.size() - pos < bytes)
      fail("has " + std::to_string(text.size() - pos) + " data bytes, " + std::to_string(h.points) + " points of " +
           std::to_string(h.record) + " need " + std::to_string(bytes));
    data = text.data() + pos;
  } else {
    if (text.size() - pos < 8) fail("binary_compressed data has no sizes");
    std::uint32_t packed, unpacked;
    std::memcpy(&packed, text.data() + pos, 4);
    std::memcpy(&unpacked, text.data() + pos + 4, 4);
    if (unpacked != bytes) fail("binary_compressed data unpacks to " + std::to_string(unpacked) + " bytes, the points need " + std::to_string(bytes));
    if (text.size() - pos - 8 < packed) fail("binary_compressed data is shorter than its " + std::to_string(packed) + " bytes");
    planar.resize(bytes);
    if (bytes > 0 && pcl::lzfDecompress(text.data() + pos + 8, packed, planar.data(), unpacked) != unpacked)
      fail("binary_compressed data does not unpack");
  }
  points.reserve(h.points);
  for (std::uint64_t i = 0; i < h.points; ++i) {
    double c[3];
    for (int k = 0; k < 3; ++k) {
      const PcdField& f = *xyz[k];
      // Interleaved records, or planar blocks of size x points per field.
      const std::uint64_t at = data ? i * h.record + f.offset : f.offset * h.points + i * f.size;
      c[k] = floatFromBytes((data ? data : planar.data()) + at, static_cast<int>(f.size));
    }
    keep(c[0], c[1], c[2]);
  }
  return points;
}

}  // namespace dualpick::objects
