// importMesh on the reference meshes under ../shared/assets/objects (skipped when absent):
// plausible size in the canonical frame, HACD decomposition covering the surface, and the
// resulting instance resting still on the simulated table. Plus the importer's errors.
#include "dualpick/core/objects/mesh_import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "dualpick/core/objects/convex_decomposition.h"
#include "dualpick/sim/rest_check.h"
#include "dualpick_test_paths.h"

namespace dualpick::objects {
namespace {

namespace fs = std::filesystem;

constexpr double kCoverage = 0.003;      // m: surface to collision model (measured <= 1.7 mm)
constexpr int kCoverageSamples = 4000;
constexpr unsigned kSeed = 11;
constexpr double kMaxRestDrift = 0.002;  // m over 2 s (the rest criterion, RestCheckOptions)
constexpr double kMaxRestTilt = 0.02;    // rad over the same window
constexpr double kBottomTolerance = 1e-9;  // m: centre_on_bottom puts the lowest point at z = 0

struct AssetCase {
  const char* file;  // under <assets>/objects/
  MeshImportOptions import;
  double min_extent, max_extent;  // m, largest bounding-box side
  double mass;                    // kg, a plausible mass for such an object
  bool upright = true;            // stands on its base (false: rests lying on its side)
};

MeshImportOptions opts(double scale, const char* up, const char* forward) {
  MeshImportOptions o;
  o.scale = scale;
  o.up_axis = up;
  o.forward_axis = forward;
  return o;
}

// Units and axes per file (SOURCES.md: the YCB drill is in metres, the others differ). Checked
// by looking at the silhouettes: the drills stand on their battery or base with the chuck
// towards +x, the cans on their bottom with the spout towards +x.
const AssetCase kAssets[] = {
    // COLLADA says metre and Z_UP; the STL is the same geometry.
    {"drill/costar_drill.stl", opts(1.0, "z", "x"), 0.15, 0.35, 1.5},
    {"drill/costar_drill.dae", opts(1.0, "z", "x"), 0.15, 0.35, 1.5},
    // STL in metres, z up, chuck along +y; the DAE's <unit> 0.001 is applied by assimp.
    {"drill/gazebo_cordless_drill.stl", opts(1.0, "z", "y"), 0.15, 0.35, 1.5},
    // Not the STL's geometry: its vertices differ by up to 13 mm and its base is not flat (4 vertices
    // within 1 mm of the lowest, against 30 in the STL), so standing it topples; it rests on its
    // side (file -x up).
    {"drill/gazebo_cordless_drill.dae", opts(1.0, "-x", "y"), 0.15, 0.35, 1.5, /*upright=*/false},
    // YCB: metres, lying on its side and upside down in the file: -y up, chuck towards -x.
    {"drill/ycb_035_power_drill.obj", opts(1.0, "-y", "-x"), 0.15, 0.35, 1.9},
    // Game asset in unstated units, y up, spout +x: 1 unit = 2 cm makes it 0.40 m long, 0.37 m tall.
    {"watering_can/mandraker_watering_can.obj", opts(0.02, "y", "x"), 0.2, 0.6, 0.8},
    // Cinema 4D export in unstated units, y up, spout +z: 1 unit = 7.5 mm gives 0.53 m with spout.
    {"watering_can/oyonale_watering_can.obj", opts(0.0075, "y", "z"), 0.2, 0.6, 0.8},
};

void PrintTo(const AssetCase& c, std::ostream* os) { *os << c.file; }

fs::path objectsDir() { return fs::path(test::kAssetsDir) / "objects"; }

class AssetMeshTest : public ::testing::TestWithParam<AssetCase> {};

TEST_P(AssetMeshTest, ImportsDecomposesAndRestsOnTheTable) {
  const AssetCase& c = GetParam();
  const fs::path path = objectsDir() / c.file;
  if (!fs::is_directory(objectsDir())) GTEST_SKIP() << "no reference assets at " << objectsDir();
  ASSERT_TRUE(fs::exists(path)) << path;

  const TriangleMesh mesh = importMesh(path.string(), c.import);
  ASSERT_FALSE(mesh.empty());
  const Eigen::AlignedBox3d box = mesh.bounds();
  const Eigen::Vector3d size = box.sizes();
  EXPECT_GT(size.maxCoeff(), c.min_extent) << size.transpose();
  EXPECT_LT(size.maxCoeff(), c.max_extent) << size.transpose();
  EXPECT_NEAR(box.min().z(), 0.0, kBottomTolerance);
  // Upright: the height is not the thinnest side (lying drills are thinnest along z).
  if (c.upright) {
    EXPECT_GT(size.z(), std::min(size.x(), size.y())) << size.transpose();
  }

  const std::vector<ConvexPart> parts = decomposeConvex(mesh);
  ASSERT_FALSE(parts.empty());
  EXPECT_LE(parts.size(), 16u);
  const double coverage = coverageDistance(mesh, parts, kCoverageSamples, kSeed);
  EXPECT_LT(coverage, kCoverage);

  ObjectInstance instance;
  instance.name = fs::path(c.file).stem().string();
  instance.category = fs::path(c.file).parent_path().string();
  instance.surface = mesh;
  instance.collision = parts;
  // Exact mass properties where the surface is closed, the parts' hulls (an over-estimate) otherwise.
  const bool closed = isClosedManifold(mesh);
  const MassProperties mp = closed ? massProperties(mesh) : massFromParts(parts);
  ASSERT_GT(mp.volume, 0.0);
  instance.density = c.mass / mp.volume;
  instance.mass = c.mass;
  instance.com = mp.centroid;
  instance.inertia = instance.density * mp.inertia_unit;

  const sim::RestResult rest = sim::checkRestsOnTable(instance, sim::SimOptions{}, 0.5, 2.0);
  EXPECT_TRUE(rest.ok) << rest.reason;
  EXPECT_LT(rest.drift, kMaxRestDrift);
  EXPECT_LT(rest.tilt, kMaxRestTilt);
  std::cout << c.file << ": " << mesh.triangles.size() << " triangles, size " << size.transpose() << " m, "
            << parts.size() << " parts, coverage " << coverage * 1e3 << " mm, parts volume " << mp.volume * 1e6
            << " cm^3 (" << (closed ? "closed surface" : "parts") << "), rest drift " << rest.drift * 1e3 << " mm, tilt " << rest.tilt << " rad\n";
}

std::string caseName(const ::testing::TestParamInfo<AssetCase>& info) {
  std::string s = fs::path(info.param.file).filename().string();
  for (char& ch : s) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return s;
}

INSTANTIATE_TEST_SUITE_P(ReferenceMeshes, AssetMeshTest, ::testing::ValuesIn(kAssets), caseName);

// Errors name the file or the option.
class MeshImportErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dualpick_mesh_import_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string cubeObj() {
    return write("cube.obj",
                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 2\nv 1 0 2\nv 1 1 2\nv 0 1 2\n"
                 "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
                 "f 4 1 5\nf 4 5 8\n");
  }
  fs::path dir_;
};

template <class E, class F>
void expectThrowMentioning(F&& f, const std::string& needle) {
  try {
    f();
    FAIL() << "no exception; expected one mentioning " << needle;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST_F(MeshImportErrorTest, MissingFile) {
  const std::string path = (dir_ / "no_such_mesh.stl").string();
  expectThrowMentioning<std::runtime_error>([&] { importMesh(path); }, path);
}

TEST_F(MeshImportErrorTest, GarbageFile) {
  const std::string path = write("garbage.ply", "this is not a mesh \x01\x02\x03 at all\n");
  expectThrowMentioning<std::runtime_error>([&] { importMesh(path); }, path);
}

TEST_F(MeshImportErrorTest, FileWithoutTriangles) {
  const std::string path = write("points.obj", "# only points\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expectThrowMentioning<std::runtime_error>([&] { importMesh(path); }, path);
}

TEST_F(MeshImportErrorTest, BadAxesAndScale) {
  const std::string path = cubeObj();
  MeshImportOptions o;
  o.up_axis = "w";
  expectThrowMentioning<std::invalid_argument>([&] { importMesh(path, o); }, "up_axis");
  o = {};
  o.forward_axis = "sideways";
  expectThrowMentioning<std::invalid_argument>([&] { importMesh(path, o); }, "sideways");
  o = {};
  o.up_axis = "y";
  o.forward_axis = "-y";
  expectThrowMentioning<std::invalid_argument>([&] { importMesh(path, o); }, "orthogonal");
  o = {};
  o.scale = -1.0;
  expectThrowMentioning<std::invalid_argument>([&] { importMesh(path, o); }, "scale");
}

TEST_F(MeshImportErrorTest, AxesScaleAndBottomOriginAreApplied) {
  // The 1 x 1 x 2 box of the file [0,1] x [0,1] x [0,2], in millimetres.
  MeshImportOptions o;
  o.scale = 0.001;
  o.up_axis = "z";
  const TriangleMesh plain = importMesh(cubeObj(), o);
  EXPECT_EQ(plain.triangles.size(), 12u);
  EXPECT_TRUE(isClosedManifold(plain));
  EXPECT_NEAR(massProperties(plain).volume, 2e-9, 1e-18);  // winding kept outward
  EXPECT_TRUE(plain.bounds().sizes().isApprox(Eigen::Vector3d(0.001, 0.001, 0.002)));
  EXPECT_TRUE(plain.bounds().min().isApprox(Eigen::Vector3d(-0.0005, -0.0005, 0.0), 1e-12));

  o.up_axis = "x";
  o.forward_axis = "-z";
  const TriangleMesh turned = importMesh(cubeObj(), o);
  // File x (1 mm) is up, file -z (2 mm) forward, file y stays y (= up x forward).
  EXPECT_TRUE(turned.bounds().sizes().isApprox(Eigen::Vector3d(0.002, 0.001, 0.001)));
  EXPECT_NEAR(massProperties(turned).volume, 2e-9, 1e-18);  // a proper rotation keeps the winding

  o.centre_on_bottom = false;
  const TriangleMesh raw = importMesh(cubeObj(), o);
  EXPECT_TRUE(raw.bounds().min().isApprox(Eigen::Vector3d(-0.002, 0.0, 0.0), 1e-12))
      << raw.bounds().min().transpose();
}

TEST_F(MeshImportErrorTest, AGivenRotationReplacesTheAxesAndMustBeProper) {
  MeshImportOptions o;
  o.scale = 0.001;
  o.up_axis = "x";
  o.forward_axis = "-z";
  const TriangleMesh by_axes = importMesh(cubeObj(), o);
  MeshImportOptions r;
  r.scale = 0.001;
  r.up_axis = "not used";
  r.rotation = canonicalRotation("x", "-z");
  const TriangleMesh by_rotation = importMesh(cubeObj(), r);
  ASSERT_EQ(by_rotation.vertices.size(), by_axes.vertices.size());
  for (std::size_t i = 0; i < by_axes.vertices.size(); ++i)
    EXPECT_TRUE(by_rotation.vertices[i].isApprox(by_axes.vertices[i], 1e-12));
  // A turn about the up axis that is not a quarter turn: the box's footprint grows.
  r.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const TriangleMesh yawed = importMesh(cubeObj(), r);
  EXPECT_GT(yawed.bounds().sizes().x(), 0.0011);
  EXPECT_NEAR(yawed.bounds().sizes().z(), 0.002, 1e-12);
  r.rotation = Eigen::Matrix3d(Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal());  // a mirror
  expectThrowMentioning<std::invalid_argument>([&] { importMesh(cubeObj(), r); }, "rotation");
  r.rotation = 2.0 * Eigen::Matrix3d::Identity();
  expectThrowMentioning<std::invalid_argument>([&] { importMesh(cubeObj(), r); }, "rotation");
}

TEST_F(MeshImportErrorTest, PlyAndStlGiveTheSameSolidAsObj) {
  const TriangleMesh from_obj = importMesh(cubeObj());
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 12\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 2\n1 0 2\n1 1 2\n0 1 2\n";
  for (const char* f : {"0 2 1", "0 3 2", "4 5 6", "4 6 7", "0 1 5", "0 5 4", "1 2 6", "1 6 5", "2 3 7", "2 7 6",
                        "3 0 4", "3 4 7"})
    ply += std::string("3 ") + f + "\n";
  const TriangleMesh from_ply = importMesh(write("cube.ply", ply));
  writeStlBinary((dir_ / "cube.stl").string(), from_obj);
  const TriangleMesh from_stl = importMesh((dir_ / "cube.stl").string());
  for (const TriangleMesh* m : {&from_ply, &from_stl}) {
    EXPECT_TRUE(isClosedManifold(*m));
    EXPECT_NEAR(massProperties(*m).volume, massProperties(from_obj).volume, 1e-9);
    EXPECT_TRUE(m->bounds().min().isApprox(from_obj.bounds().min(), 1e-6));
  }
}

TEST_F(MeshImportErrorTest, MalformedPlyHeadersAreRefusedBeforeAssimpReadsThem) {
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";
  const std::string data = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  // Without end_header Assimp 5.2 loops for ever (tests/fuzz/corpus/mesh_ply).
  expectThrowMentioning<std::runtime_error>([&] { importMesh(write("no_end.ply", header + data)); }, "header line '0 0 0'");
  expectThrowMentioning<std::runtime_error>([&] { importMesh(write("cut.ply", header)); }, "end_header");
  expectThrowMentioning<std::runtime_error>(
      [&] { importMesh(write("short.ply", header + "end_header\n0 0 0\n")); }, "short.ply");
  expectThrowMentioning<std::runtime_error>(
      [&] { importMesh(write("huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                                         "property float x\nproperty float y\nproperty float z\nend_header\n")); },
      "cannot hold");
  expectThrowMentioning<std::runtime_error>(
      [&] { importMesh(write("no_z.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                         "property float y\nend_header\n0 0\n")); },
      "x, y and z");
  expectThrowMentioning<std::runtime_error>(
      [&] { importMesh(write("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n")); },
      "property TYPE NAME");
  // The same header with its end is a triangle.
  EXPECT_EQ(importMesh(write("ok.ply", header + "end_header\n" + data)).triangles.size(), 1u);
}

TEST_F(MeshImportErrorTest, PlyInEveryEncodingWithPolygonsAndExtraProperties) {
  // A unit square as one quad (two triangles), with a colour per vertex and a face flag.
  const std::string head = "ply\nformat FORMAT 1.0\ncomment any\nelement vertex 4\nproperty double x\n"
                           "property double y\nproperty double z\nproperty uchar red\nelement face 1\n"
                           "property list uchar uint vertex_indices\nproperty short flag\nend_header\n";
  const auto headOf = [&](const std::string& format) {
    std::string h = head;
    return h.replace(h.find("FORMAT"), 6, format);
  };
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::string ascii = headOf("ascii");
  for (const auto& p : xy) ascii += std::to_string(p[0]) + " " + std::to_string(p[1]) + " 0 255\n";
  ascii += "4 0 1 2 3 -7\n";
  std::string little = headOf("binary_little_endian"), big = headOf("binary_big_endian");
  const auto put = [](std::string& out, const void* v, std::size_t n, bool swap) {
    std::string b(static_cast<const char*>(v), n);
    if (swap) std::reverse(b.begin(), b.end());
    out += b;
  };
  for (bool swap : {false, true}) {
    std::string& out = swap ? big : little;
    for (const auto& p : xy) {
      const double c[3] = {p[0], p[1], 0.0};
      for (double v : c) put(out, &v, 8, swap);
      out += '\xff';
    }
    out += '\x04';
    for (std::uint32_t i = 0; i < 4; ++i) put(out, &i, 4, swap);
    const std::int16_t flag = -7;
    put(out, &flag, 2, swap);
  }
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"a.ply", ascii}, {"l.ply", little}, {"b.ply", big}}) {
    const TriangleMesh m = readPly(write(name, text));
    ASSERT_EQ(m.vertices.size(), 4u) << name;
    ASSERT_EQ(m.triangles.size(), 2u) << name;
    EXPECT_EQ(m.vertices[2], Eigen::Vector3d(1, 1, 0)) << name;
    EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 2, 3)) << name;
    EXPECT_NEAR(m.area(), 1.0, 1e-12) << name;
  }
  std::string bad_index = ascii;
  bad_index.replace(bad_index.find("4 0 1 2 3"), 9, "4 0 1 2 9");
  expectThrowMentioning<std::runtime_error>([&] { readPly(write("index.ply", bad_index)); }, "names vertex 9");
  expectThrowMentioning<std::runtime_error>([&] { readPly(write("cut.ply", little.substr(0, little.size() - 3))); },
                                            "ends early");
}

}  // namespace
}  // namespace dualpick::objects
