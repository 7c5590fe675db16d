// MJCF of an object instance for the MuJoCo world: a free body with explicit inertia, its
// surface as a visual-only mesh and its convex parts as colliding meshes (MuJoCo collides the
// convex hull of a mesh), meshes written inline. Pure functions; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "dualpick/core/objects/object_instance.h"

namespace dualpick::sim {

struct ObjectMjcfOptions {
  std::string friction = "1.0 0.02 0.0001";  // sliding, torsional, rolling
  int condim = 4;
  std::string rgba = "0.85 0.45 0.15 1";       // the visual surface
  std::string collision_rgba = "0.2 0.6 0.9 0.4";
  int visual_group = 1;
  int collision_group = 3;                      // hidden by default in MuJoCo's viewer
  bool visual = true;                           // emit the surface mesh at all
  // Flat convex parts are thickened to this (m) so that MuJoCo's hull has a volume.
  double min_part_thickness = 0.002;
};

// MJCF fragments: `assets` goes inside <asset>, `body` inside <worldbody>.
struct ObjectMjcf {
  std::string assets;
  std::string body;
};

// Every name (body, joint, meshes, geoms) is prefixed by `body_name` + "_". Throws
// std::invalid_argument naming the instance when it has no collision parts, a non-positive
// mass or an inertia that is not positive definite, or a bad body name.
ObjectMjcf objectMjcf(const objects::ObjectInstance& instance, const std::string& body_name,
                      const Eigen::Isometry3d& T_world_object, const ObjectMjcfOptions& options = {});

// A complete model: a floor plane at z = 0 and the object resting on it (its lowest collision
// point at z = 0), body name "object". For validity checks and for writing to disk.
std::string standaloneMjcf(const objects::ObjectInstance& instance, const ObjectMjcfOptions& options = {});

// The lowest z of the instance's collision parts in its own frame (m); throws when it has none.
double lowestCollisionPoint(const objects::ObjectInstance& instance);

}  // namespace dualpick::sim
