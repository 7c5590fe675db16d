#include "dualpick/core/objects/ray_cast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

namespace dualpick::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kExactTol = 1e-12;   // m: planar hits are exact up to round-off
constexpr double kNormalTol = 1e-12;  // unit-normal components


// UV sphere of radius r about the origin, outward winding.
TriangleMesh sphereMesh(double r, int rings, int segments) {
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, r);
  for (int i = 1; i < rings; ++i) {
    const double th = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * kPi * j / segments;
      m.vertices.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th));
    }
  }
  m.vertices.emplace_back(0, 0, -r);
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto idx = [&](int ring, int seg) { return 1 + (ring - 1) * segments + (seg % segments); };
  for (int j = 0; j < segments; ++j) m.triangles.emplace_back(0, idx(1, j), idx(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.triangles.emplace_back(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1));
      m.triangles.emplace_back(idx(i, j), idx(i + 1, j + 1), idx(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) m.triangles.emplace_back(south, idx(rings - 1, j + 1), idx(rings - 1, j));
  return m;
}

TEST(RayTriangle, HitsInsideMissesOutsideAndRespectsTheRange) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const auto t = rayTriangle({0.25, 0.25, 2}, {0, 0, -1}, a, b, c, 0.0, 10.0);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2.0, kExactTol);
  // Two-sided: from below too.
  EXPECT_TRUE(rayTriangle({0.25, 0.25, -1}, {0, 0, 1}, a, b, c, 0.0, 10.0).has_value());
  EXPECT_FALSE(rayTriangle({0.75, 0.75, 2}, {0, 0, -1}, a, b, c, 0.0, 10.0).has_value());   // beyond the hypotenuse
  EXPECT_FALSE(rayTriangle({-0.1, 0.25, 2}, {0, 0, -1}, a, b, c, 0.0, 10.0).has_value());   // left of the edge
  EXPECT_FALSE(rayTriangle({0.25, 0.25, 2}, {0, 0, -1}, a, b, c, 0.0, 1.5).has_value());    // beyond max
  EXPECT_FALSE(rayTriangle({0.25, 0.25, 2}, {0, 0, 1}, a, b, c, 0.0, 10.0).has_value());    // behind the origin
  EXPECT_FALSE(rayTriangle({0.25, 0.25, 2}, {1, 0, 0}, a, b, c, 0.0, 10.0).has_value());    // parallel
}

TEST(MeshRayCaster, BoxFacesGiveClosedFormDistancesAndOutwardNormals) {
  const Eigen::Vector3d h(0.1, 0.2, 0.3), c(0.5, -0.2, 1.0);
  const MeshRayCaster caster(boxMesh(h, c));
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d dir = Eigen::Vector3d::Zero();
      dir[axis] = -sign;
      Eigen::Vector3d origin = c + Eigen::Vector3d(0.03, -0.05, 0.07);
      origin[axis] = c[axis] + sign * 2.0;
      const auto hit = caster.intersect(origin, 3.0 * dir);  // length is normalised away
      ASSERT_TRUE(hit.has_value()) << "axis " << axis << " sign " << sign;
      EXPECT_NEAR(hit->distance, 2.0 - h[axis], kExactTol);
      EXPECT_NEAR(hit->point[axis], c[axis] + sign * h[axis], kExactTol);
      Eigen::Vector3d expected_normal = Eigen::Vector3d::Zero();
      expected_normal[axis] = sign;
      EXPECT_LT((hit->normal - expected_normal).norm(), kNormalTol);
    }
  }
  // From inside: the far wall, still with its outward normal.
  const auto inside = caster.intersect(c, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(inside.has_value());
  EXPECT_NEAR(inside->distance, h.x(), kExactTol);
  EXPECT_GT(inside->normal.x(), 0.99);
}

TEST(MeshRayCaster, MissesReturnNothing) {
  const MeshRayCaster caster(boxMesh({0.1, 0.1, 0.1}));
  EXPECT_FALSE(caster.intersect({1, 0, 0}, {1, 0, 0}).has_value());         // pointing away
  EXPECT_FALSE(caster.intersect({1, 0.2, 0}, {-1, 0, 0}).has_value());      // passing beside
  EXPECT_FALSE(caster.intersect({1, 0, 0}, {-1, 0, 0}, 0.85).has_value());  // stops short (hit at 0.9)
  EXPECT_TRUE(caster.intersect({1, 0, 0}, {-1, 0, 0}, 0.95).has_value());
  EXPECT_FALSE(MeshRayCaster(TriangleMesh{}).intersect({0, 0, 0}, {1, 0, 0}).has_value());
}

TEST(MeshRayCaster, SphereHitsMatchTheAnalyticSphereWithinTheTessellationError) {
  constexpr double kRadius = 0.3;
  constexpr int kRings = 64, kSegments = 128;
  // The inscribed mesh lies between r cos(max half-angle of a facet) and r.
  constexpr double kChordTol = kRadius * (1.0 - 0.9985);  // cos(pi/64 * ~1.1)
  constexpr double kNormalAngleTol = 0.05;                 // rad, facet normal vs radial
  const MeshRayCaster caster(sphereMesh(kRadius, kRings, kSegments));
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d u = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d origin = 2.0 * u;
    const auto hit = caster.intersect(origin, -u);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance, 2.0 - kRadius, kChordTol);
    EXPECT_NEAR(hit->point.norm(), kRadius, kChordTol);
    EXPECT_GT(hit->normal.dot(u), std::cos(kNormalAngleTol));
  }
  // A ray that passes at 1.01 r from the centre misses; one at 0.9 r hits at the chord.
  EXPECT_FALSE(caster.intersect({-2, 1.01 * kRadius, 0}, {1, 0, 0}).has_value());
  const auto chord = caster.intersect({-2, 0.9 * kRadius, 0}, {1, 0, 0});
  ASSERT_TRUE(chord.has_value());
  EXPECT_NEAR(chord->distance, 2.0 - kRadius * std::sqrt(1 - 0.81), 5 * kChordTol);
}

TEST(MeshRayCaster, BvhEqualsBruteForceOnRandomRaysThroughATriangleSoup) {
  constexpr int kTriangles = 2000, kRays = 1000;
  constexpr double kAgreeTol = 1e-12;
  std::mt19937 rng(2018);
  std::uniform_real_distribution<double> box(-1.0, 1.0), small(-0.1, 0.1);
  TriangleMesh soup;
  for (int t = 0; t < kTriangles; ++t) {
    const Eigen::Vector3d c(box(rng), box(rng), box(rng));
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(c + Eigen::Vector3d(small(rng), small(rng), small(rng)));
    soup.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  }
  const MeshRayCaster caster(soup, 4);
  EXPECT_GT(caster.nodeCount(), kTriangles / 4);
  EXPECT_LE(caster.depth(), 16);  // median split: about log2(2000 / 4) + 1
  std::normal_distribution<double> g(0.0, 1.0);
  int hits = 0;
  for (int i = 0; i < kRays; ++i) {
    const Eigen::Vector3d origin(1.5 * box(rng), 1.5 * box(rng), 1.5 * box(rng));
    Eigen::Vector3d dir(g(rng), g(rng), g(rng));
    if (i % 10 == 0) dir = Eigen::Vector3d::Unit(i % 3);  // axis-parallel rays: zero components
    const auto a = caster.intersect(origin, dir);
    const auto b = caster.intersectBruteForce(origin, dir);
    ASSERT_EQ(a.has_value(), b.has_value()) << "ray " << i;
    if (!a) continue;
    ++hits;
    EXPECT_NEAR(a->distance, b->distance, kAgreeTol) << "ray " << i;
    EXPECT_LT((a->point - b->point).norm(), kAgreeTol);
  }
  EXPECT_GT(hits, kRays / 10);  // the test exercises hits, not only misses
  EXPECT_LT(hits, kRays);
}

TEST(MeshRayCaster, ConcurrentQueriesAgreeWithSerialOnes) {
  const MeshRayCaster caster(sphereMesh(0.5, 32, 64));
  auto run = [&](std::vector<double>& out) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 0; i < 2000; ++i) {
      const auto hit = caster.intersect({g(rng), g(rng), 2.0}, {0.2 * g(rng), 0.2 * g(rng), -1});
      out.push_back(hit ? hit->distance : -1.0);
    }
  };
  std::vector<double> serial, t1, t2;
  run(serial);
  std::thread a([&] { run(t1); }), b([&] { run(t2); });
  a.join();
  b.join();
  EXPECT_EQ(serial, t1);
  EXPECT_EQ(serial, t2);
}

TEST(MeshRayCaster, BadInputsThrowNamingThem) {
  const MeshRayCaster caster(boxMesh({0.1, 0.1, 0.1}));
  try {
    caster.intersect({0, 0, 1}, {0, 0, 0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("direction"), std::string::npos);
  }
  try {
    caster.intersect({NAN, 0, 1}, {0, 0, 1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("origin"), std::string::npos);
  }
  TriangleMesh bad = boxMesh({0.1, 0.1, 0.1});
  bad.triangles.emplace_back(0, 1, 99);
  EXPECT_THROW(MeshRayCaster{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::objects
