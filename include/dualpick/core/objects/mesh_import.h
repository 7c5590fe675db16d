// Import of triangle meshes from files (OBJ, STL, PLY, DAE via assimp) into the canonical object
// frame: metres, z up, x forward, origin on the resting plane. Pure functions; thread-safe (each
// call owns its importer).
#pragma once

#include <optional>
#include <string>

#include "dualpick/core/objects/triangle_mesh.h"

namespace dualpick::objects {

struct MeshImportOptions {
  double scale = 1.0;              // metres per file unit (0.001 for a file in millimetres); > 0
  std::string up_axis = "z";       // the file's up direction ("x","y","z","-x","-y","-z"), becomes +z
  std::string forward_axis = "x";  // the file's direction that becomes +x; orthogonal to up_axis
  // File -> canonical rotation (a proper rotation matrix); when set it replaces up_axis and
  // forward_axis (shape::findFrame's, refined off the axes).
  std::optional<Eigen::Matrix3d> rotation;
  // Moves the origin to the bottom face of the bounding box, below the area centroid of the
  // surface (canonical frame: z up, origin on the resting plane). Otherwise the file's origin stays.
  bool centre_on_bottom = true;
  // Vertices closer than this (m, after scaling) are merged; 0 keeps exact duplicates only.
  double weld_tolerance = 1e-6;
};

// Reads every mesh of the file's scene, each moved by its node's transform, into one surface.
// DAE files keep their own frame (assimp's up-axis conversion is disabled; its <unit> scale is
// applied, so `scale` multiplies on top of it). Throws std::runtime_error naming the file when it
// is missing, unreadable or has no triangles, and std::invalid_argument naming the option when an
// axis name, the axes' combination or the scale is invalid.
TriangleMesh importMesh(const std::string& path, const MeshImportOptions& options = {});

// The PLY reader importMesh uses (ascii, binary little or big endian; polygons as fans), the
// file's own coordinates. Throws std::runtime_error naming the file on any malformed header or
// data (counts the data cannot hold, indices out of range, a short file).
TriangleMesh readPly(const std::string& path);

// The rotation taking file coordinates to canonical ones (up -> +z, forward -> +x). Throws
// std::invalid_argument naming the option and value.
Eigen::Matrix3d canonicalRotation(const std::string& up_axis, const std::string& forward_axis);

}  // namespace dualpick::objects
