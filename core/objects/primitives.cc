#include "dualpick/core/objects/primitives.h"

#include <algorithm>
#include <stdexcept>

#include "instance_builder.h"

namespace dualpick::objects {

ObjectInstance primitiveObject(const std::string& name, PrimitiveShape shape, const Eigen::Vector3d& size,
                               double density, double mesh_cell) {
  constexpr double kMinSize = 0.01, kRounding = 0.003;
  const bool box = shape == PrimitiveShape::kBox;
  if (!(size.x() >= kMinSize && size.z() >= kMinSize && (!box || size.y() >= kMinSize)))
    throw std::invalid_argument("primitive '" + name + "': every extent must be at least 1 cm");
  if (!(density > 0.0)) throw std::invalid_argument("primitive '" + name + "': density must be positive");
  detail::PartBuilder parts(0.0);
  if (box) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().z() = 0.5 * size.z();
    parts.box("body", T, 0.5 * size, kRounding);
  } else {
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(0.5 * size.x());
    parts.taperedBody("body", 0.0, size.z(), r, r, kRounding);
  }
  ObjectInstance o;
  o.name = name;
  o.category = "primitive";
  o.parameters = {{"size_x", size.x()}, {"size_y", box ? size.y() : size.x()}, {"size_z", size.z()}};
  detail::finishInstance(o, parts, density, 0.0, mesh_cell);
  return o;
}

Footprint footprintOf(const ObjectInstance& o) {
  Footprint f;
  if (o.surface.vertices.empty()) return f;
  Eigen::Vector2d lo = o.surface.vertices.front().head<2>(), hi = lo;
  for (const auto& v : o.surface.vertices) lo = lo.cwiseMin(v.head<2>()), hi = hi.cwiseMax(v.head<2>());
  f.centre = 0.5 * (lo + hi);
  for (const auto& v : o.surface.vertices) f.radius = std::max(f.radius, (v.head<2>() - f.centre).norm());
  return f;
}

}  // namespace dualpick::objects
