#include "dualpick/core/objects/triangle_mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dualpick::objects {
namespace {

constexpr double kExactTol = 1e-12;      // closed-form quantities of exact meshes (relative / m)
constexpr double kObjTol = 1e-6;         // "%.6f" round trip [m]
constexpr double kOnSurfaceTol = 1e-12;  // sampled point distance to its own surface [m]
constexpr double kAreaShareTol = 0.03;   // sampled fraction vs area fraction, 4000 samples (~5 sigma)
constexpr int kSamples = 4000;
constexpr int kRandomPoints = 300;
constexpr unsigned kSeed = 20240611;

// Axis-aligned box mesh [lo, hi], outward winding (built from corner bits, checked by volume).
TriangleMesh boxFromCorners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int b = 0; b < 8; ++b) {
    m.vertices.emplace_back((b & 1) ? hi.x() : lo.x(), (b & 2) ? hi.y() : lo.y(), (b & 4) ? hi.z() : lo.z());
  }
  // Faces as corner cycles, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TriangleMesh unitCube() { return boxFromCorners(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()); }

double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const Eigen::Vector3d q = (p - c).cwiseAbs() - h;
  if (q.maxCoeff() <= 0.0) return -q.maxCoeff();  // inside: distance to the nearest face
  return q.cwiseMax(0.0).norm();
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::filesystem::path scratchDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dualpick_triangle_mesh_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(TriangleMesh, BoundsAndArea) {
  const TriangleMesh m = boxFromCorners(Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(1, 3, 2.5));
  EXPECT_TRUE(m.bounds().min().isApprox(Eigen::Vector3d(-1, 0, 2)));
  EXPECT_TRUE(m.bounds().max().isApprox(Eigen::Vector3d(1, 3, 2.5)));
  EXPECT_NEAR(m.area(), 2 * (2 * 3 + 2 * 0.5 + 3 * 0.5), kExactTol);
  EXPECT_TRUE(TriangleMesh{}.bounds().isEmpty());
}

TEST(TriangleMesh, UnitCubeMassProperties) {
  const MassProperties mp = massProperties(unitCube());
  EXPECT_NEAR(mp.volume, 1.0, kExactTol);
  EXPECT_TRUE(mp.centroid.isApprox(Eigen::Vector3d::Constant(0.5), kExactTol));
  const Eigen::Matrix3d expected = Eigen::Matrix3d::Identity() / 6.0;  // (1 + 1) / 12
  EXPECT_LT((mp.inertia_unit - expected).norm(), kExactTol);
}

TEST(TriangleMesh, TransformedBoxMassPropertiesMatchClosedForm) {
  const Eigen::Vector3d size(0.3, 0.2, 0.1);
  const TriangleMesh box = boxFromCorners(-0.5 * size, 0.5 * size);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(10.0, -20.0, 5.0);  // far from the origin: precision check
  const MassProperties mp = massProperties(transformed(box, T));
  const double V = size.prod();
  EXPECT_NEAR(mp.volume, V, kExactTol * 1e3 * V);
  EXPECT_LT((mp.centroid - T.translation()).norm(), kExactTol * 1e2);
  const Eigen::Vector3d s2 = size.cwiseProduct(size);
  const Eigen::Matrix3d I_box =
      (V / 12.0) * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal();
  const Eigen::Matrix3d I_expected = T.linear() * I_box * T.linear().transpose();
  EXPECT_LT((mp.inertia_unit - I_expected).norm(), 1e-8 * I_box.norm());
}

TEST(TriangleMesh, InvertedMeshHasNegativeVolume) {
  TriangleMesh m = unitCube();
  for (Eigen::Vector3i& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(massProperties(m).volume, -1.0, kExactTol);
}

TEST(TriangleMesh, ClosedManifoldDetection) {
  EXPECT_TRUE(isClosedManifold(unitCube()));
  EXPECT_FALSE(isClosedManifold(TriangleMesh{}));

  TriangleMesh removed = unitCube();
  removed.triangles.pop_back();
  EXPECT_FALSE(isClosedManifold(removed));

  TriangleMesh flipped = unitCube();
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  EXPECT_FALSE(isClosedManifold(flipped));

  TriangleMesh duplicated = unitCube();
  duplicated.triangles.push_back(duplicated.triangles[0]);
  EXPECT_FALSE(isClosedManifold(duplicated));

  TriangleMesh bad_index = unitCube();
  bad_index.triangles[0][0] = 8;
  EXPECT_FALSE(isClosedManifold(bad_index));

  // Collapse one corner onto another: the cube's triangles that touch both become degenerate.
  TriangleMesh collapsed = unitCube();
  collapsed.vertices[1] = collapsed.vertices[0];
  EXPECT_FALSE(isClosedManifold(collapsed));
}

TEST(TriangleMesh, ConnectedComponentsAndConcatenation) {
  const TriangleMesh a = unitCube();
  const TriangleMesh b = boxFromCorners(Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(4, 2, 1));
  const TriangleMesh both = concatenated({a, b});
  EXPECT_EQ(connectedComponents(a), 1);
  EXPECT_EQ(connectedComponents(both), 2);
  EXPECT_EQ(both.vertices.size(), 16u);
  EXPECT_EQ(both.triangles.size(), 24u);
  EXPECT_TRUE(isClosedManifold(both));
  EXPECT_NEAR(massProperties(both).volume, 3.0, kExactTol);
  EXPECT_EQ(connectedComponents(TriangleMesh{}), 0);
}

TEST(TriangleMesh, WeldedMergesTriangleSoup) {
  // Soup: every triangle with its own three vertices, jittered below the tolerance.
  const TriangleMesh cube = unitCube();
  TriangleMesh soup;
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> jitter(-1e-7, 1e-7);
  for (const Eigen::Vector3i& t : cube.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int c = 0; c < 3; ++c) {
      soup.vertices.push_back(cube.vertices[t[c]] + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
    }
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  EXPECT_FALSE(isClosedManifold(soup));
  const TriangleMesh w = welded(soup, 1e-5);
  EXPECT_EQ(w.vertices.size(), 8u);
  EXPECT_EQ(w.triangles.size(), 12u);
  EXPECT_TRUE(isClosedManifold(w));
  EXPECT_NEAR(massProperties(w).volume, 1.0, 1e-5);

  // Exact welding of exact duplicates.
  TriangleMesh exact_soup;
  for (const Eigen::Vector3i& t : cube.triangles) {
    const int base = static_cast<int>(exact_soup.vertices.size());
    for (int c = 0; c < 3; ++c) exact_soup.vertices.push_back(cube.vertices[t[c]]);
    exact_soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  EXPECT_EQ(welded(exact_soup, 0.0).vertices.size(), 8u);
  EXPECT_TRUE(isClosedManifold(welded(exact_soup, 0.0)));

  // A tolerance larger than the cube collapses everything.
  EXPECT_TRUE(welded(cube, 2.0).triangles.empty());
  EXPECT_THROW(welded(cube, -1.0), std::invalid_argument);
}

TEST(TriangleMesh, DistanceToCubeMatchesClosedForm) {
  const TriangleMesh cube = unitCube();
  EXPECT_NEAR(distanceToSurface(cube, Eigen::Vector3d(0.5, 0.5, 0.2)), 0.2, kExactTol);     // inside
  EXPECT_NEAR(distanceToSurface(cube, Eigen::Vector3d(0.5, 0.5, 1.3)), 0.3, kExactTol);     // over a face
  EXPECT_NEAR(distanceToSurface(cube, Eigen::Vector3d(1.3, 0.5, 1.4)), 0.5, kExactTol);     // near an edge
  EXPECT_NEAR(distanceToSurface(cube, Eigen::Vector3d(-1.0, -2.0, -2.0)), 3.0, kExactTol);  // corner
  EXPECT_NEAR(distanceToSurface(cube, Eigen::Vector3d(1.0, 0.25, 0.5)), 0.0, kExactTol);    // on it

  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  for (int n = 0; n < kRandomPoints; ++n) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    EXPECT_NEAR(distanceToSurface(cube, p), boxDistance(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), kExactTol)
        << p.transpose();
  }
  EXPECT_THROW(distanceToSurface(TriangleMesh{}, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(TriangleMesh, SampleSurfaceIsOnSurfaceDeterministicAndAreaWeighted) {
  const Eigen::Vector3d lo(0, 0, 0), hi(3, 1, 0.5);
  const TriangleMesh box = boxFromCorners(lo, hi);
  const std::vector<Eigen::Vector3d> a = sampleSurface(box, kSamples, kSeed);
  const std::vector<Eigen::Vector3d> b = sampleSurface(box, kSamples, kSeed);
  const std::vector<Eigen::Vector3d> c = sampleSurface(box, kSamples, kSeed + 1);
  ASSERT_EQ(a.size(), static_cast<std::size_t>(kSamples));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  int on_top_or_bottom = 0;
  for (const Eigen::Vector3d& p : a) {
    EXPECT_LT(std::abs(boxDistance(p, lo, hi)), kOnSurfaceTol) << p.transpose();
    EXPECT_LT(distanceToSurface(box, p), kOnSurfaceTol);
    if (std::abs(p.z()) < kOnSurfaceTol || std::abs(p.z() - 0.5) < kOnSurfaceTol) ++on_top_or_bottom;
  }
  const double expected_share = (2 * 3.0) / box.area();  // two 3 x 1 faces
  EXPECT_NEAR(static_cast<double>(on_top_or_bottom) / kSamples, expected_share, kAreaShareTol);
  EXPECT_TRUE(sampleSurface(box, 0, kSeed).empty());
  EXPECT_THROW(sampleSurface(box, -1, kSeed), std::invalid_argument);
  EXPECT_THROW(sampleSurface(TriangleMesh{}, 5, kSeed), std::invalid_argument);
}

TEST(TriangleMesh, WriteObjIsDeterministicAndParseable) {
  const std::filesystem::path dir = scratchDir("obj");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  const TriangleMesh m = transformed(boxFromCorners(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.2, 0.3)), T);
  const std::string p1 = (dir / "a.obj").string(), p2 = (dir / "b.obj").string();
  writeObj(p1, m);
  writeObj(p2, m);
  const std::string s1 = readAll(p1), s2 = readAll(p2);
  ASSERT_FALSE(s1.empty());
  EXPECT_EQ(s1, s2);
  EXPECT_FALSE(std::filesystem::exists(p1 + ".tmp"));

  std::istringstream in(s1);
  std::string line;
  std::vector<Eigen::Vector3d> verts;
  std::vector<Eigen::Vector3i> faces;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      Eigen::Vector3d v;
      ls >> v.x() >> v.y() >> v.z();
      ASSERT_FALSE(ls.fail()) << line;
      verts.push_back(v);
    } else if (tag == "f") {
      Eigen::Vector3i f;
      ls >> f.x() >> f.y() >> f.z();
      ASSERT_FALSE(ls.fail()) << line;
      faces.push_back(f - Eigen::Vector3i::Ones());
    }
  }
  ASSERT_EQ(verts.size(), m.vertices.size());
  ASSERT_EQ(faces.size(), m.triangles.size());
  for (std::size_t i = 0; i < verts.size(); ++i) EXPECT_LT((verts[i] - m.vertices[i]).cwiseAbs().maxCoeff(), kObjTol);
  for (std::size_t i = 0; i < faces.size(); ++i) EXPECT_EQ(faces[i], m.triangles[i]);
}

TEST(TriangleMesh, WriteStlBinaryLayout) {
  const std::filesystem::path dir = scratchDir("stl");
  const TriangleMesh m = unitCube();
  const std::string path = (dir / "cube.stl").string();
  writeStlBinary(path, m);
  const std::string s = readAll(path);
  ASSERT_EQ(s.size(), 84u + 50u * m.triangles.size());
  const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(s[i])); };
  EXPECT_EQ(byte(80) | byte(81) << 8 | byte(82) << 16 | byte(83) << 24, m.triangles.size());
  // First triangle's normal (bytes 84..95) as little-endian floats is the unit face normal.
  Eigen::Vector3d n;
  for (int c = 0; c < 3; ++c) {
    const std::size_t o = 84 + 4 * c;
    const std::uint32_t bits = byte(o) | byte(o + 1) << 8 | byte(o + 2) << 16 | byte(o + 3) << 24;
    float f;
    std::memcpy(&f, &bits, sizeof(f));
    n[c] = f;
  }
  const Eigen::Vector3i& t = m.triangles[0];
  const Eigen::Vector3d expected =
      (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
  EXPECT_LT((n - expected).norm(), 1e-7);
  writeStlBinary((dir / "again.stl").string(), m);
  EXPECT_EQ(readAll((dir / "again.stl").string()), s);
}

TEST(TriangleMesh, WriteFailuresNamePathAndKeepExistingFile) {
  const std::filesystem::path dir = scratchDir("fail");
  const std::string missing = (dir / "no_such_dir" / "x.obj").string();
  for (int writer = 0; writer < 2; ++writer) {
    try {
      if (writer == 0)
        writeObj(missing, unitCube());
      else
        writeStlBinary(missing, unitCube());
      ADD_FAILURE() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
  }
  // An existing file survives a failed write (PATH.tmp is made unwritable by being a directory).
  const std::string existing = (dir / "keep.obj").string();
  { std::ofstream(existing) << "original"; }
  std::filesystem::create_directory(existing + ".tmp");
  EXPECT_THROW(writeObj(existing, unitCube()), std::runtime_error);
  EXPECT_THROW(writeStlBinary(existing, unitCube()), std::runtime_error);
  EXPECT_EQ(readAll(existing), "original");
}

TEST(TriangleMesh, FunctionsRejectBadIndices) {
  TriangleMesh bad = unitCube();
  bad.triangles[2][1] = -1;
  EXPECT_THROW(massProperties(bad), std::invalid_argument);
  EXPECT_THROW(connectedComponents(bad), std::invalid_argument);
  EXPECT_THROW(distanceToSurface(bad, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(writeObj((scratchDir("bad") / "bad.obj").string(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::objects
