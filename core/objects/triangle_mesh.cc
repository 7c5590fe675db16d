#include "dualpick/core/objects/triangle_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace dualpick::objects {
namespace {

// A triangle whose doubled area is below this fraction of its longest edge squared is degenerate.
constexpr double kDegenerateRelativeArea = 1e-12;

bool indicesValid(const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int c = 0; c < 3; ++c) {
      if (t[c] < 0 || t[c] >= n) return false;
    }
  }
  return true;
}

void requireValidIndices(const TriangleMesh& mesh, const char* what) {
  if (!indicesValid(mesh)) {
    throw std::invalid_argument(std::string(what) + ": mesh has a triangle index outside [0, " +
                                std::to_string(mesh.vertices.size()) + ")");
  }
}

bool degenerate(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  const Eigen::Vector3d& b = mesh.vertices[t[1]];
  const Eigen::Vector3d& c = mesh.vertices[t[2]];
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double doubled_area = (b - a).cross(c - a).norm();
  return !(doubled_area > kDegenerateRelativeArea * longest);  // also true for NaN
}

int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

// Closest distance from p to segment a-b.
double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (n2 > 0.0) {
    // The projection lies inside when it is on the inner side of all three edges.
    const Eigen::Vector3d ap = p - a;
    const Eigen::Vector3d q = p - (ap.dot(n) / n2) * n;
    const bool inside =
        (b - a).cross(q - a).dot(n) >= 0.0 && (c - b).cross(q - b).dot(n) >= 0.0 && (a - c).cross(q - c).dot(n) >= 0.0;
    if (inside) return std::abs(ap.dot(n)) / std::sqrt(n2);
  }
  return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

// Uniform double in [0, 1) from two 32-bit draws (53 bits), identical on every standard library.
double uniform01(std::mt19937& rng) {
  const std::uint64_t hi = static_cast<std::uint64_t>(rng()) >> 5;  // 27 bits
  const std::uint64_t lo = static_cast<std::uint64_t>(rng()) >> 6;  // 26 bits
  return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
}

// Writes `bytes` to path.tmp and renames it onto path.
void writeAtomically(const std::string& path, const std::string& bytes) {
  if (path.empty()) throw std::runtime_error("mesh writer: empty output path");
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("mesh writer: cannot open '" + tmp + "' for writing (for '" + path + "')");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error("mesh writer: failed writing '" + tmp + "' (for '" + path + "')");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("mesh writer: cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

void appendLe32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void appendFloat(std::string& s, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits = 0;
  static_assert(sizeof(bits) == sizeof(f), "32-bit float expected");
  std::memcpy(&bits, &f, sizeof(bits));
  appendLe32(s, bits);
}

}  // namespace

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;  // empty
  for (const Eigen::Vector3d& v : vertices) box.extend(v);
  return box;
}

double TriangleMesh::area() const {
  double a = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    a += 0.5 * (vertices.at(t[1]) - vertices.at(t[0])).cross(vertices.at(t[2]) - vertices.at(t[0])).norm();
  }
  return a;
}

MassProperties massProperties(const TriangleMesh& mesh) {
  requireValidIndices(mesh, "massProperties");
  // Sum over signed tetrahedra (origin, a, b, c). For such a tetrahedron of signed volume
  // V = det[a b c] / 6: first moment V (a+b+c)/4; second moment
  // integral x x^T dV = det/120 (a a^T + b b^T + c c^T + s s^T), s = a+b+c.
  // To keep precision for meshes far from the origin, work relative to a reference point.
  MassProperties out;
  if (mesh.triangles.empty()) return out;
  const Eigen::Vector3d ref = mesh.vertices[mesh.triangles[0][0]];
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - ref;
    const Eigen::Vector3d b = mesh.vertices[t[1]] - ref;
    const Eigen::Vector3d c = mesh.vertices[t[2]] - ref;
    const double det = a.dot(b.cross(c));
    const Eigen::Vector3d s = a + b + c;
    volume += det / 6.0;
    first += (det / 24.0) * s;
    second += (det / 120.0) * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  out.volume = volume;
  if (volume == 0.0) return out;
  const Eigen::Vector3d centroid_rel = first / volume;
  out.centroid = ref + centroid_rel;
  const Eigen::Matrix3d covariance = second - volume * centroid_rel * centroid_rel.transpose();
  out.inertia_unit = covariance.trace() * Eigen::Matrix3d::Identity() - covariance;
  out.inertia_unit = 0.5 * (out.inertia_unit + out.inertia_unit.transpose()).eval();
  return out;
}

bool isClosedManifold(const TriangleMesh& mesh) {
  if (mesh.triangles.empty() || !indicesValid(mesh)) return false;
  // Each directed edge must occur exactly once, and its reverse exactly once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  auto key = [](int u, int v) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) | static_cast<std::uint32_t>(v);
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (degenerate(mesh, t)) return false;
    for (int c = 0; c < 3; ++c) {
      if (++directed[key(t[c], t[(c + 1) % 3])] > 1) return false;
    }
  }
  for (const auto& [k, count] : directed) {
    (void)count;
    const int u = static_cast<int>(k >> 32);
    const int v = static_cast<int>(k & 0xffffffffu);
    if (directed.find(key(v, u)) == directed.end()) return false;
  }
  return true;
}

int connectedComponents(const TriangleMesh& mesh) {
  requireValidIndices(mesh, "connectedComponents");
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int c = 0; c < 3; ++c) used[t[c]] = 1;
    for (int c = 1; c < 3; ++c) {
      const int ra = findRoot(parent, t[0]);
      const int rb = findRoot(parent, t[c]);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  int count = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) {
    if (used[i] && findRoot(parent, static_cast<int>(i)) == static_cast<int>(i)) ++count;
  }
  return count;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& T) {
  TriangleMesh out = mesh;
  for (Eigen::Vector3d& v : out.vertices) v = T * v;
  return out;
}

TriangleMesh welded(const TriangleMesh& mesh, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
    throw std::invalid_argument("welded: tolerance must be finite and >= 0, got " + std::to_string(tolerance));
  }
  requireValidIndices(mesh, "welded");
  TriangleMesh out;
  std::vector<int> remap(mesh.vertices.size(), -1);
  if (tolerance == 0.0) {
    std::map<std::tuple<double, double, double>, int> exact;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3d& v = mesh.vertices[i];
      auto [it, inserted] = exact.emplace(std::make_tuple(v.x(), v.y(), v.z()), static_cast<int>(out.vertices.size()));
      if (inserted) out.vertices.push_back(v);
      remap[i] = it->second;
    }
  } else {
    // Grid of cells of edge `tolerance`: a merge partner lies in one of the 27 surrounding cells.
    // Vertices merge onto the first earlier representative within tolerance (deterministic).
    std::unordered_map<std::uint64_t, std::vector<int>> grid;
    // Clamped: coordinates too large for an int64 cell (any file may hold them) share the
    // outermost cells instead of overflowing the conversion.
    auto cellOf = [&](const Eigen::Vector3d& v) -> Eigen::Matrix<std::int64_t, 3, 1> {
      const auto cell = [&](double c) {
        return static_cast<std::int64_t>(std::clamp(std::floor(c / tolerance), -1e15, 1e15));
      };
      return Eigen::Matrix<std::int64_t, 3, 1>(cell(v.x()), cell(v.y()), cell(v.z()));
    };
    auto cellKey = [](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::uint64_t m = (1u << 21) - 1;
      return ((static_cast<std::uint64_t>(x) & m) << 42) | ((static_cast<std::uint64_t>(y) & m) << 21) |
             (static_cast<std::uint64_t>(z) & m);
    };
    const double tol2 = tolerance * tolerance;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3d& v = mesh.vertices[i];
      const Eigen::Matrix<std::int64_t, 3, 1> c = cellOf(v);
      int found = -1;
      for (std::int64_t dz = -1; dz <= 1 && found < 0; ++dz) {
        for (std::int64_t dy = -1; dy <= 1 && found < 0; ++dy) {
          for (std::int64_t dx = -1; dx <= 1 && found < 0; ++dx) {
            auto it = grid.find(cellKey(c.x() + dx, c.y() + dy, c.z() + dz));
            if (it == grid.end()) continue;
            for (int rep : it->second) {
              if ((out.vertices[rep] - v).squaredNorm() <= tol2) {
                if (found < 0 || rep < found) found = rep;
              }
            }
          }
        }
      }
      if (found < 0) {
        found = static_cast<int>(out.vertices.size());
        out.vertices.push_back(v);
        grid[cellKey(c.x(), c.y(), c.z())].push_back(found);
      }
      remap[i] = found;
    }
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3i r(remap[t[0]], remap[t[1]], remap[t[2]]);
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    out.triangles.push_back(r);
  }
  return out;
}

TriangleMesh concatenated(const std::vector<TriangleMesh>& meshes) {
  TriangleMesh out;
  for (const TriangleMesh& m : meshes) {
    requireValidIndices(m, "concatenated");
    const int offset = static_cast<int>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const Eigen::Vector3i& t : m.triangles) out.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  }
  return out;
}

double distanceToSurface(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  if (mesh.triangles.empty()) throw std::invalid_argument("distanceToSurface: mesh has no triangles");
  requireValidIndices(mesh, "distanceToSurface");
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    best = std::min(best, pointTriangleDistance(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]));
  }
  return best;
}

std::vector<Eigen::Vector3d> sampleSurface(const TriangleMesh& mesh, int count, unsigned seed) {
  if (count < 0) throw std::invalid_argument("sampleSurface: count must be >= 0, got " + std::to_string(count));
  std::vector<Eigen::Vector3d> points;
  if (count == 0) return points;
  requireValidIndices(mesh, "sampleSurface");
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    total += (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    cumulative.push_back(total);
  }
  if (!(total > 0.0)) throw std::invalid_argument("sampleSurface: mesh has zero surface area");
  std::mt19937 rng(seed);
  points.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double pick = uniform01(rng) * total;
    std::size_t idx =
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    idx = std::min(idx, cumulative.size() - 1);
    const Eigen::Vector3i& t = mesh.triangles[idx];
    const double r1 = std::sqrt(uniform01(rng));
    const double r2 = uniform01(rng);
    points.push_back((1.0 - r1) * mesh.vertices[t[0]] + r1 * (1.0 - r2) * mesh.vertices[t[1]] +
                     r1 * r2 * mesh.vertices[t[2]]);
  }
  return points;
}

void writeObj(const std::string& path, const TriangleMesh& mesh) {
  requireValidIndices(mesh, ("writeObj '" + path + "'").c_str());
  std::string bytes;
  bytes.reserve(mesh.vertices.size() * 40 + mesh.triangles.size() * 24 + 64);
  bytes += "# dualpick triangle mesh\n";
  char line[128];
  for (const Eigen::Vector3d& v : mesh.vertices) {
    // Print -0.000000 as 0.000000 so tiny sign noise does not change the bytes.
    double c[3] = {v.x(), v.y(), v.z()};
    for (double& x : c) {
      if (std::abs(x) < 5e-7) x = 0.0;
    }
    const int n = std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", c[0], c[1], c[2]);
    if (n < 0 || n >= static_cast<int>(sizeof(line))) {
      throw std::runtime_error("writeObj '" + path + "': vertex coordinate out of range");
    }
    bytes.append(line, static_cast<std::size_t>(n));
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int n = std::snprintf(line, sizeof(line), "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    bytes.append(line, static_cast<std::size_t>(n));
  }
  writeAtomically(path, bytes);
}

void writeStlBinary(const std::string& path, const TriangleMesh& mesh) {
  requireValidIndices(mesh, ("writeStlBinary '" + path + "'").c_str());
  if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("writeStlBinary '" + path + "': too many triangles");
  }
  std::string bytes;
  bytes.reserve(84 + 50 * mesh.triangles.size());
  std::string header = "dualpick binary STL";
  header.resize(80, '\0');
  bytes += header;
  appendLe32(bytes, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d* v : std::array<const Eigen::Vector3d*, 4>{&n, &a, &b, &c}) {
      for (int i = 0; i < 3; ++i) appendFloat(bytes, (*v)[i]);
    }
    bytes.push_back('\0');  // attribute byte count (uint16, zero)
    bytes.push_back('\0');
  }
  writeAtomically(path, bytes);
}

TriangleMesh boxMesh(const Eigen::Vector3d& h, const Eigen::Vector3d& c) {
  if (!(h.array() > 0).all()) throw std::invalid_argument("boxMesh: half extents must be positive");
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : quads) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

}  // namespace dualpick::objects
