// readPly: our own reader of PLY triangle meshes (ascii, binary little and big endian).
// Assimp 5.2's PLY importer loops for ever, reads past its buffers or aborts on an internal
// assert on malformed files (tests/fuzz found all three), so PLY never reaches it.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dualpick/core/objects/mesh_import.h"
#include "raw_float.h"

namespace dualpick::objects {
namespace {

enum class PlyFormat { kAscii, kLittle, kBig };

struct PlyProperty {
  std::string name;
  int bytes = 0;             // the value's (or a list item's) size
  char kind = 'f';           // 'f' float, 'i' signed, 'u' unsigned
  bool list = false;
  int count_bytes = 0;       // list only: the size of the item count (unsigned)
  char count_kind = 'u';
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

bool typeOf(const std::string& t, int& bytes, char& kind) {
  static const std::map<std::string, std::pair<int, char>> kTypes = {
      {"char", {1, 'i'}},  {"int8", {1, 'i'}},   {"uchar", {1, 'u'}},  {"uint8", {1, 'u'}},    {"short", {2, 'i'}},
      {"int16", {2, 'i'}}, {"ushort", {2, 'u'}}, {"uint16", {2, 'u'}}, {"int", {4, 'i'}},      {"int32", {4, 'i'}},
      {"uint", {4, 'u'}},  {"uint32", {4, 'u'}}, {"float", {4, 'f'}},  {"float32", {4, 'f'}}, {"double", {8, 'f'}},
      {"float64", {8, 'f'}}};
  const auto it = kTypes.find(t);
  if (it == kTypes.end()) return false;
  bytes = it->second.first;
  kind = it->second.second;
  return true;
}

// Values one at a time from the data after the header, in the file's format.
class PlyData {
 public:
  PlyData(const std::string& text, std::size_t pos, PlyFormat format, const std::string& path)
      : text_(text), pos_(pos), format_(format), path_(path) {}

  double value(int bytes, char kind) {
    if (format_ == PlyFormat::kAscii) return word();
    if (text_.size() - pos_ < static_cast<std::size_t>(bytes)) fail("the data ends early");
    unsigned char b[8];
    std::memcpy(b, text_.data() + pos_, static_cast<std::size_t>(bytes));
    pos_ += static_cast<std::size_t>(bytes);
    if (format_ == PlyFormat::kBig) std::reverse(b, b + bytes);
    switch (kind) {
      case 'f':
        return floatFromBytes(b, bytes);
      case 'i': {
        std::int64_t v = 0;
        std::memcpy(&v, b, static_cast<std::size_t>(bytes));
        const int shift = 64 - 8 * bytes;  // sign-extend
        return static_cast<double>(static_cast<std::int64_t>(static_cast<std::uint64_t>(v) << shift) >> shift);
      }
      default: {
        std::uint64_t v = 0;
        std::memcpy(&v, b, static_cast<std::size_t>(bytes));
        return static_cast<double>(v);
      }
    }
  }
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error("mesh file " + path_ + ": " + what); }

 private:
  double word() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (start == pos_) fail("the data ends early");
    const std::string w = text_.substr(start, pos_ - start);
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0') fail("'" + w + "' in the data is not a number");
    return v;
  }
  const std::string& text_;
  std::size_t pos_;
  PlyFormat format_;
  const std::string& path_;
};

}  // namespace

TriangleMesh readPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("mesh file not readable: " + path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto fail = [&](const std::string& what) { throw std::runtime_error("mesh file " + path + ": " + what); };
  std::size_t pos = 0;
  const auto nextLine = [&](std::string& line) {
    if (pos >= text.size()) return false;
    const std::size_t nl = text.find('\n', pos);
    line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  std::string line;
  if (!nextLine(line) || line != "ply") fail("not a PLY file (no 'ply' line)");
  std::string format_name;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (!ended && nextLine(line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      words >> format_name;
    } else if (key == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      if (e.name.empty() || count.empty() || count.size() > 12 || count.find_first_not_of("0123456789") != std::string::npos)
        fail("PLY line '" + line + "' needs a name and a count");
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail("PLY property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.list = true;
        if (!typeOf(count_type, p.count_bytes, p.count_kind) || p.count_kind == 'f' || !typeOf(item_type, p.bytes, p.kind) ||
            p.name.empty())
          fail("PLY line '" + line + "' is not 'property list COUNT_TYPE ITEM_TYPE NAME'");
      } else {
        words >> p.name;
        if (!typeOf(type, p.bytes, p.kind) || p.name.empty()) fail("PLY line '" + line + "' is not 'property TYPE NAME'");
      }
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      ended = true;
    } else {
      fail("unknown PLY header line '" + line + "'");
    }
  }
  if (!ended) fail("PLY header without its end_header line");
  PlyFormat format;
  if (format_name == "ascii") format = PlyFormat::kAscii;
  else if (format_name == "binary_little_endian") format = PlyFormat::kLittle;
  else if (format_name == "binary_big_endian") format = PlyFormat::kBig;
  else fail("PLY format '" + format_name + "' is not ascii, binary_little_endian or binary_big_endian");
  // Every element takes at least a byte (binary) or a digit and a space (ascii): counts beyond
  // what the data could hold are refused before anything is allocated for them.
  std::uint64_t least = 0;
  for (const auto& e : elements) least += e.count;
  if ((format == PlyFormat::kAscii ? 2 : 1) * least > text.size() - pos)
    fail("PLY header declares " + std::to_string(least) + " elements, the " + std::to_string(text.size() - pos) +
         " data bytes cannot hold them");

  TriangleMesh mesh;
  PlyData data(text, pos, format, path);
  bool have_vertices = false;
  for (const auto& e : elements) {
    int xyz[3] = {-1, -1, -1}, indices = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      for (int c = 0; c < 3; ++c)
        if (!p.list && p.name == std::string(1, static_cast<char>('x' + c))) xyz[c] = static_cast<int>(k);
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = static_cast<int>(k);
    }
    const bool vertices = e.name == "vertex", faces = e.name == "face";
    if (vertices) {
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) fail("PLY vertex element without x, y and z");
      have_vertices = true;
      mesh.vertices.reserve(e.count);
    }
    if (faces && indices < 0) fail("PLY face element without vertex_indices");
    for (std::uint64_t n = 0; n < e.count; ++n) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      std::vector<long long> face;
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (!p.list) {
          const double x = data.value(p.bytes, p.kind);
          for (int c = 0; c < 3; ++c)
            if (vertices && xyz[c] == static_cast<int>(k)) v[c] = x;
          continue;
        }
        const double items = data.value(p.count_bytes, p.count_kind);
        if (!(items >= 0 && items <= 1024) || items != std::floor(items))
          fail("a list of " + std::to_string(items) + " items in element '" + e.name + "'");
        for (int i = 0; i < static_cast<int>(items); ++i) {
          const double x = data.value(p.bytes, p.kind);
          if (faces && static_cast<int>(k) == indices) {
            if (!(x >= 0 && x < static_cast<double>(mesh.vertices.size())) || x != std::floor(x))
              fail("face " + std::to_string(n) + " names vertex " + std::to_string(x) + " of " +
                   std::to_string(mesh.vertices.size()));
            face.push_back(static_cast<long long>(x));
          }
        }
      }
      if (vertices) mesh.vertices.push_back(v);
      // Polygons as fans; points and lines are no surface.
      for (std::size_t i = 2; i < face.size(); ++i)
        mesh.triangles.emplace_back(static_cast<int>(face[0]), static_cast<int>(face[i - 1]), static_cast<int>(face[i]));
    }
  }
  if (!have_vertices) fail("PLY header has no vertex element with x, y and z");
  return mesh;
}

}  // namespace dualpick::objects
