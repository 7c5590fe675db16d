// Signed distance fields (negative inside) for building closed object surfaces from parts, and
// their meshing. Fields are immutable values; evaluation is thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "dualpick/core/objects/triangle_mesh.h"

namespace dualpick::objects::sdf {

// Approximately 1-Lipschitz distance (exact for spheres, capsules, tubes, boxes; within ~10 %
// for tapered ellipses and inside smooth blends); the sign and the zero set are exact.
using Field = std::function<double(const Eigen::Vector3d&)>;

Field sphere(const Eigen::Vector3d& centre, double radius);
// Segment a-b swept by a sphere of `radius`.
Field capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
// Polyline swept by a sphere of radius `radius` (handles, spouts).
Field tube(const std::vector<Eigen::Vector3d>& points, double radius);
// Box centred at `T_world_box` with half extents, edges rounded by `rounding` (inside the box).
Field roundedBox(const Eigen::Isometry3d& T_world_box, const Eigen::Vector3d& half_extents, double rounding);
// Solid of revolution about z from z0 to z1 whose cross-section is an ellipse with semi-axes
// (rx(t), ry(t)) linear in t in [0, 1] between the bottom and the top, edges rounded by `rounding`.
Field taperedEllipticCylinder(double z0, double z1, const Eigen::Vector2d& bottom_radii, const Eigen::Vector2d& top_radii,
                              double rounding, const Eigen::Isometry3d& T_world_axis = Eigen::Isometry3d::Identity());
// Cylinder of `radius` between centres a and b (flat ends).
Field cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);

Field unite(const Field& a, const Field& b);
// Polynomial smooth minimum with blend radius k (fillets between parts).
Field smoothUnite(const Field& a, const Field& b, double k);
Field subtract(const Field& a, const Field& b);
Field intersect(const Field& a, const Field& b);
// Hollow shell of the given wall thickness inside the surface of `a`.
Field shell(const Field& a, double thickness);

// Closed, consistently oriented surface of {f < 0} inside `bounds` (which must contain it with
// a margin), by marching tetrahedra on a grid of `cell` edge length, centred on the bounds
// (it may reach one cell beyond them). Deterministic.
TriangleMesh mesh(const Field& f, const Eigen::AlignedBox3d& bounds, double cell);

}  // namespace dualpick::objects::sdf
