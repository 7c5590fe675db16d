#include "dualpick/core/objects/training_clouds.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "dualpick/core/objects/ray_cast.h"

namespace dualpick::objects {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::vector<Eigen::Vector3d> icosphereViewpoints(int subdivisions, double radius, const Eigen::Vector3d& centre) {
  constexpr int kMaxSubdivisions = 6;
  if (subdivisions < 0 || subdivisions > kMaxSubdivisions)
    throw std::invalid_argument("icosphereViewpoints: subdivisions must be in [0, 6], got " + std::to_string(subdivisions));
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("icosphereViewpoints: radius must be positive and finite, got " + num(radius));
  if (!centre.allFinite()) throw std::invalid_argument("icosphereViewpoints: centre is not finite");

  // Icosahedron: the cyclic permutations of (0, +-1, +-phi); edge length 2.
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v;
  for (int s1 : {-1, 1})
    for (int s2 : {-1, 1}) {
      v.emplace_back(0.0, s1 * 1.0, s2 * phi);
      v.emplace_back(s1 * 1.0, s2 * phi, 0.0);
      v.emplace_back(s2 * phi, 0.0, s1 * 1.0);
    }
  // Faces: the vertex triples that are pairwise one edge apart (20 of them).
  auto adjacent = [&](int a, int b) { return std::abs((v[a] - v[b]).squaredNorm() - 4.0) < 1e-9; };
  std::vector<Eigen::Vector3i> faces;
  for (int a = 0; a < 12; ++a)
    for (int b = a + 1; b < 12; ++b)
      for (int c = b + 1; c < 12; ++c)
        if (adjacent(a, b) && adjacent(b, c) && adjacent(a, c)) faces.emplace_back(a, b, c);
  for (auto& p : v) p.normalize();

  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const int index = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(faces.size() * 4);
    for (const Eigen::Vector3i& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.emplace_back(f[0], ab, ca);
      next.emplace_back(f[1], bc, ab);
      next.emplace_back(f[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    faces = std::move(next);
  }
  for (auto& p : v) p = centre + radius * p;
  return v;
}

namespace {

void checkOptions(const TriangleMesh& mesh, const FullCloudOptions& o) {
  if (mesh.empty()) throw std::invalid_argument("fullCloud: mesh has no triangles");
  if (o.image_size < 1 || o.image_size > 4096)
    throw std::invalid_argument("fullCloud: image_size must be in [1, 4096], got " + std::to_string(o.image_size));
  if (!(o.fov_deg > 0.0 && o.fov_deg < 170.0))
    throw std::invalid_argument("fullCloud: fov_deg must be in (0, 170), got " + num(o.fov_deg));
  if (!(o.voxel >= 0.0) || !std::isfinite(o.voxel))
    throw std::invalid_argument("fullCloud: voxel must be >= 0 (0 = no down-sampling), got " + num(o.voxel));
  if (!(o.distance > 0.0) || !std::isfinite(o.distance))
    throw std::invalid_argument("fullCloud: distance must be positive, got " + num(o.distance));
  const double r = 0.5 * mesh.bounds().diagonal().norm();
  if (o.distance <= r)
    throw std::invalid_argument("fullCloud: distance " + num(o.distance) + " m is inside the mesh's bounding sphere (radius " +
                                num(r) + " m)");
  if (r / o.distance > std::sin(0.5 * o.fov_deg * kPi / 180.0))
    throw std::invalid_argument("fullCloud: distance / fov_deg too small: the mesh's bounding sphere (radius " + num(r) +
                                " m) does not fit in a " + num(o.fov_deg) + " deg view from " + num(o.distance) + " m");
}

}  // namespace

std::vector<Eigen::Vector3d> rayCastViews(const TriangleMesh& mesh, const FullCloudOptions& options) {
  checkOptions(mesh, options);
  const MeshRayCaster caster(mesh);
  const Eigen::Vector3d centre = mesh.bounds().center();
  const int n = options.image_size;
  const double f = 0.5 * n / std::tan(0.5 * options.fov_deg * kPi / 180.0);
  std::vector<Eigen::Vector3d> hits;
  for (const Eigen::Vector3d& eye : icosphereViewpoints(options.subdivisions, options.distance, centre)) {
    // Optical frame: z towards the centre, y "down" (against world z, or world x when looking
    // straight up or down), x = y cross z.
    const Eigen::Vector3d z = (centre - eye).normalized();
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    if (std::abs(z.dot(up)) > 0.99) up = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d y = -(up - up.dot(z) * z).normalized();
    const Eigen::Vector3d x = y.cross(z);
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        const double px = (col + 0.5 - 0.5 * n) / f, py = (row + 0.5 - 0.5 * n) / f;
        const auto hit = caster.intersect(eye, px * x + py * y + z);
        if (hit) hits.push_back(hit->point);
      }
    }
  }
  return hits;
}

std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points, double leaf) {
  if (!(leaf > 0.0) || !std::isfinite(leaf))
    throw std::invalid_argument("voxelDownsample: leaf must be positive, got " + num(leaf));
  if (points.empty()) return {};
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  // PCL's VoxelGrid silently returns its input when the voxel count overflows an int.
  const Eigen::Vector3d cells = (box.sizes() / leaf).array().floor() + 1.0;
  if (cells.prod() > static_cast<double>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("voxelDownsample: leaf " + num(leaf) + " m is too small for the cloud's extent");
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  in->reserve(points.size());
  for (const auto& p : points)
    in->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  const float l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  pcl::PointCloud<pcl::PointXYZ> out;
  grid.filter(out);
  std::vector<Eigen::Vector3d> result;
  result.reserve(out.size());
  for (const auto& p : out) result.emplace_back(p.x, p.y, p.z);
  return result;
}

std::vector<Eigen::Vector3d> fullCloud(const TriangleMesh& mesh, const FullCloudOptions& options) {
  std::vector<Eigen::Vector3d> hits = rayCastViews(mesh, options);
  if (options.voxel == 0.0) return hits;
  return voxelDownsample(hits, options.voxel);
}

void writePcd(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  if (path.empty()) throw std::runtime_error("writePcd: empty path");
  const std::string tmp = path + ".tmp";
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::runtime_error("writePcd: " + path + ": non-finite point");
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  int rc = 0;
  try {
    if (cloud.empty()) {
      // PCL refuses to write empty clouds; an empty PCD is still a valid file.
      std::FILE* f = std::fopen(tmp.c_str(), "wb");
      if (!f) throw std::runtime_error("writePcd: cannot open " + tmp);
      const char* header =
          "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
          "COUNT 1 1 1\nWIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";
      const bool ok = std::fputs(header, f) >= 0;
      if (std::fclose(f) != 0 || !ok) rc = -1;
    } else {
      rc = pcl::io::savePCDFileBinary(tmp, cloud);
    }
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("writePcd: " + path + ": " + e.what());
  }
  if (rc != 0) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("writePcd: cannot write " + path);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("writePcd: cannot rename " + tmp + " to " + path);
  }
}

}  // namespace dualpick::objects
