#include "dualpick/core/collision/collision_checker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <string>

#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick_test_paths.h"

namespace dualpick::collision {
namespace {

using kinematics::RobotModel;

constexpr double kExactTol = 1e-6;     // closed-form distances between separated primitives
constexpr double kPenetrationTol = 1e-3;  // EPA penetration depth estimates
constexpr double kPointTol = 1e-4;     // witness points
constexpr unsigned kSeed = 20240611;

// A root with two links on prismatic joints along x; `geometry_a/b` are <collision> bodies.
std::string twoLinkUrdf(const std::string& geometry_a, const std::string& geometry_b) {
  return R"(<robot name="pair"><link name="base"/>
    <link name="a">)" + geometry_a + R"(</link>
    <link name="b">)" + geometry_b + R"(</link>
    <joint name="ja" type="prismatic"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/>
      <limit lower="-5" upper="5" effort="1" velocity="1"/></joint>
    <joint name="jb" type="prismatic"><parent link="base"/><child link="b"/><axis xyz="1 0 0"/>
      <limit lower="-5" upper="5" effort="1" velocity="1"/></joint>
  </robot>)";
}

std::string sphere(double r) {
  return "<collision name=\"s\"><geometry><sphere radius=\"" + std::to_string(r) + "\"/></geometry></collision>";
}
std::string box(double edge) {
  const std::string e = std::to_string(edge);
  return "<collision name=\"bx\"><geometry><box size=\"" + e + " " + e + " " + e + "\"/></geometry></collision>";
}
// A capsule along z: radius r, cylindrical part `length`.
std::string capsule(double r, double length) {
  return "<collision name=\"c_capsule\"><geometry><cylinder radius=\"" + std::to_string(r) + "\" length=\"" +
         std::to_string(length) + "\"/></geometry></collision>";
}

CollisionOptions wideOptions() {
  CollisionOptions options;
  options.rigid_groups.clear();
  options.max_distance = 2.0;
  options.exclude_within_joints = 1;  // links on sibling joints (2 apart) are checked
  return options;
}

// Distance between links a and b placed at x = xa and x = xb.
double pairDistance(const std::string& urdf, double xa, double xb) {
  const RobotModel model = RobotModel::fromUrdfString(urdf, "pair.urdf");
  CollisionChecker checker(model, Environment{}, wideOptions());
  EXPECT_EQ(checker.selfPairCount(), 1u);
  checker.setLinkPoses(kinematics::linkPoses(model, Eigen::Vector2d(xa, xb)));
  const DistanceResult result = checker.minDistance();
  EXPECT_EQ(checker.inCollision(), result.distance < 0.0);
  return result.distance;
}

TEST(CollisionChecker, SpheresAtKnownDistances) {
  const std::string urdf = twoLinkUrdf(sphere(0.1), sphere(0.2));
  EXPECT_NEAR(pairDistance(urdf, 0.0, 1.0), 0.7, kExactTol);
  EXPECT_NEAR(pairDistance(urdf, -0.2, 0.3), 0.2, kExactTol);
  const double overlap = pairDistance(urdf, 0.0, 0.25);
  EXPECT_LT(overlap, 0.0);
  EXPECT_NEAR(overlap, -0.05, kPenetrationTol);
}

TEST(CollisionChecker, BoxesAtKnownDistances) {
  const std::string urdf = twoLinkUrdf(box(0.2), box(0.4));
  EXPECT_NEAR(pairDistance(urdf, 0.0, 0.8), 0.5, kExactTol);
  const double overlap = pairDistance(urdf, 0.0, 0.28);
  EXPECT_LT(overlap, 0.0);
  EXPECT_NEAR(overlap, -0.02, kPenetrationTol);
}

TEST(CollisionChecker, CapsulesAtKnownDistances) {
  const std::string urdf = twoLinkUrdf(capsule(0.05, 0.4), capsule(0.05, 0.4));
  EXPECT_NEAR(pairDistance(urdf, 0.0, 0.5), 0.4, kExactTol);
  const double overlap = pairDistance(urdf, 0.0, 0.08);
  EXPECT_LT(overlap, 0.0);
  EXPECT_NEAR(overlap, -0.02, kPenetrationTol);
}

TEST(CollisionChecker, DistancesBeyondMaxDistanceAreCapped) {
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf(sphere(0.1), sphere(0.1)), "pair.urdf");
  CollisionOptions options = wideOptions();
  options.max_distance = 0.5;
  CollisionChecker checker(model, Environment{}, options);
  checker.setLinkPoses(kinematics::linkPoses(model, Eigen::Vector2d(0.0, 3.0)));
  EXPECT_DOUBLE_EQ(checker.minDistance().distance, 0.5);
  std::vector<double> per_link;
  checker.linkDistances(per_link);
  ASSERT_EQ(per_link.size(), 3u);
  for (double d : per_link) EXPECT_DOUBLE_EQ(d, 0.5);
  EXPECT_FALSE(checker.inCollision());
}

// The cheap bounds that keep pairs from GJK (a box's face axes, a cylinder's capsule) must never
// cull a pair that is nearer than the threshold: a checker whose max_distance is small reports
// every distance below it as the uncapped checker does, on turned shapes at random.
TEST(CollisionChecker, BoundsBeforeGjkNeverCullANearerPair) {
  const auto turned = [](const std::string& geometry, const Eigen::Vector3d& rpy) {
    return "<collision name=\"t\"><origin rpy=\"" + std::to_string(rpy.x()) + " " + std::to_string(rpy.y()) + " " +
           std::to_string(rpy.z()) + "\"/><geometry>" + geometry + "</geometry></collision>";
  };
  const std::string box_a = "<box size=\"0.12 0.05 0.2\"/>", box_b = "<box size=\"0.3 0.02 0.08\"/>";
  const std::string cylinder = "<cylinder radius=\"0.04\" length=\"0.15\"/>";
  const std::string capsule = "<cylinder radius=\"0.03\" length=\"0.1\"/>";  // named *_capsule below
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {box_a, box_b}, {cylinder, box_a}, {cylinder, cylinder}, {cylinder, capsule}};
  constexpr double kSmall = 0.03;  // m, the capped checker's max_distance
  std::mt19937 rng(kSeed + 2);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), gap(0.0, 0.4);
  int below = 0;
  for (const auto& [ga, gb] : pairs) {
    for (int n = 0; n < 150; ++n) {
      std::string a = turned(ga, {angle(rng), angle(rng), angle(rng)});
      std::string b = turned(gb, {angle(rng), angle(rng), angle(rng)});
      if (gb == capsule) b.replace(b.find("name=\"t\""), 8, "name=\"t_capsule\"");
      const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf(a, b), "pair.urdf");
      CollisionOptions capped = wideOptions();
      capped.max_distance = kSmall;
      CollisionChecker wide(model, Environment{}, wideOptions()), small(model, Environment{}, capped);
      const auto poses = kinematics::linkPoses(model, Eigen::Vector2d(0.0, gap(rng)));
      wide.setLinkPoses(poses);
      small.setLinkPoses(poses);
      const double exact = wide.minDistance().distance;
      if (exact <= 0.0) continue;  // bounds only cull separated pairs
      if (exact < kSmall) ++below;
      EXPECT_NEAR(small.minDistance().distance, std::min(exact, kSmall), kExactTol) << ga << " / " << gb << ", sample " << n;
    }
  }
  EXPECT_GT(below, 40);  // enough pairs nearer than the threshold to catch an over-eager bound
}

// base -r1- l1 -r2- l2 -r3- l3 =fixed= l3tip, every link a small sphere far from the others.
const char* kChainUrdf = R"(<robot name="chain">
  <link name="l0"><collision name="s"><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="l1"><collision name="s"><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="l2"><collision name="s"><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="l3"><collision name="s"><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="l3tip"><collision name="s"><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="r1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 1"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="r2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 1"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="r3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 1"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="l3"/><child link="l3tip"/><origin xyz="0 0 1"/></joint>
</robot>)";

TEST(CollisionChecker, AdjacencyExclusionCountsMovableJoints) {
  const RobotModel model = RobotModel::fromUrdfString(kChainUrdf, "chain.urdf");
  // Movable joints between: l0-l1 1, l0-l2 2, l0-l3 3, l1-l2 1, l1-l3 2, l2-l3 1, l3-l3tip 0,
  // and l3tip like l3 against the others.
  // exclude_within_joints = N checks pairs more than N joints apart; welded ones never.
  // N = 1: l0-l2, l0-l3, l1-l3, l0-tip, l1-tip; N = 2: l0-l3, l0-tip.
  for (const auto& [within, count] : std::map<int, size_t>{{0, 9}, {1, 5}, {2, 2}, {3, 0}}) {
    CollisionOptions options = wideOptions();
    options.exclude_within_joints = within;
    CollisionChecker checker(model, Environment{}, options);
    EXPECT_EQ(checker.selfPairCount(), count) << "exclude_within_joints = " << within;
  }
  CollisionOptions options = wideOptions();
  options.exclude_within_joints = 1;
  options.excluded_pairs = {{"l3tip", "l0"}};
  EXPECT_EQ(CollisionChecker(model, Environment{}, options).selfPairCount(), 4u);
}

TEST(CollisionChecker, ExcludedPairsAreNotReported) {
  const RobotModel model = RobotModel::fromUrdfString(kChainUrdf, "chain.urdf");
  CollisionOptions options = wideOptions();
  options.exclude_within_joints = 1;
  CollisionChecker checker(model, Environment{}, options);
  // r2 = pi turns l2 back down its own column: l3 lands on l1 and l3tip on l0 (-0.02 each).
  const Eigen::Vector3d folded_q(0.0, M_PI, 0.0);
  checker.setLinkPoses(kinematics::linkPoses(model, folded_q));
  const DistanceResult folded = checker.minDistance();
  EXPECT_NEAR(folded.distance, -0.02, kPenetrationTol);
  const std::string pair = folded.first + "-" + folded.second;
  EXPECT_TRUE(pair == "l1-l3" || pair == "l0-l3tip") << pair;
  options.excluded_pairs = {{"l3", "l1"}, {"l0", "l3tip"}};
  CollisionChecker without(model, Environment{}, options);
  without.setLinkPoses(kinematics::linkPoses(model, folded_q));
  EXPECT_GT(without.minDistance().distance, 0.0);
  EXPECT_FALSE(without.inCollision());
}

// An arm link and a palm with two fingers, all touching each other.
const char* kHandUrdf = R"(<robot name="hand"><link name="base"/>
  <link name="arm"><collision name="s"><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="palm"><collision name="s"><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="f1"><collision name="s"><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="f2"><collision name="s"><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="j0" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="arm"/><child link="palm"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="jf1" type="revolute"><parent link="palm"/><child link="f1"/><origin xyz="0.02 0 0.03"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="jf2" type="revolute"><parent link="palm"/><child link="f2"/><origin xyz="-0.02 0 0.03"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

TEST(CollisionChecker, RigidGroupExcludesPairsInsideTheSubtreeOnly) {
  const RobotModel model = RobotModel::fromUrdfString(kHandUrdf, "hand.urdf");
  CollisionOptions options = wideOptions();
  options.exclude_within_joints = 1;
  // Pairs more than 1 joint apart: arm-f1, arm-f2, f1-f2.
  EXPECT_EQ(CollisionChecker(model, Environment{}, options).selfPairCount(), 3u);
  CollisionChecker plain(model, Environment{}, options);
  plain.setLinkPoses(kinematics::linkPoses(model, Eigen::VectorXd::Zero(4)));
  EXPECT_LT(plain.minDistance().distance, 0.0);  // the fingers overlap
  options.rigid_groups = {"palm"};
  CollisionChecker grouped(model, Environment{}, options);
  EXPECT_EQ(grouped.selfPairCount(), 2u);  // f1-f2 gone, arm-f1 and arm-f2 stay
  grouped.setLinkPoses(kinematics::linkPoses(model, Eigen::VectorXd::Zero(4)));
  EXPECT_GT(grouped.minDistance().distance, 0.0);
}

TEST(CollisionChecker, EnvironmentBoxVersusCapsuleLink) {
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf(capsule(0.05, 0.4), ""), "pair.urdf");
  Eigen::Isometry3d T_root_box = Eigen::Isometry3d::Identity();
  T_root_box.translation() = Eigen::Vector3d(0.0, 0.0, -0.6);  // a 0.5 m slab, top at z = -0.35
  // The capsule (centre at the origin) reaches down to z = -0.2 - 0.05: a 0.1 m gap.
  Environment lower;
  lower.addBox("slab", T_root_box, Eigen::Vector3d(2.0, 2.0, 0.5));
  CollisionChecker gap(model, lower, wideOptions());
  EXPECT_EQ(gap.selfPairCount(), 0u);  // b has no geometry
  EXPECT_EQ(gap.environmentPairCount(), 1u);
  gap.setLinkPoses(kinematics::linkPoses(model, Eigen::Vector2d(0.3, 0.0)));
  const DistanceResult result = gap.minDistance();
  EXPECT_NEAR(result.distance, 0.1, kExactTol);
  EXPECT_EQ(result.first, "a");
  EXPECT_EQ(result.second, "slab");
  EXPECT_NEAR(result.point_first.z(), -0.25, kPointTol);
  EXPECT_NEAR(result.point_second.z(), -0.35, kPointTol);
  EXPECT_NEAR(result.point_first.x(), 0.3, kPointTol);
  // The slab top at -0.23 is 2 cm into the capsule.
  Environment into;
  T_root_box.translation().z() = -0.48;
  into.addBox("slab", T_root_box, Eigen::Vector3d(2.0, 2.0, 0.5));
  CollisionChecker pen(model, into, wideOptions());
  pen.setLinkPoses(kinematics::linkPoses(model, Eigen::Vector2d(0.3, 0.0)));
  EXPECT_NEAR(pen.minDistance().distance, -0.02, kPenetrationTol);
  EXPECT_TRUE(pen.inCollision());
}

// The closed form for round shapes against boxes agrees with FCL's GJK on the same box given as a
// convex hull, at random poses (separated pairs exactly, penetrating ones in sign).
TEST(CollisionChecker, CapsuleVersusBoxClosedFormMatchesConvexHull) {
  constexpr double kGjkTol = 2e-4;  // m, libccd's GJK stops this far above the true distance
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf(capsule(0.04, 0.3), ""), "pair.urdf");
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto randomPose = [&](double spread) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    T.translation() = spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
    return T;
  };
  int separated = 0, penetrating = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d T_box = randomPose(0.0);
    const Eigen::Vector3d size(0.3 + 0.2 * u(rng), 0.2 + 0.1 * u(rng), 0.1 + 0.05 * u(rng));
    std::vector<Eigen::Vector3d> corners;
    for (int c = 0; c < 8; ++c)
      corners.push_back(0.5 * Eigen::Vector3d((c & 1 ? 1 : -1) * size.x(), (c & 2 ? 1 : -1) * size.y(),
                                              (c & 4 ? 1 : -1) * size.z()));
    Environment as_box, as_hull;
    as_box.addBox("b", T_box, size);
    as_hull.addConvex("b", corners, T_box);
    CollisionChecker closed(model, as_box, wideOptions()), gjk(model, as_hull, wideOptions());
    std::vector<Eigen::Isometry3d> poses(model.links().size(), Eigen::Isometry3d::Identity());
    poses[static_cast<size_t>(model.linkIndex("a"))] = randomPose(0.4);
    closed.setLinkPoses(poses);
    gjk.setLinkPoses(poses);
    const DistanceResult a = closed.minDistance(), b = gjk.minDistance();
    if (b.distance > 1e-3) {
      ++separated;
      EXPECT_NEAR(a.distance, b.distance, kGjkTol) << "trial " << trial;
      EXPECT_LE(a.distance, b.distance + kExactTol) << "trial " << trial;  // GJK never undercuts the exact value
      EXPECT_NEAR((a.point_first - a.point_second).norm(), a.distance, kPointTol) << "trial " << trial;
    } else if (b.distance < -1e-3) {
      ++penetrating;
      EXPECT_LT(a.distance, 0.0) << "trial " << trial;
      EXPECT_TRUE(closed.inCollision());
    }
  }
  EXPECT_GT(separated, 50);
  EXPECT_GT(penetrating, 10);
}

TEST(CollisionChecker, SphereAndConvexObstacles) {
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf(sphere(0.1), ""), "pair.urdf");
  Environment env;
  env.addSphere("ball", Eigen::Vector3d(0.0, 1.0, 0.0), 0.2);
  // A unit cube's corners, shifted so that its face x = -0.5 lies at x = 1.5 - 0.5 = 1.0.
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back((i & 1) - 0.5, ((i >> 1) & 1) - 0.5, ((i >> 2) & 1) - 0.5);
  Eigen::Isometry3d T_root_cube = Eigen::Isometry3d::Identity();
  T_root_cube.translation() = Eigen::Vector3d(1.5, 0.0, 0.0);
  env.addConvex("cube", corners, T_root_cube);
  EXPECT_EQ(env.size(), 2u);
  CollisionChecker checker(model, env, wideOptions());
  EXPECT_EQ(checker.environmentPairCount(), 2u);
  checker.setLinkPoses(kinematics::linkPoses(model, Eigen::Vector2d(0.0, 0.0)));
  std::vector<double> per_link;
  checker.linkDistances(per_link);
  EXPECT_NEAR(per_link[1], 0.7, kExactTol);  // ball: 1 - 0.1 - 0.2
  checker.setLinkPoses(kinematics::linkPoses(model, Eigen::Vector2d(0.6, 0.0)));
  checker.linkDistances(per_link);
  EXPECT_NEAR(per_link[1], 0.3, kExactTol);  // cube face at 1.0, sphere surface at 0.7
  const DistanceResult result = checker.minDistance();
  EXPECT_EQ(result.second, "cube");
}

TEST(CollisionChecker, PointCloudPlaneVersusSphere) {
  constexpr double kVoxel = 0.02;
  constexpr double kRadius = 0.1;
  constexpr double kHeight = 0.3;
  const RobotModel model = RobotModel::fromUrdfString(
      R"(<robot name="ball"><link name="base"/>
        <link name="ball"><collision name="s"><geometry><sphere radius="0.1"/></geometry></collision></link>
        <joint name="lift" type="prismatic"><parent link="base"/><child link="ball"/><axis xyz="0 0 1"/>
          <limit lower="-5" upper="5" effort="1" velocity="1"/></joint></robot>)",
      "ball.urdf");
  std::vector<Eigen::Vector3d> plane;
  for (int i = -50; i <= 50; ++i) {
    for (int j = -50; j <= 50; ++j) plane.emplace_back(0.01 * i, 0.01 * j, 0.0);
  }
  Environment env;
  env.addPointCloud("kinect", plane, kVoxel);
  CollisionChecker checker(model, env, wideOptions());
  checker.setLinkPoses(kinematics::linkPoses(model, Eigen::VectorXd::Constant(1, kHeight)));
  DistanceResult result = checker.minDistance();
  EXPECT_NEAR(result.distance, kHeight - kRadius - kVoxel / 2, kVoxel);
  EXPECT_EQ(result.second, "kinect");
  std::vector<double> per_link;
  checker.linkDistances(per_link);
  EXPECT_NEAR(per_link[1], result.distance, kExactTol);
  // Sunk to its centre into the plane: penetrating.
  checker.setLinkPoses(kinematics::linkPoses(model, Eigen::VectorXd::Constant(1, 0.05)));
  EXPECT_LT(checker.minDistance().distance, 0.0);
  EXPECT_TRUE(checker.inCollision());
}

TEST(CollisionChecker, LinkDistancesPerLink) {
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf(sphere(0.1), sphere(0.1)), "pair.urdf");
  Environment env;
  env.addSphere("ball", Eigen::Vector3d(0.0, 0.5, 0.0), 0.1);
  CollisionChecker checker(model, env, wideOptions());
  checker.setLinkPoses(kinematics::linkPoses(model, Eigen::Vector2d(0.0, 1.0)));
  std::vector<double> per_link;
  checker.linkDistances(per_link);
  ASSERT_EQ(per_link.size(), 3u);
  EXPECT_DOUBLE_EQ(per_link[0], 2.0);        // base: no geometry, max_distance
  EXPECT_NEAR(per_link[1], 0.3, kExactTol);  // a: the ball beats b (0.8)
  EXPECT_NEAR(per_link[2], 0.8, kExactTol);  // b: a beats the ball (sqrt(1.25) - 0.2)
  EXPECT_NEAR(checker.minDistance().distance, 0.3, kExactTol);
}

TEST(CollisionChecker, BadOptionsAndObstaclesThrowNamingThem) {
  const RobotModel model = RobotModel::fromUrdfString(kHandUrdf, "hand.urdf");
  auto message = [&](const CollisionOptions& options) {
    try {
      CollisionChecker checker(model, Environment{}, options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  CollisionOptions options = wideOptions();
  options.rigid_groups = {"ghost_hand"};
  EXPECT_NE(message(options).find("ghost_hand"), std::string::npos) << message(options);
  options = wideOptions();
  options.excluded_pairs = {{"palm", "phantom_link"}};
  EXPECT_NE(message(options).find("phantom_link"), std::string::npos) << message(options);
  options = wideOptions();
  options.max_distance = -1.0;
  EXPECT_NE(message(options).find("max_distance"), std::string::npos) << message(options);
  // The real robot's defaults name links this robot lacks.
  EXPECT_NE(message(CollisionOptions{}).find("arm1_8"), std::string::npos) << message(CollisionOptions{});

  Environment env;
  try {
    env.addSphere("pebble", Eigen::Vector3d::Zero(), -0.1);
    ADD_FAILURE() << "negative radius accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pebble"), std::string::npos) << e.what();
  }
  env.addBox("table", Eigen::Isometry3d::Identity(), Eigen::Vector3d::Ones());
  try {
    env.addBox("table", Eigen::Isometry3d::Identity(), Eigen::Vector3d::Ones());
    ADD_FAILURE() << "duplicate name accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("table"), std::string::npos) << e.what();
  }
  try {
    env.addPointCloud("cloud", {Eigen::Vector3d::Zero()}, 0.0);
    ADD_FAILURE() << "zero voxel accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("voxel"), std::string::npos) << e.what();
  }
  CollisionChecker checker(model, Environment{}, wideOptions());
  EXPECT_THROW(checker.setLinkPoses(std::vector<Eigen::Isometry3d>(2)), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// The real robot

// sim::SimOptions{}.home (include/dualpick/sim/sim_options.h); core tests do not link sim.
const std::map<std::string, double> kHome = {
    {"j_arm1_1", 0.35}, {"j_arm1_2", -0.43}, {"j_arm1_3", 1.29},  {"j_arm1_4", -0.77},
    {"j_arm1_5", -1.68}, {"j_arm1_6", -1.13}, {"j_arm1_7", -0.04}, {"j_arm2_1", -0.35},
    {"j_arm2_2", 0.43},  {"j_arm2_3", -1.29}, {"j_arm2_4", 0.77},  {"j_arm2_5", 1.68},
    {"j_arm2_6", 1.13},  {"j_arm2_7", 0.04}};
const char* kArmJoints[14] = {"j_arm1_1", "j_arm1_2", "j_arm1_3", "j_arm1_4", "j_arm1_5", "j_arm1_6", "j_arm1_7",
                              "j_arm2_1", "j_arm2_2", "j_arm2_3", "j_arm2_4", "j_arm2_5", "j_arm2_6", "j_arm2_7"};
// DESIGN.md's table1 start: scenarios/demo_motion.yaml, 'lift' first row.
constexpr double kTable1Start[14] = {-0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485,
                                     0.0841,  0.6598,  0.0445, 1.7198,  -0.5771, -0.6331, 1.1797};

Eigen::VectorXd armConfiguration(const RobotModel& model, const double (&values)[14]) {
  Eigen::VectorXd q = model.zeroConfiguration();
  for (int i = 0; i < 14; ++i) q[model.joints()[static_cast<size_t>(model.jointIndex(kArmJoints[i]))].q_index] = values[i];
  model.applyMimic(q);
  return q;
}

Eigen::VectorXd homeConfiguration(const RobotModel& model) {
  double values[14];
  for (int i = 0; i < 14; ++i) values[i] = kHome.at(kArmJoints[i]);
  return armConfiguration(model, values);
}

// The table of DESIGN.md: top at z = 0.80 m, x in [0.55, 1.35], y in [-0.7, 0.7], 4 cm thick.
Environment tableEnvironment() {
  Environment env;
  Eigen::Isometry3d T_world_table = Eigen::Isometry3d::Identity();
  T_world_table.translation() = Eigen::Vector3d(0.95, 0.0, 0.80 - 0.02);
  env.addBox("table", T_world_table, Eigen::Vector3d(0.80, 1.40, 0.04));
  return env;
}

// Every joint uniform within its limits, mimic joints applied.
Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng) {
  const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lower[i], upper[i])(rng);
  model.applyMimic(q);
  return q;
}

class RealRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP() << "no robot URDF at " << test::kRobotUrdf;
    model_ = std::make_unique<RobotModel>(RobotModel::fromUrdfFile(test::kRobotUrdf));
  }
  std::unique_ptr<RobotModel> model_;
};

TEST_F(RealRobot, HomeIsFreeOfSelfCollisionAndClearOfTheTable) {
  CollisionChecker self(*model_, Environment{});
  EXPECT_GT(self.selfPairCount(), 0u);
  self.setLinkPoses(kinematics::linkPoses(*model_, homeConfiguration(*model_)));
  const DistanceResult result = self.minDistance();
  EXPECT_GT(result.distance, 0.0) << result.first << " - " << result.second;
  EXPECT_FALSE(self.inCollision());

  CollisionChecker with_table(*model_, tableEnvironment());
  with_table.setLinkPoses(kinematics::linkPoses(*model_, homeConfiguration(*model_)));
  const DistanceResult table = with_table.minDistance();
  EXPECT_GT(table.distance, 0.0) << table.first << " - " << table.second;
}

TEST_F(RealRobot, Table1StartIsFreeOfSelfCollision) {
  CollisionChecker checker(*model_, Environment{});
  checker.setLinkPoses(kinematics::linkPoses(*model_, armConfiguration(*model_, kTable1Start)));
  const DistanceResult result = checker.minDistance();
  EXPECT_GT(result.distance, 0.0) << result.first << " - " << result.second;
}

TEST_F(RealRobot, ForearmFoldedIntoTheTorsoCollides) {
  // Found once by a random search over the left arm (std::mt19937 seed 7, joints uniform in
  // their limits, the right arm at home; draw 209): the left forearm (arm1_6) is 16.6 cm deep in
  // the torso. Kept by hand.
  constexpr double kFolded[14] = {-3.032, -0.592, 1.825, -2.244, -0.484, -1.032, -0.778,
                                  -0.35,  0.43,   -1.29, 0.77,   1.68,   1.13,   0.04};
  CollisionChecker checker(*model_, Environment{});
  checker.setLinkPoses(kinematics::linkPoses(*model_, armConfiguration(*model_, kFolded)));
  const DistanceResult result = checker.minDistance();
  EXPECT_LT(result.distance, 0.0);
  EXPECT_TRUE(checker.inCollision());
  EXPECT_EQ(result.first, "torso_2");
  // The forearm itself is inside (the deepest pair may be its hand, depending on the depth
  // estimate of box pairs).
  std::vector<double> per_link;
  checker.linkDistances(per_link);
  EXPECT_LT(per_link[static_cast<size_t>(model_->linkIndex("arm1_6"))], 0.0);
}

TEST_F(RealRobot, MinDistanceIsTheSmallestLinkDistance) {
  CollisionChecker checker(*model_, tableEnvironment());
  std::mt19937 rng(kSeed);
  constexpr int kConfigurations = 200;
  std::vector<double> per_link;
  for (int n = 0; n < kConfigurations; ++n) {
    const Eigen::VectorXd q = randomConfiguration(*model_, rng);
    checker.setLinkPoses(kinematics::linkPoses(*model_, q));
    checker.linkDistances(per_link);
    const DistanceResult result = checker.minDistance();
    const double smallest = *std::min_element(per_link.begin(), per_link.end());
    EXPECT_NEAR(result.distance, smallest, kExactTol) << "configuration " << n;
    EXPECT_EQ(checker.inCollision(), result.distance < 0.0) << "configuration " << n;
  }
}

// The hands' links are culled together (a rigid group's sphere); the same pairs excluded one by
// one, with no group, cull link by link. Both must give the same distances.
TEST_F(RealRobot, GroupCullingGivesTheLinkByLinkDistances) {
  const CollisionOptions grouped_options;
  CollisionOptions listed_options = grouped_options;
  listed_options.rigid_groups.clear();
  const std::vector<std::string> link_names = [&] {
    std::vector<std::string> names;
    for (const auto& l : model_->links()) names.push_back(l.name);
    return names;
  }();
  // Links under each group root (a link's ancestors include the root), pairwise excluded.
  for (const auto& root : grouped_options.rigid_groups) {
    std::vector<std::string> members;
    for (size_t i = 0; i < link_names.size(); ++i) {
      int x = static_cast<int>(i);
      while (x != -1 && model_->links()[static_cast<size_t>(x)].name != root) {
        const int joint = model_->links()[static_cast<size_t>(x)].parent_joint;
        x = joint < 0 ? -1 : model_->joints()[static_cast<size_t>(joint)].parent_link;
      }
      if (x != -1) members.push_back(link_names[i]);
    }
    ASSERT_GT(members.size(), 5u) << root;
    for (size_t a = 0; a < members.size(); ++a)
      for (size_t b = a + 1; b < members.size(); ++b) listed_options.excluded_pairs.emplace_back(members[a], members[b]);
  }
  const Environment table = tableEnvironment();
  CollisionChecker grouped(*model_, table, grouped_options);
  CollisionChecker listed(*model_, table, listed_options);
  ASSERT_EQ(grouped.selfPairCount(), listed.selfPairCount());

  std::mt19937 rng(kSeed + 1);
  constexpr int kConfigurations = 300;
  std::vector<double> a, b;
  int near_hand = 0;  // configurations where a hand link has something within max_distance
  const auto left_hand = static_cast<size_t>(model_->linkIndex("left_hand_LFP1_3"));
  const auto right_hand = static_cast<size_t>(model_->linkIndex("right_hand_k"));
  for (int n = 0; n < kConfigurations; ++n) {
    const Eigen::VectorXd q = randomConfiguration(*model_, rng);
    const auto poses = kinematics::linkPoses(*model_, q);
    grouped.setLinkPoses(poses);
    listed.setLinkPoses(poses);
    grouped.linkDistances(a);
    listed.linkDistances(b);
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], kExactTol) << link_names[k] << ", configuration " << n;
    EXPECT_NEAR(grouped.minDistance().distance, listed.minDistance().distance, kExactTol) << "configuration " << n;
    EXPECT_EQ(grouped.inCollision(), listed.inCollision()) << "configuration " << n;
    if (a[left_hand] < grouped_options.max_distance || a[right_hand] < grouped_options.max_distance) ++near_hand;
  }
  EXPECT_GT(near_hand, kConfigurations / 10);  // the hands' culling was exercised, not only skipped
}

// Small obstacles are culled in groups of neighbours (an object's spheres); one checker per
// obstacle, where no group forms, must give the same per-link distances.
TEST_F(RealRobot, ObstacleGroupsGiveTheOneByOneDistances) {
  std::mt19937 rng(kSeed + 3);
  // Six objects of ten spheres each (8 cm across) where the arms pass; a short cap, as the
  // planner's, so that groups are culled.
  std::uniform_real_distribution<double> x(0.2, 0.7), y(-0.5, 0.5), z(0.7, 1.3), r(0.005, 0.02), jitter(-0.04, 0.04);
  Environment all;
  std::vector<CollisionChecker> alone;
  CollisionOptions options;
  options.max_distance = 0.05;
  Eigen::Vector3d object = Eigen::Vector3d::Zero();
  for (int k = 0; k < 60; ++k) {
    if (k % 10 == 0) object = Eigen::Vector3d(x(rng), y(rng), z(rng));
    const Eigen::Vector3d c = object + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    const double radius = r(rng);
    all.addSphere("s" + std::to_string(k), c, radius);
    Environment one;
    one.addSphere("s", c, radius);
    alone.emplace_back(*model_, one, options);
  }
  CollisionChecker grouped(*model_, all, options);
  std::vector<double> a, b;
  int near = 0;
  for (int n = 0; n < 300; ++n) {
    const Eigen::VectorXd q = randomConfiguration(*model_, rng);
    const auto poses = kinematics::linkPoses(*model_, q);
    grouped.setLinkPoses(poses);
    grouped.linkDistances(a);
    std::vector<double> expected(a.size(), std::numeric_limits<double>::infinity());
    for (auto& c : alone) {
      c.setLinkPoses(poses);
      c.linkDistances(b);
      for (size_t k = 0; k < b.size(); ++k) expected[k] = std::min(expected[k], b[k]);
    }
    for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], expected[k], kExactTol) << "link " << k << ", configuration " << n;
    EXPECT_NEAR(grouped.minDistance().distance, *std::min_element(expected.begin(), expected.end()), kExactTol);
    for (size_t k = 0; k < a.size(); ++k) near += expected[k] < options.max_distance ? 1 : 0;
  }
  EXPECT_GT(near, 100);  // link distances below the cap, where a wrong group sphere would show
}

}  // namespace
}  // namespace dualpick::collision
