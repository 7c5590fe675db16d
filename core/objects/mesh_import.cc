#include "dualpick/core/objects/mesh_import.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <utility>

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

// By extension or by its first line: Assimp too would take a PLY file under any name.
bool isPly(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  char head[3] = {};
  std::ifstream(path, std::ios::binary).read(head, 3);
  return ext == ".ply" || std::string(head, 3) == "ply";
}

// Every format but PLY: the scene's meshes in the root's frame, triangulated.
TriangleMesh importWithAssimp(const std::string& path, const Eigen::Matrix3d& R, double scale) {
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
        mesh.vertices.push_back(scale * (R * p));
      }
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines
        for (unsigned j = 0; j < 3; ++j)
          if (face.mIndices[j] >= m->mNumVertices)
            throw std::runtime_error("mesh file " + path + ": a face names vertex " + std::to_string(face.mIndices[j]) +
                                     " of " + std::to_string(m->mNumVertices));
        Eigen::Vector3i t(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                          base + static_cast<int>(face.mIndices[2]));
        if (flip) std::swap(t[1], t[2]);
        mesh.triangles.push_back(t);
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], T);
  };
  visit(scene->mRootNode, Eigen::Matrix4d::Identity());
  return mesh;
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
  const Eigen::Matrix3d R =
      options.rotation ? *options.rotation : canonicalRotation(options.up_axis, options.forward_axis);
  if (options.rotation && (!R.allFinite() || !(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0.0)) {
    throw std::invalid_argument("mesh import option rotation is not a proper rotation matrix (for " + path + ")");
  }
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

  TriangleMesh mesh;
  if (isPly(path)) {
    mesh = readPly(path);
    for (auto& v : mesh.vertices) v = options.scale * (R * v);
  } else {
    mesh = importWithAssimp(path, R, options.scale);
  }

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
