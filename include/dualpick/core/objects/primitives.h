// Plain objects that belong to no category: a box or an upright cylinder, solid, resting on
// z = 0 with its axis through the origin; the clutter round the object to pick. Meshed and
// given mass like the families' instances. Pure function; thread-safe.
#pragma once

#include <Eigen/Core>
#include <string>

#include "dualpick/core/objects/object_instance.h"

namespace dualpick::objects {

enum class PrimitiveShape { kBox, kCylinder };

// `size`: a box's full extents (x, y, z); a cylinder's diameter (x) and height (z), y unused.
// Category "primitive". Throws std::invalid_argument for a size below 1 cm or a non-positive
// density.
ObjectInstance primitiveObject(const std::string& name, PrimitiveShape shape, const Eigen::Vector3d& size,
                               double density, double mesh_cell = 0.004);

// The circle on the table that the instance's surface stays within (its own frame: the middle
// of its x-y bounds and the radius about it), for keeping objects apart.
struct Footprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};
Footprint footprintOf(const ObjectInstance& instance);

}  // namespace dualpick::objects
