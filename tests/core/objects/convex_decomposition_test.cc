// Convex hulls, HACD decomposition and the coverage measures on shapes with known answers.
#include "dualpick/core/objects/convex_decomposition.h"

#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <map>
#include <stdexcept>
#include <tuple>

namespace dualpick::objects {
namespace {

constexpr double kExact = 1e-9;            // m, m^3: closed-form quantities
constexpr double kLCoverage = 0.002;       // m: an L of 1 cm voxels is covered to 2 mm
constexpr double kExcessRatio = 0.5;       // parts' excess volume below half the single hull's
constexpr int kSamples = 4000;
constexpr unsigned kSeed = 7;

// The closed surface of the union of occupied cubes of edge `h` on an n^3 grid: every cube face
// between an occupied and an empty cell becomes two outward triangles; vertices shared.
TriangleMesh voxelSurface(int n, double h, const std::function<bool(int, int, int)>& occupied) {
  auto occ = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < n && j < n && k < n && occupied(i, j, k);
  };
  TriangleMesh mesh;
  std::map<std::tuple<int, int, int>, int> index;
  auto vertex = [&](int i, int j, int k) {
    const auto key = std::make_tuple(i, j, k);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    mesh.vertices.emplace_back(h * i, h * j, h * k);
    return index[key] = static_cast<int>(mesh.vertices.size()) - 1;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        if (!occ(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int sign : {-1, 1}) {
            int c[3] = {i, j, k};
            c[axis] += sign;
            if (occ(c[0], c[1], c[2])) continue;
            // The face's four corners, counter-clockwise seen from outside.
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            int base[3] = {i, j, k};
            if (sign > 0) base[axis] += 1;
            int q[4][3];
            for (int m = 0; m < 4; ++m) {
              for (int d = 0; d < 3; ++d) q[m][d] = base[d];
            }
            q[1][u] += 1;
            q[2][u] += 1;
            q[2][v] += 1;
            q[3][v] += 1;
            int id[4];
            for (int m = 0; m < 4; ++m) id[m] = vertex(q[m][0], q[m][1], q[m][2]);
            if (sign > 0) {
              mesh.triangles.emplace_back(id[0], id[1], id[2]);
              mesh.triangles.emplace_back(id[0], id[2], id[3]);
            } else {
              mesh.triangles.emplace_back(id[0], id[2], id[1]);
              mesh.triangles.emplace_back(id[0], id[3], id[2]);
            }
          }
      }
  return mesh;
}

// An L in the x-z plane: 8 x 2 x 8 cm, arms 3 cm thick.
TriangleMesh lShape() {
  return voxelSurface(8, 0.01, [](int i, int j, int k) { return j < 2 && (i < 3 || k < 3); });
}

TriangleMesh cube(int n, double h) {
  return voxelSurface(n, h, [](int, int, int) { return true; });
}

TEST(ConvexHullTest, UnitCubeHasSixFacesAndExactDistances) {
  const TriangleMesh c = cube(1, 1.0);
  const ConvexHull hull = convexHull(c.vertices);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_EQ(hull.planes.size(), 12u);
  EXPECT_NEAR(hull.volume(), 1.0, kExact);
  EXPECT_NEAR(massProperties(hull.mesh()).volume, 1.0, kExact);  // outward winding
  EXPECT_EQ(hull.distance(Eigen::Vector3d(0.5, 0.5, 0.5)), 0.0);
  EXPECT_NEAR(hull.planeDistance(Eigen::Vector3d(0.5, 0.5, 0.5)), -0.5, kExact);
  EXPECT_NEAR(hull.distance(Eigen::Vector3d(2.5, 0.5, 0.5)), 1.5, kExact);          // face
  EXPECT_NEAR(hull.distance(Eigen::Vector3d(2.0, 2.0, 0.5)), std::sqrt(2.0), kExact);  // edge
  EXPECT_NEAR(hull.distance(Eigen::Vector3d(-1, -1, -1)), std::sqrt(3.0), kExact);     // corner
  EXPECT_EQ(hullPlanes(c.vertices).size(), 12u);
}

TEST(ConvexHullTest, RejectsFlatAndTooFewPoints) {
  EXPECT_THROW(convexHull({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}),
               std::invalid_argument);
  EXPECT_THROW(convexHull({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                           Eigen::Vector3d(1, 1, 0)}),
               std::invalid_argument);
  // partHull thickens a flat part instead.
  ConvexPart flat{"flat", {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}};
  const ConvexHull thick = partHull(flat, 0.01);
  EXPECT_NEAR(thick.volume(), 0.5 * 0.01, kExact);
}

TEST(ConvexDecompositionTest, ConvexMeshIsCoveredByItsOwnHull) {
  const TriangleMesh c = cube(4, 0.02);
  const std::vector<ConvexPart> hull{{"hull", c.vertices}};
  EXPECT_LT(coverageDistance(c, hull, kSamples, kSeed), kExact);
  // A hull shrunk by 1 cm about the centre leaves the surface uncovered by about 1 cm.
  std::vector<ConvexPart> shrunk{{"shrunk", {}}};
  const Eigen::Vector3d centre(0.04, 0.04, 0.04);
  for (const auto& v : c.vertices) shrunk[0].points.push_back(centre + 0.75 * (v - centre));
  const double d = coverageDistance(c, shrunk, kSamples, kSeed);
  EXPECT_GT(d, 0.009);
  EXPECT_LT(d, 0.01 * std::sqrt(3.0) + kExact);
}

TEST(ConvexDecompositionTest, LShapeSplitsIntoPartsThatCoverItTightly) {
  const TriangleMesh l = lShape();
  ASSERT_TRUE(isClosedManifold(l));
  ASSERT_NEAR(massProperties(l).volume, (3 * 8 + 5 * 3) * 2 * 1e-6, kExact);
  const auto parts = decomposeConvex(l);
  EXPECT_GE(parts.size(), 2u);
  EXPECT_LE(parts.size(), 16u);
  EXPECT_LT(coverageDistance(l, parts, kSamples, kSeed), kLCoverage);

  ConvexDecompositionOptions one;
  one.max_parts = 1;
  const auto single = decomposeConvex(l, one);
  ASSERT_EQ(single.size(), 1u);
  const double single_excess = excessVolume(l, single);
  // The L's hull adds the 5 x 5 cm triangle between the arms, 2 cm deep: 25 cm^3.
  EXPECT_NEAR(single_excess, 25e-6, 2e-6);
  const double excess = excessVolume(l, parts);
  EXPECT_LT(excess, kExcessRatio * single_excess) << parts.size() << " parts";
  std::cout << "L shape: " << parts.size() << " parts, coverage " << 1e3 * coverageDistance(l, parts, kSamples, kSeed)
            << " mm, excess " << excess * 1e6 << " cm^3 (single hull " << single_excess * 1e6 << " cm^3)\n";
}

TEST(ConvexDecompositionTest, IsDeterministic) {
  const TriangleMesh l = lShape();
  const auto a = decomposeConvex(l), b = decomposeConvex(l);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].name, b[k].name);
    ASSERT_EQ(a[k].points.size(), b[k].points.size());
    for (size_t i = 0; i < a[k].points.size(); ++i) EXPECT_EQ(a[k].points[i], b[k].points[i]);
  }
}

TEST(ConvexDecompositionTest, RespectsMaxParts) {
  ConvexDecompositionOptions options;
  options.max_parts = 2;
  options.concavity = 0.0;  // HACD alone would keep many clusters
  const auto parts = decomposeConvex(lShape(), options);
  EXPECT_LE(parts.size(), 2u);
  EXPECT_GE(parts.size(), 1u);
}

TEST(ConvexDecompositionTest, MassFromPartsOfTwoDisjointCubes) {
  const TriangleMesh c = cube(1, 0.1);
  ConvexPart a{"a", c.vertices}, b{"b", {}};
  for (const auto& v : c.vertices) b.points.push_back(v + Eigen::Vector3d(0.3, 0, 0));
  const MassProperties m = massFromParts({a, b});
  EXPECT_NEAR(m.volume, 2e-3, kExact);
  EXPECT_TRUE(m.centroid.isApprox(Eigen::Vector3d(0.2, 0.05, 0.05), 1e-9));
  // Each cube: V a^2 / 6 about its centre; parallel axis V d^2 for the y and z axes.
  const double own = 1e-3 * 0.01 / 6.0, shift = 1e-3 * 0.15 * 0.15;
  EXPECT_NEAR(m.inertia_unit(0, 0), 2 * own, 1e-12);
  EXPECT_NEAR(m.inertia_unit(1, 1), 2 * (own + shift), 1e-12);
  EXPECT_NEAR(m.inertia_unit(2, 2), 2 * (own + shift), 1e-12);
  EXPECT_NEAR(m.inertia_unit(0, 1), 0.0, 1e-12);
}

TEST(ConvexDecompositionTest, RejectsBadInput) {
  EXPECT_THROW(decomposeConvex(TriangleMesh{}), std::invalid_argument);
  ConvexDecompositionOptions bad;
  bad.max_parts = 0;
  try {
    decomposeConvex(lShape(), bad);
    FAIL() << "max_parts = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_parts"), std::string::npos) << e.what();
  }
  EXPECT_THROW(coverageDistance(lShape(), {}, 10, 1), std::invalid_argument);
  EXPECT_THROW(massFromParts({}), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::objects
