#include "dualpick/core/objects/sdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace dualpick::objects::sdf {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCell = 0.004;      // [m] grid of most tests
constexpr double kFieldTol = 1e-12;  // exact field values [m]
// The brief's bound: every vertex within half a cell of the zero set (|f| < cell / 2).
constexpr double kHalfCell = 0.5;
// Tighter bound for smooth exact distance fields: linear interpolation along a grid edge of
// length up to sqrt(3) cell across a surface of curvature radius r errs by at most about
// (sqrt(3) cell)^2 / (8 r); this factor is the safety margin on it.
constexpr double kInterpolationSafety = 1.5;
double zeroSetTol(double cell, double radius) { return kInterpolationSafety * 3.0 * cell * cell / (8.0 * radius); }
constexpr unsigned kSeed = 77;
constexpr int kLipschitzPairs = 2000;
// The tapered elliptic field may over-estimate distance by a small factor (the brief allows it):
// its z slope is not exactly bounded for strongly different tapers of the two semi-axes.
constexpr double kLipschitzFactor = 1.1;

// Relative volume error of marching tetrahedra, ~ (cell / feature radius)^2 times this factor.
constexpr double kVolumeErrorFactor = 1.0;
double volumeTol(double cell, double radius) { return kVolumeErrorFactor * (cell / radius) * (cell / radius); }

Eigen::AlignedBox3d box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { return Eigen::AlignedBox3d(lo, hi); }
Eigen::AlignedBox3d cubeAround(double half) {
  return box(Eigen::Vector3d::Constant(-half), Eigen::Vector3d::Constant(half));
}

// Checks shared by every meshed shape.
void expectGoodSurface(const TriangleMesh& m, const Field& f, double cell, int components, double zero_tol) {
  ASSERT_FALSE(m.empty());
  EXPECT_TRUE(isClosedManifold(m));
  EXPECT_EQ(connectedComponents(m), components);
  double worst = 0.0;
  for (const Eigen::Vector3d& v : m.vertices) worst = std::max(worst, std::abs(f(v)));
  EXPECT_LT(worst, zero_tol) << "largest |f(vertex)|";
  EXPECT_LT(worst, kHalfCell * cell) << "brief's bound";
  EXPECT_GT(massProperties(m).volume, 0.0) << "outward orientation";
}

TEST(SdfFields, PrimitiveValues) {
  const Field s = sphere(Eigen::Vector3d(1, 0, 0), 0.5);
  EXPECT_NEAR(s(Eigen::Vector3d(1, 0, 0)), -0.5, kFieldTol);
  EXPECT_NEAR(s(Eigen::Vector3d(1, 2, 0)), 1.5, kFieldTol);

  const Field c = capsule(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), 0.1);
  EXPECT_NEAR(c(Eigen::Vector3d(0.3, 0, 0.5)), 0.2, kFieldTol);
  EXPECT_NEAR(c(Eigen::Vector3d(0, 0, 1.5)), 0.4, kFieldTol);
  EXPECT_NEAR(c(Eigen::Vector3d(0, 0, 0.5)), -0.1, kFieldTol);

  const Field t = tube({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0)}, 0.05);
  EXPECT_NEAR(t(Eigen::Vector3d(0.5, -0.2, 0)), 0.15, kFieldTol);
  EXPECT_NEAR(t(Eigen::Vector3d(1.3, 0.5, 0)), 0.25, kFieldTol);
  EXPECT_NEAR(t(Eigen::Vector3d(0.5, 0.5, 0)), 0.45, kFieldTol);

  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, 1);
  const Field b = roundedBox(T, Eigen::Vector3d(0.3, 0.1, 0.2), 0.05);
  // Box x axis along world y: the 0.3 half extent is along world y.
  EXPECT_NEAR(b(Eigen::Vector3d(0, 0.5, 1)), 0.2, kFieldTol);
  EXPECT_NEAR(b(Eigen::Vector3d(0.3, 0, 1)), 0.2, kFieldTol);
  EXPECT_NEAR(b(Eigen::Vector3d(0, 0, 1)), -0.1, kFieldTol);
  // Beyond a rounded corner: distance to the rounding sphere of the core corner.
  const Eigen::Vector3d core_corner(0.05, 0.25, 1.15);
  const Eigen::Vector3d p = core_corner + Eigen::Vector3d(1, 1, 1).normalized() * 0.25;
  EXPECT_NEAR(b(p), 0.2, kFieldTol);

  const Field cy = cylinder(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 2), 0.5);
  EXPECT_NEAR(cy(Eigen::Vector3d(0.8, 0, 1)), 0.3, kFieldTol);
  EXPECT_NEAR(cy(Eigen::Vector3d(0, 0.2, 2.4)), 0.4, kFieldTol);
  EXPECT_NEAR(cy(Eigen::Vector3d(0.8, 0, 2.4)), 0.5, kFieldTol);
  EXPECT_NEAR(cy(Eigen::Vector3d(0, 0, 1.9)), -0.1, kFieldTol);
}

TEST(SdfFields, Operators) {
  const Field a = sphere(Eigen::Vector3d(0, 0, 0), 1.0);
  const Field b = sphere(Eigen::Vector3d(1.5, 0, 0), 1.0);
  const Eigen::Vector3d p(0.75, 0, 0);
  EXPECT_NEAR(unite(a, b)(p), -0.25, kFieldTol);
  EXPECT_NEAR(intersect(a, b)(p), -0.25, kFieldTol);
  EXPECT_NEAR(subtract(a, b)(Eigen::Vector3d(-0.5, 0, 0)), -0.5, kFieldTol);
  EXPECT_NEAR(subtract(a, b)(p), 0.25, kFieldTol);
  // Smooth union: below the union where the fields are within k, equal to it elsewhere.
  const double k = 0.2;
  const Field su = smoothUnite(a, b, k);
  EXPECT_NEAR(su(p), -0.25 - 0.25 * k, kFieldTol);
  EXPECT_NEAR(su(Eigen::Vector3d(-0.5, 0, 0)), -0.5, kFieldTol);
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> u(-2.0, 3.0);
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    EXPECT_LE(su(q), std::min(a(q), b(q)) + kFieldTol);
    EXPECT_GE(su(q), std::min(a(q), b(q)) - 0.25 * k - kFieldTol);
  }
  const Field sh = shell(a, 0.1);
  EXPECT_NEAR(sh(Eigen::Vector3d(0.95, 0, 0)), -0.05, kFieldTol);
  EXPECT_NEAR(sh(Eigen::Vector3d(0.5, 0, 0)), 0.4, kFieldTol);
  EXPECT_NEAR(sh(Eigen::Vector3d(2, 0, 0)), 1.0, kFieldTol);
}

TEST(SdfFields, TaperedEllipticCylinderShapeAndLipschitz) {
  const Eigen::Vector2d bottom(0.06, 0.04), top(0.09, 0.05);
  const Field f = taperedEllipticCylinder(0.0, 0.2, bottom, top, 0.0);
  // Sign at points of the unrounded solid.
  EXPECT_LT(f(Eigen::Vector3d(0.0, 0.0, 0.1)), 0.0);
  EXPECT_LT(f(Eigen::Vector3d(0.059, 0.0, 0.001)), 0.0);
  EXPECT_GT(f(Eigen::Vector3d(0.061, 0.0, 0.001)), 0.0);
  EXPECT_LT(f(Eigen::Vector3d(0.0, 0.0499, 0.1999)), 0.0);
  EXPECT_GT(f(Eigen::Vector3d(0.0, 0.0, 0.201)), 0.0);
  EXPECT_GT(f(Eigen::Vector3d(0.0, 0.0, -0.001)), 0.0);
  EXPECT_NEAR(f(Eigen::Vector3d(0.0, 0.0, 0.25)), 0.05, kFieldTol);  // above the top cap
  EXPECT_NEAR(f(Eigen::Vector3d(0.0, 0.04, 0.0)), 0.0, kFieldTol);   // bottom rim along y

  // Never grows faster than distance (1-Lipschitz) near the object.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Field g = taperedEllipticCylinder(-0.1, 0.1, bottom, top, 0.01, T);
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  std::normal_distribution<double> step(0.0, 0.01);
  for (int n = 0; n < kLipschitzPairs; ++n) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Eigen::Vector3d q = p + Eigen::Vector3d(step(rng), step(rng), step(rng));
    EXPECT_LE(std::abs(g(p) - g(q)), (p - q).norm() * kLipschitzFactor) << p.transpose();
  }
  EXPECT_THROW(taperedEllipticCylinder(0.1, 0.0, bottom, top, 0.0), std::invalid_argument);
  EXPECT_THROW(taperedEllipticCylinder(0.0, 0.2, Eigen::Vector2d(0.0, 0.1), top, 0.0), std::invalid_argument);
  EXPECT_THROW(taperedEllipticCylinder(0.0, 0.2, bottom, top, 0.05), std::invalid_argument);
}

TEST(SdfFields, RejectBadParameters) {
  EXPECT_THROW(sphere(Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(sphere(Eigen::Vector3d(NAN, 0, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(capsule(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), -1.0), std::invalid_argument);
  EXPECT_THROW(tube({Eigen::Vector3d::Zero()}, 0.1), std::invalid_argument);
  EXPECT_THROW(roundedBox(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.1, 0.1, 0.1), 0.2), std::invalid_argument);
  EXPECT_THROW(roundedBox(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.1, 0.0, 0.1), 0.0), std::invalid_argument);
  EXPECT_THROW(cylinder(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.1), std::invalid_argument);
  const Field s = sphere(Eigen::Vector3d::Zero(), 0.1);
  EXPECT_THROW(smoothUnite(s, s, 0.0), std::invalid_argument);
  EXPECT_THROW(shell(s, 0.0), std::invalid_argument);
  EXPECT_THROW(unite(s, Field{}), std::invalid_argument);
}

TEST(SdfMesh, RejectsBadInput) {
  const Field s = sphere(Eigen::Vector3d::Zero(), 0.05);
  EXPECT_THROW(mesh(s, cubeAround(0.1), 0.0), std::invalid_argument);
  EXPECT_THROW(mesh(s, cubeAround(0.1), -0.01), std::invalid_argument);
  EXPECT_THROW(mesh(s, Eigen::AlignedBox3d(), 0.01), std::invalid_argument);
  EXPECT_THROW(mesh(s, box(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 1)), 0.01), std::invalid_argument);
  EXPECT_THROW(mesh(Field{}, cubeAround(0.1), 0.01), std::invalid_argument);
  try {
    mesh(s, cubeAround(1.0), 0.004);  // 501^3 corners
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("501"), std::string::npos) << e.what();
  }
  try {
    mesh(s, cubeAround(0.04), 0.004);  // the sphere pokes out of the bounds
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not contained"), std::string::npos) << e.what();
  }
  const Field nan_field = [](const Eigen::Vector3d&) { return std::nan(""); };
  EXPECT_THROW(mesh(nan_field, cubeAround(0.1), 0.01), std::runtime_error);
}

TEST(SdfMesh, NoSurfaceGivesEmptyMesh) {
  EXPECT_TRUE(mesh(sphere(Eigen::Vector3d(5, 5, 5), 0.1), cubeAround(0.1), 0.01).empty());
}

TEST(SdfMesh, SphereMassPropertiesMatchClosedForm) {
  const double r = 0.05;
  const Eigen::Vector3d c(0.01, -0.02, 0.003);
  const Field f = sphere(c, r);
  const TriangleMesh m = mesh(f, box(c - Eigen::Vector3d::Constant(0.06), c + Eigen::Vector3d::Constant(0.06)), kCell);
  expectGoodSurface(m, f, kCell, 1, zeroSetTol(kCell, r));
  const MassProperties mp = massProperties(m);
  const double V = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(mp.volume, V, volumeTol(kCell, r) * V);
  EXPECT_LT((mp.centroid - c).norm(), 0.05 * kCell);
  const double I = 0.4 * V * r * r;
  EXPECT_LT((mp.inertia_unit - I * Eigen::Matrix3d::Identity()).norm(),
            3.0 * volumeTol(kCell, r) * I);  // Frobenius of 3 entries
  // Surface area of a sphere, same order of error.
  EXPECT_NEAR(m.area(), 4 * kPi * r * r, volumeTol(kCell, r) * 4 * kPi * r * r);
}

TEST(SdfMesh, RotatedRoundedBoxMassProperties) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.2, 1.0, 0.3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.02, 0.0, -0.01);
  const Eigen::Vector3d h(0.06, 0.04, 0.03);
  const double rr = 0.01;
  const Field f = roundedBox(T, h, rr);
  const TriangleMesh m = mesh(f, cubeAround(0.1), kCell);
  expectGoodSurface(m, f, kCell, 1, zeroSetTol(kCell, rr));
  // Rounded box volume: core box + face slabs + edge quarter cylinders + corner spheres.
  const Eigen::Vector3d a = 2.0 * (h - Eigen::Vector3d::Constant(rr));
  const double V = a.prod() + 2 * rr * (a.x() * a.y() + a.y() * a.z() + a.x() * a.z()) + kPi * rr * rr * a.sum() +
                   4.0 / 3.0 * kPi * rr * rr * rr;
  const MassProperties mp = massProperties(m);
  EXPECT_NEAR(mp.volume, V, volumeTol(kCell, h.minCoeff()) * V);
  EXPECT_LT((mp.centroid - T.translation()).norm(), 0.05 * kCell);
}

TEST(SdfMesh, CapsuleCylinderTubeAndTaperedShapes) {
  {
    const double r = 0.02;
    const Field f = capsule(Eigen::Vector3d(-0.05, 0.01, 0), Eigen::Vector3d(0.04, -0.02, 0.03), r);
    const TriangleMesh m = mesh(f, cubeAround(0.1), kCell);
    expectGoodSurface(m, f, kCell, 1, zeroSetTol(kCell, r));
    const double len = (Eigen::Vector3d(0.09, -0.03, 0.03)).norm();
    const double V = kPi * r * r * len + 4.0 / 3.0 * kPi * r * r * r;
    EXPECT_NEAR(massProperties(m).volume, V, volumeTol(kCell, r) * V);
  }
  {
    const double r = 0.03, len = 0.1;
    const Field f = cylinder(Eigen::Vector3d(0, 0, -0.05), Eigen::Vector3d(0, 0, 0.05), r);
    const TriangleMesh m = mesh(f, cubeAround(0.08), kCell);
    // Sharp rims: interpolation error grows there; the brief's half-cell bound still holds.
    expectGoodSurface(m, f, kCell, 1, kHalfCell * kCell);
    const double V = kPi * r * r * len;
    EXPECT_NEAR(massProperties(m).volume, V, 0.02 * V);
  }
  {
    const double r = 0.01;
    const Field f =
        tube({Eigen::Vector3d(-0.05, 0, 0), Eigen::Vector3d(0.0, 0.05, 0.01), Eigen::Vector3d(0.05, 0, 0)}, r);
    const TriangleMesh m = mesh(f, cubeAround(0.08), kCell);
    expectGoodSurface(m, f, kCell, 1, zeroSetTol(kCell, r));
    EXPECT_GT(massProperties(m).volume, 0.0);
  }
  {
    const Eigen::Vector2d b(0.04, 0.03), t(0.06, 0.035);
    const double h = 0.12;
    const Field f = taperedEllipticCylinder(-0.06, 0.06, b, t, 0.0);
    const TriangleMesh m = mesh(f, cubeAround(0.08), kCell);
    expectGoodSurface(m, f, kCell, 1, kHalfCell * kCell);
    const Eigen::Vector2d d = t - b;
    const double V = kPi * h * (b.x() * b.y() + 0.5 * (b.x() * d.y() + b.y() * d.x()) + d.x() * d.y() / 3.0);
    EXPECT_NEAR(massProperties(m).volume, V, 0.02 * V);
  }
}

TEST(SdfMesh, SmoothUnionAndSeparatedSpheres) {
  const Field a = sphere(Eigen::Vector3d(-0.03, 0, 0), 0.025);
  const Field b = sphere(Eigen::Vector3d(0.03, 0, 0), 0.025);
  {
    const Field f = smoothUnite(a, b, 0.03);  // gap 0.01 < k: bridged
    const TriangleMesh m = mesh(f, cubeAround(0.08), kCell);
    expectGoodSurface(m, f, kCell, 1, kHalfCell * kCell);
  }
  {
    const Field f = unite(a, b);
    const TriangleMesh m = mesh(f, cubeAround(0.08), kCell);
    expectGoodSurface(m, f, kCell, 2, zeroSetTol(kCell, 0.025));
    const double V = 2 * 4.0 / 3.0 * kPi * std::pow(0.025, 3);
    EXPECT_NEAR(massProperties(m).volume, V, volumeTol(kCell, 0.025) * V);
  }
}

TEST(SdfMesh, ShellHasTwoSurfacesAndWallVolume) {
  const double R = 0.05, t = 0.012;
  const Field f = shell(sphere(Eigen::Vector3d::Zero(), R), t);
  const TriangleMesh m = mesh(f, cubeAround(0.06), kCell);
  expectGoodSurface(m, f, kCell, 2, zeroSetTol(kCell, R - t));
  const double V = 4.0 / 3.0 * kPi * (R * R * R - std::pow(R - t, 3));
  EXPECT_NEAR(massProperties(m).volume, V, volumeTol(kCell, R - t) * V);
}

TEST(SdfMesh, ExactZerosOnGridCornersStayManifold) {
  // Powers of two make the grid coordinates exact, so the box faces hit corners exactly (f = 0).
  const double cell = 1.0 / 64.0;
  const Field f = roundedBox(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.25, 0.125, 0.1875), 0.0);
  const TriangleMesh m = mesh(f, cubeAround(0.5), cell);
  EXPECT_TRUE(isClosedManifold(m));
  EXPECT_EQ(connectedComponents(m), 1);
  // Zero counts as outside: the surface lies just inside the faces.
  EXPECT_NEAR(massProperties(m).volume, 0.5 * 0.25 * 0.375, 0.05 * 0.5 * 0.25 * 0.375);

  // A field that is exactly zero on a whole slab of corners.
  const Field plateau = [](const Eigen::Vector3d& p) {
    const double r = p.norm();
    return r < 0.2 ? -1.0 : (r < 0.3 ? 0.0 : 1.0);
  };
  const TriangleMesh q = mesh(plateau, cubeAround(0.5), cell);
  EXPECT_TRUE(isClosedManifold(q));
  EXPECT_EQ(connectedComponents(q), 1);
  EXPECT_GT(massProperties(q).volume, 0.0);
}

TEST(SdfMesh, ComplexTopologyIsAlwaysClosedManifold) {
  // Gyroid-like noise clipped by a sphere: many handles, tunnels and near-zero corners.
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> freq(40.0, 90.0), phase(0.0, 2 * kPi);
  for (int trial = 0; trial < 3; ++trial) {
    const double fx = freq(rng), fy = freq(rng), fz = freq(rng), px = phase(rng), py = phase(rng), pz = phase(rng);
    const Field noise = [=](const Eigen::Vector3d& p) {
      return 0.01 * (std::sin(fx * p.x() + px) * std::cos(fy * p.y() + py) +
                     std::sin(fy * p.y() + py) * std::cos(fz * p.z() + pz) +
                     std::sin(fz * p.z() + pz) * std::cos(fx * p.x() + px));
    };
    const Field f = intersect(noise, sphere(Eigen::Vector3d::Zero(), 0.07));
    const TriangleMesh m = mesh(f, cubeAround(0.08), kCell);
    EXPECT_TRUE(isClosedManifold(m)) << "trial " << trial;
    EXPECT_GT(massProperties(m).volume, 0.0) << "trial " << trial;
  }
}

TEST(SdfMesh, DeterministicAndIndexed) {
  const Field f = smoothUnite(capsule(Eigen::Vector3d(-0.03, 0, 0), Eigen::Vector3d(0.03, 0, 0), 0.015),
                              sphere(Eigen::Vector3d(0, 0.02, 0.01), 0.02), 0.01);
  const TriangleMesh a = mesh(f, cubeAround(0.06), kCell);
  const TriangleMesh b = mesh(f, cubeAround(0.06), kCell);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  // Already welded: no two vertices coincide.
  EXPECT_EQ(welded(a, 1e-9 * kCell).vertices.size(), a.vertices.size());
}

// The brief's size case: 0.4 x 0.3 x 0.4 m at 4 mm (about 100 x 75 x 100 cells) from ~10
// primitives joined by smooth unions (a watering-can-like part). Time is reported by gtest.
TEST(SdfMesh, LargeCompositeObject) {
  Field f = taperedEllipticCylinder(0.0, 0.25, Eigen::Vector2d(0.1, 0.08), Eigen::Vector2d(0.08, 0.07), 0.01);
  f = smoothUnite(
      f, tube({Eigen::Vector3d(-0.06, 0, 0.2), Eigen::Vector3d(-0.02, 0, 0.33), Eigen::Vector3d(0.04, 0, 0.25)}, 0.012),
      0.02);
  f = smoothUnite(f, capsule(Eigen::Vector3d(0.08, 0, 0.06), Eigen::Vector3d(0.17, 0, 0.22), 0.015), 0.02);
  f = smoothUnite(f, sphere(Eigen::Vector3d(0.17, 0, 0.22), 0.025), 0.01);
  f = smoothUnite(f, roundedBox(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.05, 0.04, 0.01), 0.005), 0.01);
  f = smoothUnite(f, cylinder(Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d(0, 0, 0.27), 0.05), 0.01);
  f = smoothUnite(f, capsule(Eigen::Vector3d(-0.08, -0.05, 0.05), Eigen::Vector3d(-0.12, -0.05, 0.15), 0.01), 0.015);
  f = smoothUnite(f, capsule(Eigen::Vector3d(-0.08, 0.05, 0.05), Eigen::Vector3d(-0.12, 0.05, 0.15), 0.01), 0.015);
  f = smoothUnite(f, sphere(Eigen::Vector3d(0.0, 0.0, 0.12), 0.09), 0.02);
  f = subtract(f, cylinder(Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(0, 0, 0.3), 0.035));
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(-0.2, -0.15, -0.05), Eigen::Vector3d(0.2, 0.15, 0.35));
  const TriangleMesh m = mesh(f, bounds, kCell);
  expectGoodSurface(m, f, kCell, 1, kHalfCell * kCell);
}

}  // namespace
}  // namespace dualpick::objects::sdf
