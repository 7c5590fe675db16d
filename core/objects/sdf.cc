#include "dualpick/core/objects/sdf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace dualpick::objects::sdf {
namespace {

// Largest grid mesh() accepts, in corners.
constexpr double kMaxCorners = 400.0 * 400.0 * 400.0;
// Edge vertices stay this fraction of the edge away from its end corners, so no triangle
// collapses when a corner value is (close to) zero.
constexpr double kEdgeClamp = 1e-3;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string fmt(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

void requireFinite(const Eigen::Vector3d& v, const char* fn, const char* name) {
  if (!v.allFinite())
    throw std::invalid_argument(std::string("sdf::") + fn + ": " + name + " must be finite, got " + fmt(v));
}

void requirePositive(double v, const char* fn, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("sdf::") + fn + ": " + name + " must be finite and > 0, got " + fmt(v));
  }
}

void requireField(const Field& f, const char* fn, const char* name) {
  if (!f) throw std::invalid_argument(std::string("sdf::") + fn + ": field '" + name + "' is empty");
}

double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& ab, double inv_len2) {
  const double t = std::clamp((p - a).dot(ab) * inv_len2, 0.0, 1.0);
  return (p - a - t * ab).norm();
}

// 2D box-style combination of a radial and an axial signed distance (exact for a cylinder).
double combine2(double d_radial, double d_axial) {
  const double ox = std::max(d_radial, 0.0);
  const double oy = std::max(d_axial, 0.0);
  return std::sqrt(ox * ox + oy * oy) + std::min(std::max(d_radial, d_axial), 0.0);
}

}  // namespace

Field sphere(const Eigen::Vector3d& centre, double radius) {
  requireFinite(centre, "sphere", "centre");
  requirePositive(radius, "sphere", "radius");
  return [centre, radius](const Eigen::Vector3d& p) { return (p - centre).norm() - radius; };
}

Field capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  requireFinite(a, "capsule", "a");
  requireFinite(b, "capsule", "b");
  requirePositive(radius, "capsule", "radius");
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double inv_len2 = len2 > 0.0 ? 1.0 / len2 : 0.0;
  return [a, ab, inv_len2, radius](const Eigen::Vector3d& p) { return segmentDistance(p, a, ab, inv_len2) - radius; };
}

Field tube(const std::vector<Eigen::Vector3d>& points, double radius) {
  if (points.size() < 2) {
    throw std::invalid_argument("sdf::tube: points needs at least 2 points, got " + std::to_string(points.size()));
  }
  for (const Eigen::Vector3d& q : points) requireFinite(q, "tube", "points");
  requirePositive(radius, "tube", "radius");
  struct Segment {
    Eigen::Vector3d a, ab;
    double inv_len2;
  };
  std::vector<Segment> segments;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector3d ab = points[i + 1] - points[i];
    const double len2 = ab.squaredNorm();
    segments.push_back({points[i], ab, len2 > 0.0 ? 1.0 / len2 : 0.0});
  }
  return [segments = std::move(segments), radius](const Eigen::Vector3d& p) {
    double d = std::numeric_limits<double>::infinity();
    for (const Segment& s : segments) d = std::min(d, segmentDistance(p, s.a, s.ab, s.inv_len2));
    return d - radius;
  };
}

Field roundedBox(const Eigen::Isometry3d& T_world_box, const Eigen::Vector3d& half_extents, double rounding) {
  if (!T_world_box.matrix().allFinite()) throw std::invalid_argument("sdf::roundedBox: T_world_box must be finite");
  requireFinite(half_extents, "roundedBox", "half_extents");
  if (!(half_extents.minCoeff() > 0.0)) {
    throw std::invalid_argument("sdf::roundedBox: half_extents must be > 0, got " + fmt(half_extents));
  }
  if (!(rounding >= 0.0) || !(rounding <= half_extents.minCoeff())) {
    throw std::invalid_argument("sdf::roundedBox: rounding must be in [0, min half extent " +
                                fmt(half_extents.minCoeff()) + "], got " + fmt(rounding));
  }
  const Eigen::Isometry3d T_box_world = T_world_box.inverse();
  const Eigen::Vector3d core = half_extents - Eigen::Vector3d::Constant(rounding);
  return [T_box_world, core, rounding](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = (T_box_world * p).cwiseAbs() - core;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - rounding;
  };
}

Field taperedEllipticCylinder(double z0, double z1, const Eigen::Vector2d& bottom_radii,
                              const Eigen::Vector2d& top_radii, double rounding,
                              const Eigen::Isometry3d& T_world_axis) {
  if (!std::isfinite(z0) || !std::isfinite(z1) || !(z1 > z0)) {
    throw std::invalid_argument("sdf::taperedEllipticCylinder: need finite z0 < z1, got z0 = " + fmt(z0) +
                                ", z1 = " + fmt(z1));
  }
  if (!bottom_radii.allFinite() || !top_radii.allFinite() || !(bottom_radii.minCoeff() > 0.0) ||
      !(top_radii.minCoeff() > 0.0)) {
    throw std::invalid_argument("sdf::taperedEllipticCylinder: bottom_radii and top_radii must be finite and > 0");
  }
  if (!T_world_axis.matrix().allFinite()) {
    throw std::invalid_argument("sdf::taperedEllipticCylinder: T_world_axis must be finite");
  }
  const double h = z1 - z0;
  // Radial slope of the side wall; a horizontal distance d to the wall is about d / L normal to it.
  const Eigen::Vector2d slope = (top_radii - bottom_radii) / h;
  const double L = std::sqrt(1.0 + slope.cwiseAbs().maxCoeff() * slope.cwiseAbs().maxCoeff());
  const double max_rounding = std::min(0.5 * h, std::min(bottom_radii.minCoeff(), top_radii.minCoeff()) / L);
  if (!(rounding >= 0.0) || !(rounding < max_rounding)) {
    throw std::invalid_argument("sdf::taperedEllipticCylinder: rounding must be in [0, " + fmt(max_rounding) +
                                "), got " + fmt(rounding));
  }
  // Core solid (radii shrunk by rounding * L, height by rounding at both ends), swept by a sphere.
  const Eigen::Isometry3d T_axis_world = T_world_axis.inverse();
  const Eigen::Vector2d r0 = bottom_radii - Eigen::Vector2d::Constant(rounding * L);
  const Eigen::Vector2d r1 = top_radii - Eigen::Vector2d::Constant(rounding * L);
  const double zc0 = z0 + rounding;
  const double zc1 = z1 - rounding;
  return [T_axis_world, r0, r1, zc0, zc1, z0, h, L, rounding](const Eigen::Vector3d& p_world) {
    const Eigen::Vector3d p = T_axis_world * p_world;
    // Cross-section at this height, radii linear along the full height (clamped at the ends).
    const double t = std::clamp((p.z() - z0) / h, 0.0, 1.0);
    const Eigen::Vector2d r = r0 + t * (r1 - r0);
    const double m = r.minCoeff();
    // Scaled ellipse distance: (|(x/rx, y/ry)| - 1) * min radius is 1-Lipschitz in x, y, never
    // above the distance in the slice and exact along the minor axis. Far out, the distance to
    // the circumscribed circle is the better (also conservative) bound and varies slowly in z.
    // Divided by L for the wall's slope.
    const double u = std::hypot(p.x() / r.x(), p.y() / r.y());
    const double d_ellipse = (u - 1.0) * m;
    const double d_circle = std::hypot(p.x(), p.y()) - r.maxCoeff();
    const double d_side = std::max(d_ellipse, d_circle) / L;
    const double d_cap = std::max(zc0 - p.z(), p.z() - zc1);
    return combine2(d_side, d_cap) - rounding;
  };
}

Field cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  requireFinite(a, "cylinder", "a");
  requireFinite(b, "cylinder", "b");
  requirePositive(radius, "cylinder", "radius");
  const Eigen::Vector3d ab = b - a;
  const double len = ab.norm();
  if (!(len > 0.0)) throw std::invalid_argument("sdf::cylinder: a and b must differ, both are " + fmt(a));
  const Eigen::Vector3d axis = ab / len;
  const Eigen::Vector3d centre = 0.5 * (a + b);
  const double half = 0.5 * len;
  return [centre, axis, half, radius](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - centre;
    const double along = q.dot(axis);
    const double radial = (q - along * axis).norm();
    return combine2(radial - radius, std::abs(along) - half);
  };
}

Field unite(const Field& a, const Field& b) {
  requireField(a, "unite", "a");
  requireField(b, "unite", "b");
  return [a, b](const Eigen::Vector3d& p) { return std::min(a(p), b(p)); };
}

Field smoothUnite(const Field& a, const Field& b, double k) {
  requireField(a, "smoothUnite", "a");
  requireField(b, "smoothUnite", "b");
  requirePositive(k, "smoothUnite", "k");
  return [a, b, k](const Eigen::Vector3d& p) {
    const double da = a(p);
    const double db = b(p);
    const double w = std::max(k - std::abs(da - db), 0.0) / k;
    return std::min(da, db) - 0.25 * k * w * w;
  };
}

Field subtract(const Field& a, const Field& b) {
  requireField(a, "subtract", "a");
  requireField(b, "subtract", "b");
  return [a, b](const Eigen::Vector3d& p) { return std::max(a(p), -b(p)); };
}

Field intersect(const Field& a, const Field& b) {
  requireField(a, "intersect", "a");
  requireField(b, "intersect", "b");
  return [a, b](const Eigen::Vector3d& p) { return std::max(a(p), b(p)); };
}

Field shell(const Field& a, double thickness) {
  requireField(a, "shell", "a");
  requirePositive(thickness, "shell", "thickness");
  return [a, thickness](const Eigen::Vector3d& p) {
    const double d = a(p);
    return std::max(d, -(d + thickness));
  };
}

namespace {

// One tetrahedron configuration: up to two triangles, each as three tetrahedron edges
// (pairs of local tetrahedron vertices); a quad (two triangles) lists its cycle.
struct TetCase {
  int triangles = 0;                      // 0, 1, or 2 (a quad)
  std::array<std::array<int, 2>, 4> e{};  // edges; 3 for a triangle, 4 (a cycle) for a quad
};

int permutationParity(const std::array<int, 4>& perm) {
  int inversions = 0;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) inversions += perm[i] > perm[j] ? 1 : 0;
  }
  return inversions % 2;
}

// For a positively oriented tetrahedron (v0..v3) and an even permutation (i, j, k, l):
// triangle (e_ij, e_ik, e_il) faces away from v_i, and the quad (e_ik, e_il, e_jl, e_jk)
// faces away from v_i and v_j. Bit b of `mask` is set when vertex b is inside.
std::array<TetCase, 16> buildTetCases() {
  std::array<TetCase, 16> cases{};
  for (int mask = 1; mask < 15; ++mask) {
    std::array<int, 4> inside{}, outside{};
    int ni = 0, no = 0;
    for (int v = 0; v < 4; ++v) {
      if (mask & (1 << v))
        inside[ni++] = v;
      else
        outside[no++] = v;
    }
    TetCase& c = cases[mask];
    if (ni == 1 || ni == 3) {
      const int apex = ni == 1 ? inside[0] : outside[0];
      const std::array<int, 3> rest = ni == 1 ? std::array<int, 3>{outside[0], outside[1], outside[2]}
                                              : std::array<int, 3>{inside[0], inside[1], inside[2]};
      std::array<int, 4> perm{apex, rest[0], rest[1], rest[2]};
      if (permutationParity(perm) == 1) std::swap(perm[2], perm[3]);
      if (ni == 3) std::swap(perm[2], perm[3]);  // face towards the outside apex instead
      c.triangles = 1;
      c.e[0] = {perm[0], perm[1]};
      c.e[1] = {perm[0], perm[2]};
      c.e[2] = {perm[0], perm[3]};
    } else {
      std::array<int, 4> perm{inside[0], inside[1], outside[0], outside[1]};
      if (permutationParity(perm) == 1) std::swap(perm[2], perm[3]);
      const int i = perm[0], j = perm[1], k = perm[2], l = perm[3];
      c.triangles = 2;
      c.e[0] = {i, k};
      c.e[1] = {i, l};
      c.e[2] = {j, l};
      c.e[3] = {j, k};
    }
  }
  return cases;
}

// The six tetrahedra of a cube sharing the diagonal corner 0 - corner 7 (corner bit 0: +x,
// bit 1: +y, bit 2: +z), each ordered to be positively oriented. Neighbouring cubes split
// their shared face along the same diagonal, so the tetrahedra form a conforming mesh.
std::array<std::array<int, 4>, 6> buildCubeTets() {
  std::array<std::array<int, 4>, 6> tets{};
  const std::array<std::array<int, 3>, 6> axis_orders{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  auto corner = [](int b) { return Eigen::Vector3d(b & 1, (b >> 1) & 1, (b >> 2) & 1); };
  for (int n = 0; n < 6; ++n) {
    const int a = 1 << axis_orders[n][0];
    const int ab = a | (1 << axis_orders[n][1]);
    std::array<int, 4> t{0, a, ab, 7};
    const double det =
        (corner(t[1]) - corner(t[0])).dot((corner(t[2]) - corner(t[0])).cross(corner(t[3]) - corner(t[0])));
    if (det < 0.0) std::swap(t[1], t[2]);
    tets[n] = t;
  }
  return tets;
}

}  // namespace

TriangleMesh mesh(const Field& f, const Eigen::AlignedBox3d& bounds, double cell) {
  requireField(f, "mesh", "f");
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("sdf::mesh: cell must be finite and > 0, got " + fmt(cell));
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite() ||
      !(bounds.sizes().minCoeff() > 0.0)) {
    throw std::invalid_argument("sdf::mesh: bounds must be a finite non-empty box, got min " + fmt(bounds.min()) +
                                " max " + fmt(bounds.max()));
  }
  // Grid of cubes covering the bounds, centred on them.
  const Eigen::Vector3d sizes = bounds.sizes();
  std::array<double, 3> cubes_d{};
  for (int a = 0; a < 3; ++a) cubes_d[a] = std::max(1.0, std::ceil(sizes[a] / cell - 1e-9));
  const double corners_d = (cubes_d[0] + 1) * (cubes_d[1] + 1) * (cubes_d[2] + 1);
  if (!(corners_d <= kMaxCorners)) {
    throw std::invalid_argument("sdf::mesh: bounds " + fmt(sizes) + " at cell " + fmt(cell) + " need a grid of " +
                                fmt(cubes_d[0] + 1) + " x " + fmt(cubes_d[1] + 1) + " x " + fmt(cubes_d[2] + 1) +
                                " corners, more than the limit of 400^3 = " + fmt(kMaxCorners));
  }
  const int nx = static_cast<int>(cubes_d[0]) + 1;
  const int ny = static_cast<int>(cubes_d[1]) + 1;
  const int nz = static_cast<int>(cubes_d[2]) + 1;
  const Eigen::Vector3d origin = bounds.center() - 0.5 * cell * Eigen::Vector3d(cubes_d[0], cubes_d[1], cubes_d[2]);
  const std::int64_t sx = 1, sy = nx, sz = static_cast<std::int64_t>(nx) * ny;
  auto position = [&](int i, int j, int k) { return Eigen::Vector3d(origin + cell * Eigen::Vector3d(i, j, k)); };

  // Field at every corner, evaluated once.
  std::vector<double> values(static_cast<std::size_t>(sz) * nz);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const Eigen::Vector3d p = position(i, j, k);
        const double v = f(p);
        if (!std::isfinite(v)) throw std::runtime_error("sdf::mesh: field is not finite at " + fmt(p) + ": " + fmt(v));
        const bool boundary = i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
        if (boundary && v < 0.0) {
          throw std::invalid_argument("sdf::mesh: surface not contained in bounds min " + fmt(bounds.min()) + " max " +
                                      fmt(bounds.max()) + ": field is negative (" + fmt(v) + ") on the boundary at " +
                                      fmt(p));
        }
        values[static_cast<std::size_t>(i * sx + j * sy + k * sz)] = v;
      }
    }
  }

  static const std::array<TetCase, 16> kTetCases = buildTetCases();
  static const std::array<std::array<int, 4>, 6> kCubeTets = buildCubeTets();
  // Offsets of the 8 cube corners in the value array.
  std::array<std::int64_t, 8> corner_offset{};
  for (int b = 0; b < 8; ++b) corner_offset[b] = (b & 1) * sx + ((b >> 1) & 1) * sy + ((b >> 2) & 1) * sz;

  TriangleMesh out;
  // Edge vertex ids keyed by (lower corner index, direction bits); Kuhn edges are monotone, so
  // every edge runs from a corner to corner + (a nonzero 0/1 offset).
  std::unordered_map<std::int64_t, int> edge_vertex;
  edge_vertex.reserve(1 << 16);

  std::array<double, 8> cv{};
  std::array<std::int64_t, 8> cidx{};
  for (int k = 0; k + 1 < nz; ++k) {
    for (int j = 0; j + 1 < ny; ++j) {
      for (int i = 0; i + 1 < nx; ++i) {
        const std::int64_t base = i * sx + j * sy + k * sz;
        int cube_mask = 0;
        for (int b = 0; b < 8; ++b) {
          cidx[b] = base + corner_offset[b];
          cv[b] = values[static_cast<std::size_t>(cidx[b])];
          if (cv[b] < 0.0) cube_mask |= 1 << b;
        }
        if (cube_mask == 0 || cube_mask == 255) continue;

        auto vertexOn = [&](int ca, int cb) {
          if ((ca & cb) != ca) std::swap(ca, cb);  // ca: the lower corner
          const std::int64_t key = cidx[ca] * 8 + (ca ^ cb);
          auto [it, inserted] = edge_vertex.try_emplace(key, static_cast<int>(out.vertices.size()));
          if (inserted) {
            const double va = cv[ca], vb = cv[cb];
            const double t = std::clamp(va / (va - vb), kEdgeClamp, 1.0 - kEdgeClamp);
            const Eigen::Vector3d pa = position(i + (ca & 1), j + ((ca >> 1) & 1), k + ((ca >> 2) & 1));
            const Eigen::Vector3d pb = position(i + (cb & 1), j + ((cb >> 1) & 1), k + ((cb >> 2) & 1));
            out.vertices.push_back(pa + t * (pb - pa));
          }
          return it->second;
        };

        for (const std::array<int, 4>& tet : kCubeTets) {
          int mask = 0;
          for (int v = 0; v < 4; ++v) {
            if (cube_mask & (1 << tet[v])) mask |= 1 << v;
          }
          const TetCase& c = kTetCases[mask];
          if (c.triangles == 0) continue;
          std::array<int, 4> ids{};
          for (int e = 0; e < c.triangles + 2; ++e) ids[e] = vertexOn(tet[c.e[e][0]], tet[c.e[e][1]]);
          if (c.triangles == 1) {
            out.triangles.emplace_back(ids[0], ids[1], ids[2]);
          } else {
            // Split the quad cycle along its shorter diagonal.
            const double d02 = (out.vertices[ids[0]] - out.vertices[ids[2]]).squaredNorm();
            const double d13 = (out.vertices[ids[1]] - out.vertices[ids[3]]).squaredNorm();
            if (d02 <= d13) {
              out.triangles.emplace_back(ids[0], ids[1], ids[2]);
              out.triangles.emplace_back(ids[0], ids[2], ids[3]);
            } else {
              out.triangles.emplace_back(ids[1], ids[2], ids[3]);
              out.triangles.emplace_back(ids[1], ids[3], ids[0]);
            }
          }
        }
      }
    }
  }
  return out;
}

}  // namespace dualpick::objects::sdf
