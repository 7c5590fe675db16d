#include "dualpick/core/objects/mesh_import.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace dualpick::objects {
namespace {

Eigen::Vector3d axisVector(const std::string& name, const char* option) {
  static const std::pair<const char*, Eigen::Vector3d> kAxes[] = {
      {"x", Eigen::Vector3d::UnitX()},  {"y", Eigen::Vector3d::UnitY()},  {"z", Eigen::Vector3d::UnitZ()},
      {"-x", -Eigen::Vector3d::UnitX()}, {"-y", -Eigen::Vector3d::UnitY()}, {"-z", -Eigen::Vector3d::UnitZ()},
      {"+x", Eigen::Vector3d::UnitX()}, {"+y", Eigen::Vector3d::UnitY()}, {"+z", Eigen::Vector3d::UnitZ()}};
  for (const auto& [key, v] : kAxes) {
    if (name == key) return v;
  }
  throw std::invalid_argument(std::string("mesh import option ") + option + ": unknown axis '" + name +
                              "' (expected x, y, z, -x, -y or -z)");
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return out;
}


// Assimp 5.2's PLY importer loops forever or reads past its buffers on malformed headers
// (tests/fuzz found it), so a PLY file's header is checked here first: "ply", a format, elements
// with their properties, end_header, and no more elements than the data could hold.
void checkPlyHeader(const std::string& path) {
  const auto fail = [&](const std::string& what) { throw std::runtime_error("mesh file " + path + ": " + what); };
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r")) fail("not a PLY file (no 'ply' line)");
  static const std::map<std::string, int> kTypeBytes = {
      {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2}, {"int16", 2}, {"uint16", 2},
      {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4}, {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  std::string format;
  unsigned long long elements = 0, min_bytes = 0, element_count = 0, element_bytes = 0;
  bool vertex = false, ended = false, in_vertex = false, have_element = false;
  int xyz = 0;
  const auto closeElement = [&] {
    min_bytes += element_count * std::max<unsigned long long>(element_bytes, 1);
    element_bytes = 0;
  };
  for (int n = 0; n < 10000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      std::string version;
      words >> format >> version;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail("PLY format '" + format + "' is not ascii, binary_little_endian or binary_big_endian");
    } else if (key == "element") {
      closeElement();
      std::string name, count;
      words >> name >> count;
      if (name.empty() || count.empty() || count.size() > 12 || count.find_first_not_of("0123456789") != std::string::npos)
        fail("PLY line '" + line + "' needs a name and a count");
      element_count = std::stoull(count);
      elements += element_count;
      have_element = true;
      in_vertex = name == "vertex";
      vertex = vertex || in_vertex;
    } else if (key == "property") {
      if (!have_element) fail("PLY property before any element");
      std::string type, name;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> name;
        if (!kTypeBytes.count(count_type) || !kTypeBytes.count(item_type) || name.empty())
          fail("PLY line '" + line + "' is not 'property list COUNT_TYPE ITEM_TYPE NAME'");
        element_bytes += static_cast<unsigned long long>(kTypeBytes.at(count_type));
      } else {
        words >> name;
        if (!kTypeBytes.count(type) || name.empty()) fail("PLY line '" + line + "' is not 'property TYPE NAME'");
        element_bytes += static_cast<unsigned long long>(kTypeBytes.at(type));
        if (in_vertex && (name == "x" || name == "y" || name == "z")) ++xyz;
      }
    } else if (key == "end_header") {
      closeElement();
      ended = true;
      break;
    } else {
      fail("unknown PLY header line '" + line + "'");
    }
  }
  if (format.empty() || !ended) fail("PLY header without its format or end_header line");
  if (!vertex || xyz != 3) fail("PLY header has no vertex element with x, y and z");
  const auto data_start = static_cast<unsigned long long>(in.tellg());
  in.seekg(0, std::ios::end);
  const auto data_bytes = static_cast<unsigned long long>(in.tellg()) - data_start;
  // ASCII: at least a digit and a separator per element; binary: every fixed-size part.
  const unsigned long long needed = format == "ascii" ? 2 * elements : min_bytes;
  if (data_bytes < needed)
    fail("PLY header declares " + std::to_string(elements) + " elements, " + std::to_string(data_bytes) +
         " data bytes cannot hold them");
}

bool isPly(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  char head[3] = {};
  std::ifstream(path, std::ios::binary).read(head, 3);
  return ext == ".ply" || std::string(head, 3) == "ply";
}

}  // namespace

Eigen::Matrix3d canonicalRotation(const std::string& up_axis, const std::string& forward_axis) {
  const Eigen::Vector3d up = axisVector(up_axis, "up_axis");
  const Eigen::Vector3d forward = axisVector(forward_axis, "forward_axis");
  if (std::abs(up.dot(forward)) > 0.5) {
    throw std::invalid_argument("mesh import options up_axis '" + up_axis + "' and forward_axis '" + forward_axis +
                                "' are not orthogonal");
  }
  // Rows: the file directions that become canonical x, y, z.
  Eigen::Matrix3d R;
  R.row(0) = forward.transpose();
  R.row(1) = up.cross(forward).transpose();
  R.row(2) = up.transpose();
  return R;
}

TriangleMesh importMesh(const std::string& path, const MeshImportOptions& options) {
  const Eigen::Matrix3d R = canonicalRotation(options.up_axis, options.forward_axis);
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    throw std::invalid_argument("mesh import option scale must be a positive number, got " +
                                std::to_string(options.scale) + " (for " + path + ")");
  }
  if (!(options.weld_tolerance >= 0.0)) {
    throw std::invalid_argument("mesh import option weld_tolerance must be >= 0, got " +
                                std::to_string(options.weld_tolerance));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("mesh file not found: " + path);
  }
  if (!std::ifstream(path, std::ios::binary).good()) {
    throw std::runtime_error("mesh file not readable: " + path);
  }

  if (isPly(path)) checkPlyHeader(path);
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    throw std::runtime_error("cannot read mesh file " + path + ": " + importer.GetErrorString());
  }
  if (scene->mRootNode == nullptr) {
    throw std::runtime_error("mesh file " + path + " has no scene graph");
  }

  TriangleMesh mesh;
  const std::function<void(const aiNode*, const Eigen::Matrix4d&)> visit = [&](const aiNode* node,
                                                                             const Eigen::Matrix4d& T_parent) {
    const Eigen::Matrix4d T = T_parent * toEigen(node->mTransformation);
    const bool flip = T.topLeftCorner<3, 3>().determinant() < 0.0;
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
      const int base = static_cast<int>(mesh.vertices.size());
      for (unsigned i = 0; i < m->mNumVertices; ++i) {
        const aiVector3D& v = m->mVertices[i];
        const Eigen::Vector3d p = (T * Eigen::Vector4d(v.x, v.y, v.z, 1.0)).head<3>();
        mesh.vertices.push_back(options.scale * (R * p));
      }
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines
        Eigen::Vector3i t(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                          base + static_cast<int>(face.mIndices[2]));
        if (flip) std::swap(t[1], t[2]);
        mesh.triangles.push_back(t);
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], T);
  };
  visit(scene->mRootNode, Eigen::Matrix4d::Identity());

  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw std::runtime_error("mesh file " + path + " has a non-finite vertex");
  }
  mesh = welded(mesh, options.weld_tolerance);
  if (mesh.empty()) throw std::runtime_error("mesh file " + path + " has no (non-degenerate) triangles");

  if (options.centre_on_bottom) {
    double area = 0.0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      const double w = 0.5 * (b - a).cross(c - a).norm();
      area += w;
      centroid += w * (a + b + c) / 3.0;
    }
    if (area > 0.0) centroid /= area;
    const Eigen::Vector3d origin(centroid.x(), centroid.y(), mesh.bounds().min().z());
    for (auto& v : mesh.vertices) v -= origin;
  }
  return mesh;
}

}  // namespace dualpick::objects
