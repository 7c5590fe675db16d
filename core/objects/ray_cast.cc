#include "dualpick/core/objects/ray_cast.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace dualpick::objects {

std::optional<double> rayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c, double t_min, double t_max) {
  const Eigen::Vector3d e1 = b - a;
  const Eigen::Vector3d e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  // Parallel (or degenerate) within round-off of the triangle's own scale.
  constexpr double kParallelEps = 1e-14;
  if (std::abs(det) <= kParallelEps * e1.norm() * e2.norm() * d.norm()) return std::nullopt;
  const double inv_det = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv_det;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv_det;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(q) * inv_det;
  if (!(t > t_min && t <= t_max)) return std::nullopt;
  return t;
}

MeshRayCaster::MeshRayCaster(TriangleMesh mesh, int max_leaf_triangles) : mesh_(std::move(mesh)) {
  if (max_leaf_triangles < 1) throw std::invalid_argument("MeshRayCaster: max_leaf_triangles must be >= 1");
  const int nv = static_cast<int>(mesh_.vertices.size());
  const int nt = static_cast<int>(mesh_.triangles.size());
  centroids_.resize(nt);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3i& tri = mesh_.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= nv)
        throw std::invalid_argument("MeshRayCaster: mesh triangle " + std::to_string(t) + " indexes vertex " +
                                    std::to_string(tri[k]) + " of " + std::to_string(nv));
    }
    centroids_[t] = (mesh_.vertices[tri[0]] + mesh_.vertices[tri[1]] + mesh_.vertices[tri[2]]) / 3.0;
  }
  order_.resize(nt);
  std::iota(order_.begin(), order_.end(), 0);
  if (nt > 0) {
    nodes_.reserve(2 * static_cast<size_t>(nt) / max_leaf_triangles + 2);
    build(0, nt, 1, max_leaf_triangles);
  }
}

int MeshRayCaster::build(int first, int count, int level, int max_leaf) {
  depth_ = std::max(depth_, level);
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box, centroid_box;
  for (int i = first; i < first + count; ++i) {
    const Eigen::Vector3i& tri = mesh_.triangles[order_[i]];
    for (int k = 0; k < 3; ++k) box.extend(mesh_.vertices[tri[k]]);
    centroid_box.extend(centroids_[order_[i]]);
  }
  nodes_[index].box = box;
  const Eigen::Vector3d extent = centroid_box.sizes();
  int axis = 0;
  extent.maxCoeff(&axis);
  if (count <= max_leaf || extent[axis] <= 0.0) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split: the lower half of the centroids along the longest axis goes left.
  const int half = count / 2;
  auto begin = order_.begin() + first;
  std::nth_element(begin, begin + half, begin + count, [&](int a, int b) {
    const double ca = centroids_[a][axis], cb = centroids_[b][axis];
    return ca < cb || (ca == cb && a < b);  // total order: deterministic trees
  });
  const int left = build(first, half, level + 1, max_leaf);
  const int right = build(first + half, count - half, level + 1, max_leaf);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

bool MeshRayCaster::hitTriangle(int t, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                                double t_max, double& t_hit) const {
  const Eigen::Vector3i& tri = mesh_.triangles[t];
  const auto hit = rayTriangle(o, d, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]], mesh_.vertices[tri[2]],
                               t_min, t_max);
  if (!hit) return false;
  t_hit = *hit;
  return true;
}

namespace {

void checkRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, Eigen::Vector3d& unit) {
  if (!origin.allFinite()) throw std::invalid_argument("MeshRayCaster::intersect: origin is not finite");
  const double n = direction.norm();
  if (!std::isfinite(n) || n <= 0.0)
    throw std::invalid_argument("MeshRayCaster::intersect: direction must be finite and non-zero");
  unit = direction / n;
}

// Slab test; returns the entry parameter of the ray into the box, or +inf when it misses
// the box within [t_min, t_max].
double boxEntry(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d,
                double t_min, double t_max) {
  double t0 = t_min, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double a = (box.min()[k] - o[k]) * inv_d[k];
    double b = (box.max()[k] - o[k]) * inv_d[k];
    if (std::isnan(a) || std::isnan(b)) {
      // Direction component zero and origin on a slab plane: inside iff within the slab.
      if (o[k] < box.min()[k] || o[k] > box.max()[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

RayHit makeHit(const TriangleMesh& mesh, int t, double distance, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  RayHit hit;
  hit.distance = distance;
  hit.point = o + distance * d;
  hit.triangle = t;
  const Eigen::Vector3i& tri = mesh.triangles[t];
  hit.normal = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]).normalized();
  return hit;
}

}  // namespace

std::optional<RayHit> MeshRayCaster::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                               double max_distance, double min_distance) const {
  Eigen::Vector3d d;
  checkRay(origin, direction, d);
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3d inv_d = d.cwiseInverse();  // +-inf for zero components
  double best = max_distance;
  int best_triangle = -1;
  // Explicit stack (depth is O(log n) for median splits); nearer child visited first.
  std::array<std::pair<int, double>, 128> stack;
  int top = 0;
  const double root_entry = boxEntry(nodes_[0].box, origin, inv_d, min_distance, best);
  if (std::isinf(root_entry)) return std::nullopt;
  stack[top++] = {0, root_entry};
  while (top > 0) {
    const auto [index, entry] = stack[--top];
    if (entry > best) continue;
    const Node& node = nodes_[index];
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        double t_hit = 0.0;
        if (hitTriangle(order_[i], origin, d, min_distance, best, t_hit) &&
            (t_hit < best || best_triangle < 0 || (t_hit == best && order_[i] < best_triangle))) {
          best = t_hit;
          best_triangle = order_[i];
        }
      }
      continue;
    }
    const double el = boxEntry(nodes_[node.left].box, origin, inv_d, min_distance, best);
    const double er = boxEntry(nodes_[node.right].box, origin, inv_d, min_distance, best);
    if (top + 2 > static_cast<int>(stack.size())) throw std::logic_error("MeshRayCaster: BVH stack overflow");
    // Push the farther first so that the nearer is popped first.
    if (el <= er) {
      if (!std::isinf(er)) stack[top++] = {node.right, er};
      if (!std::isinf(el)) stack[top++] = {node.left, el};
    } else {
      if (!std::isinf(el)) stack[top++] = {node.left, el};
      if (!std::isinf(er)) stack[top++] = {node.right, er};
    }
  }
  if (best_triangle < 0) return std::nullopt;
  return makeHit(mesh_, best_triangle, best, origin, d);
}

std::optional<RayHit> MeshRayCaster::intersectBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                         double max_distance, double min_distance) const {
  Eigen::Vector3d d;
  checkRay(origin, direction, d);
  double best = max_distance;
  int best_triangle = -1;
  for (int t = 0; t < static_cast<int>(mesh_.triangles.size()); ++t) {
    double t_hit = 0.0;
    if (hitTriangle(t, origin, d, min_distance, best, t_hit) &&
        (t_hit < best || best_triangle < 0 || (t_hit == best && t < best_triangle))) {
      best = t_hit;
      best_triangle = t;
    }
  }
  if (best_triangle < 0) return std::nullopt;
  return makeHit(mesh_, best_triangle, best, origin, d);
}

}  // namespace dualpick::objects
