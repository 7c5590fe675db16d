#include "dualpick/core/objects/primitives.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace dualpick::objects {
namespace {

constexpr double kDensity = 400.0;
constexpr double kMassTol = 0.06;   // relative: the rounded edges and the mesh's cells
constexpr double kExtentTol = 0.005;  // m: a mesh cell

TEST(Primitives, ABoxRestsOnItsBaseWithItsMass) {
  const Eigen::Vector3d size(0.08, 0.05, 0.12);
  const ObjectInstance o = primitiveObject("box_0", PrimitiveShape::kBox, size, kDensity);
  EXPECT_EQ(o.category, "primitive");
  const Eigen::AlignedBox3d b = o.surface.bounds();
  EXPECT_NEAR(b.min().z(), 0.0, kExtentTol);
  EXPECT_NEAR(b.max().z(), size.z(), kExtentTol);
  EXPECT_NEAR(b.sizes().x(), size.x(), kExtentTol);
  EXPECT_NEAR(b.sizes().y(), size.y(), kExtentTol);
  EXPECT_NEAR(o.mass, kDensity * size.prod(), kMassTol * kDensity * size.prod());
  EXPECT_NEAR(o.com.z(), 0.5 * size.z(), kExtentTol);
  ASSERT_EQ(o.collision.size(), 1u);
}

TEST(Primitives, ACylinderStandsUpright) {
  const ObjectInstance o = primitiveObject("can_0", PrimitiveShape::kCylinder, Eigen::Vector3d(0.06, 0.0, 0.15), kDensity);
  const Eigen::AlignedBox3d b = o.surface.bounds();
  EXPECT_NEAR(b.sizes().x(), 0.06, kExtentTol);
  EXPECT_NEAR(b.sizes().y(), 0.06, kExtentTol);
  EXPECT_NEAR(b.max().z(), 0.15, kExtentTol);
  const double volume = 3.14159265358979 * 0.03 * 0.03 * 0.15;
  EXPECT_NEAR(o.mass, kDensity * volume, kMassTol * kDensity * volume);
}

TEST(Primitives, BadSizesAndDensitiesAreRefused) {
  EXPECT_THROW(primitiveObject("b", PrimitiveShape::kBox, Eigen::Vector3d(0.08, 0.005, 0.1), kDensity), std::invalid_argument);
  EXPECT_NO_THROW(primitiveObject("c", PrimitiveShape::kCylinder, Eigen::Vector3d(0.05, 0.0, 0.1), kDensity));
  EXPECT_THROW(primitiveObject("c", PrimitiveShape::kCylinder, Eigen::Vector3d(0.05, 0.0, 0.1), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::objects
