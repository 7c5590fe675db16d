// Convex hulls (qhull) and approximate convex decomposition (Bullet's HACD) of triangle meshes
// into the ConvexPart collision model, and measures of how well a collision model covers a
// surface. Pure functions; thread-safe (every call owns its qhull and HACD state).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/core/objects/triangle_mesh.h"

namespace dualpick::objects {

// The convex hull of a point set: its vertices, outward triangles and facet planes.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // into vertices, counter-clockwise seen from outside
  // One per triangle: (n, d) with unit outward n; n.p + d <= 0 for p inside.
  std::vector<Eigen::Vector4d> planes;

  TriangleMesh mesh() const { return TriangleMesh{vertices, triangles}; }
  double volume() const;
  // max over planes of n.p + d: negative inside (minus the depth), a lower bound of the
  // distance outside.
  double planeDistance(const Eigen::Vector3d& p) const;
  // Euclidean distance from p to the solid hull: 0 inside, exact outside.
  double distance(const Eigen::Vector3d& p) const;
};

// Throws std::invalid_argument when there are fewer than 4 points or they are (nearly) coplanar.
ConvexHull convexHull(const std::vector<Eigen::Vector3d>& points);
// The facet planes of the hull of `points` (see ConvexHull::planes).
std::vector<Eigen::Vector4d> hullPlanes(const std::vector<Eigen::Vector3d>& points);
// The convex hull of a part's points, thickened to `min_thickness` (m) along any direction in
// which the points are flatter than that (HACD may return a flat cluster of an open surface).
ConvexHull partHull(const ConvexPart& part, double min_thickness = 0.002);

struct ConvexDecompositionOptions {
  // Upper bound on the number of parts. HACD first merges triangle clusters while every merged
  // cluster stays within `concavity`; if more than max_parts remain, it is run again merging
  // down to exactly max_parts regardless of concavity.
  int max_parts = 16;
  // m, absolute (not relative to the object's size): HACD's concavity of a cluster, the largest
  // distance from the cluster's surface points to its convex hull's boundary measured along
  // the surface normal. Merging stops when the cheapest merge would exceed it.
  double concavity = 0.002;
  // HACD simplifies each part's hull to at most this many vertices (volume-preserving choice;
  // see cover_vertices).
  int max_vertices_per_part = 64;
  // m: disconnected pieces of the surface (meshes are often several shells) closer than this
  // get graph edges, so they can merge into one part.
  double connect_distance = 0.01;
  // HACD's cost weights: compactness (perimeter^2 / area) and volume of a merge.
  double compacity_weight = 1e-4;
  double volume_weight = 0.0;
  // HACD adds points on faces and along normals for a better concavity estimate on thin parts.
  bool add_face_points = true;
  bool add_extra_distance_points = true;
  // m: when > 0, vertices closer than this are welded before HACD (vertex clustering), which
  // bounds the time on dense meshes; the surface moves by up to this distance.
  double simplify_tolerance = 0.0;
  // When the mesh has more triangles than this (0: no limit), the weld tolerance grows from
  // max(simplify_tolerance, extent / 1000) by factors of 1.5 until it has at most this many:
  // HACD's time grows quickly with the triangle count.
  int max_triangles = 3000;
  // After HACD, every vertex of the input mesh outside all hulls (by more than 1e-6 m) is added
  // to the part whose hull is nearest, so the model covers every vertex (parts may then exceed
  // max_vertices_per_part).
  bool cover_vertices = true;
  // m: flat parts are thickened to this (see partHull).
  double min_thickness = 0.002;
};

// Parts named "part_00", "part_01", ...; each part's points are its hull's vertices.
// Deterministic for equal inputs. Throws std::invalid_argument for bad options or an empty mesh
// and std::runtime_error when HACD fails or yields no part.
std::vector<ConvexPart> decomposeConvex(const TriangleMesh& mesh, const ConvexDecompositionOptions& options = {});

// One-sided distance from the surface to the collision model: the largest, over `samples`
// surface points drawn uniformly by area from `seed`, of the distance to the union of the
// parts' hulls (0 for a point inside any hull). Throws std::invalid_argument when parts is empty
// or samples < 1.
double coverageDistance(const TriangleMesh& surface, const std::vector<ConvexPart>& parts, int samples,
                        unsigned seed);

// Unit-density mass properties of the solid union of the parts' hulls, approximated by the sum
// of the hulls (overlaps count twice: volume and inertia are over-estimated by the overlapping
// volume, the centroid shifts towards overlaps). For imported meshes that are not closed, where
// massProperties(surface) is meaningless.
MassProperties massFromParts(const std::vector<ConvexPart>& parts, double min_thickness = 0.002);

// Sum of the parts' hull volumes minus the volume of the closed `surface` (m^3): how much the
// collision model adds to the object (>= 0 for a covering model when hulls do not overlap).
double excessVolume(const TriangleMesh& surface, const std::vector<ConvexPart>& parts);

}  // namespace dualpick::objects
