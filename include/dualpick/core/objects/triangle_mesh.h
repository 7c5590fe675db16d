// TriangleMesh: an indexed triangle surface in metres, outward (counter-clockwise) winding, and
// the geometry the object stage needs of it. A plain value; functions are pure and thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace dualpick::objects {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices, counter-clockwise seen from outside

  bool empty() const { return triangles.empty(); }
  Eigen::AlignedBox3d bounds() const;
  double area() const;
};

// Volume, centroid and inertia of the solid a closed mesh bounds, for unit density
// (multiply inertia by the density for kg m^2). Exact for closed, consistently oriented meshes.
struct MassProperties {
  double volume = 0.0;                                    // m^3
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();     // m
  Eigen::Matrix3d inertia_unit = Eigen::Matrix3d::Zero();  // m^5: about the centroid, mesh axes
};
MassProperties massProperties(const TriangleMesh& mesh);

// True when every edge is shared by exactly two triangles, traversed in opposite directions
// (a closed, consistently oriented 2-manifold), and no triangle is degenerate.
bool isClosedManifold(const TriangleMesh& mesh);
// Number of connected components (by shared vertices).
int connectedComponents(const TriangleMesh& mesh);

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& T);
// A closed box of the given half extents centred at `centre`, outward winding (12 triangles).
TriangleMesh boxMesh(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());
// Merges vertices closer than `tolerance` and drops triangles that collapse.
TriangleMesh welded(const TriangleMesh& mesh, double tolerance);
TriangleMesh concatenated(const std::vector<TriangleMesh>& meshes);

// Unsigned distance from p to the surface.
double distanceToSurface(const TriangleMesh& mesh, const Eigen::Vector3d& p);
// `count` points on the surface, uniform by area, from `seed` (deterministic).
std::vector<Eigen::Vector3d> sampleSurface(const TriangleMesh& mesh, int count, unsigned seed);

// Writers produce byte-identical files for identical meshes; they write PATH.tmp and rename, and
// throw std::runtime_error naming the path on failure.
void writeObj(const std::string& path, const TriangleMesh& mesh);
void writeStlBinary(const std::string& path, const TriangleMesh& mesh);

}  // namespace dualpick::objects
