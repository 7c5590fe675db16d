// Training point clouds of object meshes as in the RA-L shape-space paper: ray casting from
// viewpoints on a tessellated sphere, then a voxel-grid down-sampling; and PCD file I/O.
// Pure functions of their inputs (deterministic, thread-safe); PCL stays inside the .cc.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualpick/core/objects/triangle_mesh.h"

namespace dualpick::objects {

// Vertices of an icosahedron subdivided `subdivisions` times (0..6: 12, 42, 162, 642, ...
// = 10 * 4^s + 2 points), projected onto the sphere of `radius` about `centre`. Fixed order.
// Throws std::invalid_argument naming `subdivisions` / `radius` / `centre` when out of range.
std::vector<Eigen::Vector3d> icosphereViewpoints(int subdivisions, double radius, const Eigen::Vector3d& centre);

struct FullCloudOptions {
  int subdivisions = 1;  // icosphere level of the viewpoints: 1 -> 42 views
  double distance = 1.0;  // m, viewpoint distance from the mesh's bounding-box centre
  int image_size = 160;   // rays per view: image_size^2 (square pinhole image)
  double fov_deg = 40.0;  // full field of view of the square image
  double voxel = 0.005;   // m, voxel-grid leaf (the RA-L clouds have 4-8 mm spacing)
};

// The first hits of every pixel ray of every view (pinhole cameras at the icosphere viewpoints,
// looking at the bounding-box centre), down-sampled by a voxel grid (one centroid per occupied
// voxel of leaf `voxel`, grid anchored at the origin). Deterministic. Throws
// std::invalid_argument naming the option out of range, naming `mesh` when it is empty, and
// naming `distance` / `fov_deg` when the mesh's bounding sphere does not fit in every view.
std::vector<Eigen::Vector3d> fullCloud(const TriangleMesh& mesh, const FullCloudOptions& options = {});

// Same, before the voxel grid (the raw ray hits, view by view).
std::vector<Eigen::Vector3d> rayCastViews(const TriangleMesh& mesh, const FullCloudOptions& options = {});

// Voxel-grid down-sampling (PCL's VoxelGrid: centroid of each occupied voxel). Throws
// std::invalid_argument naming `leaf` when it is not positive or too small for the extent.
std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points, double leaf);

// PCD files (x y z, float, binary). writePcd writes PATH.tmp and renames; both throw
// std::runtime_error naming the path on failure (missing file, no x/y/z fields, I/O error).
// readPcd skips non-finite points (organised clouds).
void writePcd(const std::string& path, const std::vector<Eigen::Vector3d>& points);
std::vector<Eigen::Vector3d> readPcd(const std::string& path);

}  // namespace dualpick::objects
