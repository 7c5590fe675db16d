// MeshRayCaster: nearest ray-triangle intersection over a TriangleMesh, accelerated by a
// bounding-volume hierarchy (median split on the longest axis, built once in the constructor).
// Owns a copy of the mesh; const queries are thread-safe (no shared mutable state).
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <vector>

#include "dualpick/core/objects/triangle_mesh.h"

namespace dualpick::objects {

struct RayHit {
  double distance = 0.0;                            // m along the unit ray direction
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // origin + distance * direction
  int triangle = -1;                                // index into mesh.triangles
  // Unit geometric normal of the triangle from its winding (outward for an outward mesh),
  // whichever side the ray came from.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

class MeshRayCaster {
 public:
  // Throws std::invalid_argument naming `mesh` when a triangle indexes a missing vertex.
  explicit MeshRayCaster(TriangleMesh mesh, int max_leaf_triangles = 4);

  // Nearest hit with distance in (min_distance, max_distance] along `direction` (any non-zero
  // length; it is normalised). Triangles are two-sided. Throws std::invalid_argument naming
  // `direction` when it is zero or not finite, `origin` when it is not finite.
  std::optional<RayHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                  double max_distance = std::numeric_limits<double>::infinity(),
                                  double min_distance = 0.0) const;
  // The same query testing every triangle (reference for tests).
  std::optional<RayHit> intersectBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                            double max_distance = std::numeric_limits<double>::infinity(),
                                            double min_distance = 0.0) const;

  const TriangleMesh& mesh() const { return mesh_; }
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  int depth() const { return depth_; }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children (inner node) or -1 (leaf)
    int first = 0, count = 0;   // leaf: range in order_
  };
  int build(int first, int count, int level, int max_leaf);
  bool hitTriangle(int t, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
                   double& t_hit) const;

  TriangleMesh mesh_;
  std::vector<int> order_;  // triangle indices, leaves index ranges of it
  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> centroids_;
  int depth_ = 0;
};

// Möller–Trumbore ray-triangle test (two-sided). Returns the ray parameter t (hit point
// o + t d) when the ray meets the triangle with t in (t_min, t_max], nothing otherwise.
std::optional<double> rayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c, double t_min, double t_max);

}  // namespace dualpick::objects
