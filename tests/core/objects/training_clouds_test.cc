#include "dualpick/core/objects/training_clouds.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "dualpick/core/objects/categories.h"

namespace dualpick::objects {
namespace {

constexpr double kRadiusTol = 1e-12;
constexpr double kRawOnSurfaceTol = 1e-9;  // m: raw ray hits lie on the mesh
constexpr double kFloatTol = 1e-6;         // m: PCD stores floats


double nearestNeighbour(const std::vector<Eigen::Vector3d>& pts, size_t i) {
  double best = INFINITY;
  for (size_t j = 0; j < pts.size(); ++j)
    if (j != i) best = std::min(best, (pts[i] - pts[j]).squaredNorm());
  return std::sqrt(best);
}

TEST(Icosphere, CountsAreTenFourToTheSPlusTwoAllOnTheSphereAndDistinct) {
  const Eigen::Vector3d centre(0.1, -0.2, 0.3);
  for (const auto& [s, expected] : std::vector<std::pair<int, size_t>>{{0, 12}, {1, 42}, {2, 162}, {3, 642}}) {
    const auto v = icosphereViewpoints(s, 1.5, centre);
    ASSERT_EQ(v.size(), expected) << "subdivisions " << s;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : v) {
      EXPECT_NEAR((p - centre).norm(), 1.5, kRadiusTol);
      mean += p;
    }
    EXPECT_LT((mean / v.size() - centre).norm(), 1e-9);  // symmetric about the centre
    double min_gap = INFINITY;
    for (size_t i = 0; i < v.size(); ++i) min_gap = std::min(min_gap, nearestNeighbour(v, i));
    // Edge of the subdivided icosahedron on the unit sphere: ~1.05 / 2^s (at least 0.8x that).
    EXPECT_GT(min_gap, 1.5 * 0.8 * 1.0515 / std::pow(2.0, s));
  }
  EXPECT_EQ(icosphereViewpoints(1, 1.0, centre), icosphereViewpoints(1, 1.0, centre));
}

TEST(Icosphere, BadInputsThrowNamingThem) {
  for (int s : {-1, 7}) {
    try {
      icosphereViewpoints(s, 1.0, Eigen::Vector3d::Zero());
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("subdivisions"), std::string::npos);
    }
  }
  try {
    icosphereViewpoints(1, 0.0, Eigen::Vector3d::Zero());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
}

TEST(FullCloud, BoxCloudCoversAllSixFacesLiesOnTheSurfaceAndHasOnePointPerVoxel) {
  // Faces off the voxel boundaries (PCL bins in float).
  const Eigen::Vector3d h(0.1012, 0.0613, 0.1491), c(0.0217, -0.0131, 0.1533);
  const TriangleMesh box = boxMesh(h, c);
  FullCloudOptions o;
  o.image_size = 96;
  const auto raw = rayCastViews(box, o);
  for (size_t i = 0; i < raw.size(); i += 97) ASSERT_LT(distanceToSurface(box, raw[i]), kRawOnSurfaceTol);
  const auto cloud = fullCloud(box, o);
  ASSERT_FALSE(cloud.empty());
  EXPECT_LT(cloud.size() * 4, raw.size());  // the voxel grid merges many hits per voxel

  // Voxel centroids of points on a face stay on it; at edges and corners they move inside
  // by at most about half a voxel.
  const double kOnSurfaceTol = 0.5 * o.voxel;
  const double kFaceTol = 1e-6;
  int on_face[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  std::set<std::tuple<long, long, long>> voxels;
  for (const auto& p : cloud) {
    EXPECT_LT(distanceToSurface(box, p), kOnSurfaceTol);
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 2; ++s)
        if (std::abs(p[a] - (c[a] + (s ? h[a] : -h[a]))) < kFaceTol) ++on_face[a][s];
    voxels.emplace(std::lround(std::floor(p.x() / o.voxel)), std::lround(std::floor(p.y() / o.voxel)),
                   std::lround(std::floor(p.z() / o.voxel)));
  }
  // Points strictly on every face: about face area / voxel^2 of them (>= 30 % allowing for edges).
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      const double area = 4.0 * h[(a + 1) % 3] * h[(a + 2) % 3];
      EXPECT_GT(on_face[a][s], 0.3 * area / (o.voxel * o.voxel)) << "axis " << a << " side " << s;
    }
  EXPECT_EQ(voxels.size(), cloud.size());  // one point per occupied voxel

  // Spacing: median nearest-neighbour distance about one voxel.
  std::vector<double> nn;
  for (size_t i = 0; i < cloud.size(); i += 7) nn.push_back(nearestNeighbour(cloud, i));
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  const double median = nn[nn.size() / 2];
  EXPECT_GT(median, 0.6 * o.voxel);
  EXPECT_LT(median, 1.5 * o.voxel);

  EXPECT_EQ(fullCloud(box, o), cloud);  // deterministic
}

TEST(FullCloud, ViewOptionsThatCannotSeeTheWholeMeshThrowNamingThem) {
  const TriangleMesh box = boxMesh({0.3, 0.3, 0.3}, Eigen::Vector3d::Zero());
  FullCloudOptions o;
  o.distance = 0.4;  // inside the bounding sphere (0.52 m)
  try {
    fullCloud(box, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("distance"), std::string::npos);
  }
  o.distance = 1.0;
  o.fov_deg = 20.0;  // sin(10 deg) * 1 m < 0.52 m
  try {
    fullCloud(box, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fov_deg"), std::string::npos);
  }
  o = FullCloudOptions{};
  o.image_size = 0;
  EXPECT_THROW(fullCloud(box, o), std::invalid_argument);
  EXPECT_THROW(fullCloud(TriangleMesh{}, FullCloudOptions{}), std::invalid_argument);
  EXPECT_THROW(voxelDownsample({{0, 0, 0}, {1000, 1000, 1000}}, 1e-4), std::invalid_argument);
}

TEST(FullCloud, WateringCanCloudReachesBothHandlesAndStaysOnItsSurface) {
  const Category& cat = category("watering_can");
  const ObjectInstance can = cat.generate(GenerateOptions{}, Split::kTrain, 0);
  const auto cloud = fullCloud(can.surface, FullCloudOptions{});
  // Seen here: about 12 thousand points (0.42 x 0.18 x 0.34 m can, 5 mm voxels).
  EXPECT_GT(cloud.size(), 3000u);
  constexpr double kOnSurfaceTol = 0.004;  // m: voxel centroids on curved thin parts
  int far = 0;
  // distanceToSurface is brute force over ~10^5 triangles: check 300 points spread over the cloud.
  for (size_t i = 0; i < cloud.size(); i += cloud.size() / 300 + 1)
    if (distanceToSurface(can.surface, cloud[i]) > kOnSurfaceTol) ++far;
  EXPECT_EQ(far, 0);
  ASSERT_EQ(can.functional.size(), 2u);
  for (const FunctionalRegion& r : can.functional) {
    int near = 0;
    for (const auto& p : cloud) near += (p - r.centre).norm() < r.radius + 0.01;
    EXPECT_GT(near, 20) << r.name;
  }
  // The surface is closed and seen from all around: points below the spout side and above the top.
  const Eigen::AlignedBox3d b = can.surface.bounds();
  Eigen::AlignedBox3d cb;
  for (const auto& p : cloud) cb.extend(p);
  EXPECT_LT((cb.min() - b.min()).norm(), 0.01);
  EXPECT_LT((cb.max() - b.max()).norm(), 0.01);
}

// PCD as other tools write it: extra fields, organised clouds with NaNs, doubles, ascii,
// binary and binary_compressed (LZF, here as literal runs); malformed files refused by name.
class PcdReadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("dualpick_pcd_read_test_" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  void expectRefused(const std::string& name, const std::string& bytes, const std::string& needle) {
    const std::string path = write(name, bytes);
    try {
      readPcd(path);
      ADD_FAILURE() << name << ": read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  std::filesystem::path dir_;
};

template <class T>
std::string bytesOf(T v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof v);
}

TEST_F(PcdReadTest, ReadsTheFormatsOtherToolsWrite) {
  const std::string organised =
      "# organised, with colour\nVERSION 0.7\nFIELDS rgb x y z\nSIZE 4 4 4 4\nTYPE U F F F\nCOUNT 1 1 1 1\n"
      "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
      "7 0.1 0.2 0.3\n7 nan nan nan\n7 1 2 3\n\n7 -1 -2 -3\n";
  const auto a = readPcd(write("organised.pcd", organised));
  ASSERT_EQ(a.size(), 3u);  // the NaN point is no point
  EXPECT_LT((a[0] - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), kFloatTol);
  EXPECT_LT((a[2] - Eigen::Vector3d(-1, -2, -3)).norm(), kFloatTol);

  // Doubles after a three-value normal field, interleaved.
  std::string binary = "FIELDS normal x y z\nSIZE 4 8 8 8\nTYPE F F F F\nCOUNT 3 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                       "POINTS 2\nDATA binary\n";
  std::string planar;  // the same points field after field, for binary_compressed
  const double xyz[2][3] = {{0.5, -0.25, 1.5}, {2.0, 3.0, -4.0}};
  for (int i = 0; i < 2; ++i) {
    binary += bytesOf(0.f) + bytesOf(0.f) + bytesOf(1.f);
    for (double c : xyz[i]) binary += bytesOf(c);
  }
  for (int i = 0; i < 2; ++i) planar += bytesOf(0.f) + bytesOf(0.f) + bytesOf(1.f);
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 2; ++i) planar += bytesOf(xyz[i][k]);
  std::string lzf;  // literal runs: a control byte n < 32, then n + 1 bytes
  for (std::size_t at = 0; at < planar.size(); at += 32) {
    const std::string run = planar.substr(at, 32);
    lzf += static_cast<char>(run.size() - 1) + run;
  }
  std::string compressed = binary.substr(0, binary.find("DATA")) + "DATA binary_compressed\n" +
                           bytesOf(static_cast<std::uint32_t>(lzf.size())) +
                           bytesOf(static_cast<std::uint32_t>(planar.size())) + lzf;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"binary.pcd", binary}, {"packed.pcd", compressed}}) {
    const auto b = readPcd(write(name, text));
    ASSERT_EQ(b.size(), 2u) << name;
    for (int i = 0; i < 2; ++i) EXPECT_EQ(b[static_cast<std::size_t>(i)], Eigen::Vector3d(xyz[i][0], xyz[i][1], xyz[i][2])) << name;
  }
}

TEST_F(PcdReadTest, MalformedFilesAreRefusedNamingTheFileAndTheProblem) {
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  expectRefused("short.pcd", head + "DATA binary\n" + bytesOf(1.f), "data bytes");
  expectRefused("few.pcd", head + "DATA ascii\n1 2 3\n", "holds 1 points");
  expectRefused("word.pcd", head + "DATA ascii\n1 2 3\n1 two 3\n", "'two' is not a number");
  expectRefused("values.pcd", head + "DATA ascii\n1 2 3\n1 2\n", "has 2 values");
  expectRefused("sizes.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 0\nDATA ascii\n", "SIZE 2");
  expectRefused("type.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F U F\nPOINTS 0\nDATA ascii\n", "field 'y'");
  expectRefused("width.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 2\nDATA ascii\n", "WIDTH x HEIGHT");
  expectRefused("huge.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 99999999999\nDATA binary\n", "more than");
  expectRefused("data.pcd", head + "DATA zip\n", "DATA 'zip'");
  expectRefused("packed.pcd", head + "DATA binary_compressed\n" + bytesOf(std::uint32_t{10}) + bytesOf(std::uint32_t{24}) + std::string("\x03") + "abc",
                "shorter than");
  expectRefused("no_z.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 0\nDATA ascii\n", "no 'z' field");
}

TEST(Pcd, RoundTripKeepsPointsAndWritesAtomically) {
  // Per process: two test runs on one machine must not share it.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dualpick_pcd_test_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "cloud.pcd").string();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(0.001 * i, -0.5 + 0.002 * i, std::sin(0.1 * i));
  writePcd(path, pts);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const auto back = readPcd(path);
  ASSERT_EQ(back.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_LT((back[i] - pts[i]).norm(), kFloatTol);

  writePcd(path, {});
  EXPECT_TRUE(readPcd(path).empty());

  try {
    readPcd((dir / "missing.pcd").string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pcd"), std::string::npos);
  }
  const std::string junk = (dir / "junk.pcd").string();
  std::ofstream(junk) << "this is not a point cloud\n";
  try {
    readPcd(junk);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.pcd"), std::string::npos);
  }
  try {
    writePcd((dir / "no_such_dir" / "x.pcd").string(), pts);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.pcd"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dualpick::objects
