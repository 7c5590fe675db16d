// The spray-bottle family: its splits, byte-identical output, plausible masses, a closed surface,
// a trigger that can travel towards the neck, ground-truth grasps on the neck and the body, and
// instances that stand on the simulated table.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/convex_decomposition.h"
#include "dualpick/core/objects/object_io.h"
#include "dualpick/core/objects/ray_cast.h"
#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/object_mjcf.h"
#include "dualpick/sim/rest_check.h"
#include "dualpick_test_paths.h"

namespace dualpick::objects {
namespace {

constexpr double kMinMass = 0.3, kMaxMass = 0.9;  // kg: real trigger spray bottles
constexpr double kUnitTol = 1e-9;
constexpr double kNeckContactTol = 0.02;   // m: the SVH's palm contact to the neck's surface
constexpr double kSurfaceContactTol = 0.01;  // m: each hand's contact to the meshed surface
constexpr double kCoverageTol = 0.004;     // m: surface to collision model (the fillets stick out)

const std::vector<ObjectInstance>& instances(Split split) {
  static std::map<int, std::vector<ObjectInstance>> cache;
  auto& entry = cache[static_cast<int>(split)];
  if (entry.empty()) entry = generateSplit(category("spray_bottle"), GenerateOptions{}, split);
  return entry;
}

std::vector<const ObjectInstance*> allInstances() {
  std::vector<const ObjectInstance*> all;
  for (const Split split : {Split::kTrain, Split::kTest})
    for (const auto& o : instances(split)) all.push_back(&o);
  return all;
}

const ConvexPart& partNamed(const ObjectInstance& o, const std::string& name) {
  for (const auto& part : o.collision)
    if (part.name == name) return part;
  throw std::runtime_error(o.name + ": no collision part '" + name + "'");
}

const FunctionalRegion& regionNamed(const ObjectInstance& o, const std::string& name) {
  for (const auto& region : o.functional)
    if (region.name == name) return region;
  throw std::runtime_error(o.name + ": no functional region '" + name + "'");
}

Eigen::Vector3d meanPoint(const ConvexPart& part) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : part.points) sum += p;
  return sum / static_cast<double>(part.points.size());
}

// The neck's axis: the mean of its collision points in x, y (it is upright).
Eigen::Vector2d neckAxis(const ObjectInstance& o) { return meanPoint(partNamed(o, "neck")).head<2>(); }

TEST(SprayBottle, IsRegisteredWithTwelveTrainAndSixTestInstances) {
  const Category& c = category("spray_bottle");
  EXPECT_EQ(c.name, "spray_bottle");
  EXPECT_EQ(c.shape_space_instances, 12);
  EXPECT_EQ(c.shape_space_canonical, "symmetric_chamfer");
  ASSERT_EQ(instances(Split::kTrain).size(), 12u);
  ASSERT_EQ(instances(Split::kTest).size(), 6u);
  EXPECT_EQ(instances(Split::kTrain)[3].name, "spray_bottle_train_03");
  EXPECT_EQ(instances(Split::kTest)[5].name, "spray_bottle_test_05");
  for (const ObjectInstance* o : allInstances()) EXPECT_EQ(o->category, "spray_bottle") << o->name;
}

// Byte identity per seed is CategoryTest's (categories_test.cc); here: the trigger survives the file.
TEST(SprayBottle, TheTriggerSurvivesTheObjectFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("dualpick_spray_bottle_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const ObjectInstance first = category("spray_bottle").generate({}, Split::kTest, 2);
  writeInstance(dir.string(), first);
  const ObjectInstance back = readInstance((dir / (first.name + ".json")).string());
  ASSERT_EQ(back.triggers.size(), 1u);
  EXPECT_EQ(back.triggers[0].part, "trigger");
  EXPECT_LT((back.triggers[0].axis - first.triggers[0].axis).norm(), 1e-12);
  EXPECT_EQ(back.triggers[0].stiffness, first.triggers[0].stiffness);
  EXPECT_EQ(back.triggers[0].travel, first.triggers[0].travel);
  std::filesystem::remove_all(dir);
}

TEST(SprayBottle, MassesAreThoseOfPartlyFilledBottles) {
  for (const ObjectInstance* o : allInstances()) {
    SCOPED_TRACE(o->name);
    EXPECT_GE(o->mass, kMinMass);
    EXPECT_LE(o->mass, kMaxMass);
    // The liquid sits low: the centre of mass is in the body's lower part.
    EXPECT_GT(o->com.z(), 0.0);
    EXPECT_LT(o->com.z(), 0.5 * o->parameters.at("body_height"));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(o->inertia);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST(SprayBottle, SurfaceIsOneClosedSolidOnTheRestingPlaneInsideItsParts) {
  for (const ObjectInstance* o : allInstances()) {
    SCOPED_TRACE(o->name);
    EXPECT_TRUE(isClosedManifold(o->surface));
    EXPECT_EQ(connectedComponents(o->surface), 1);
    EXPECT_NEAR(o->surface.bounds().min().z(), 0.0, GenerateOptions{}.mesh_cell);
    EXPECT_LT(coverageDistance(o->surface, o->collision, 2000, 3), kCoverageTol);
  }
}

TEST(SprayBottle, TheTriggerSlidesTowardsTheNeck) {
  for (const ObjectInstance* o : allInstances()) {
    SCOPED_TRACE(o->name);
    ASSERT_EQ(o->triggers.size(), 1u);
    const TriggerJoint& t = o->triggers[0];
    EXPECT_EQ(t.part, "trigger");
    const ConvexPart& trigger = partNamed(*o, t.part);
    EXPECT_NEAR(t.axis.norm(), 1.0, kUnitTol);
    // Perpendicular to the upright neck, pointing at its axis.
    EXPECT_NEAR(t.axis.z(), 0.0, kUnitTol);
    const Eigen::Vector2d to_neck = neckAxis(*o) - meanPoint(trigger).head<2>();
    EXPECT_GT(t.axis.head<2>().dot(to_neck.normalized()), 1.0 - kUnitTol);
    EXPECT_DOUBLE_EQ(t.travel, 0.008);
    EXPECT_DOUBLE_EQ(t.stiffness, 400.0);
    EXPECT_DOUBLE_EQ(t.preload, 1.0);
    EXPECT_DOUBLE_EQ(t.mass, 0.01);
    EXPECT_LT(t.mass, 0.1 * o->mass);
    // The trigger is a region a functional grasp touches.
    EXPECT_LT(regionNamed(*o, "trigger").distanceToCore(meanPoint(trigger)), 1e-9);
  }
}

TEST(SprayBottle, TheGapToTheNeckTakesTheWholeTravel) {
  for (const ObjectInstance* o : allInstances()) {
    SCOPED_TRACE(o->name);
    const TriggerJoint& t = o->triggers[0];
    const ConvexPart& trigger = partNamed(*o, t.part);
    // Collision model: the trigger pulled by its travel still stops short of the neck's hull,
    // and hangs above the body's.
    double trigger_far = -1e300, neck_near = 1e300, trigger_bottom = 1e300, body_top = -1e300;
    for (const auto& p : trigger.points) trigger_far = std::max(trigger_far, p.dot(t.axis));
    for (const auto& p : trigger.points) trigger_bottom = std::min(trigger_bottom, p.z());
    for (const auto& p : partNamed(*o, "neck").points) neck_near = std::min(neck_near, p.dot(t.axis));
    for (const auto& p : partNamed(*o, "body").points) body_top = std::max(body_top, p.z());
    EXPECT_GE(neck_near - trigger_far, t.travel);
    EXPECT_GT(trigger_bottom, body_top);
    // Surface: from inside the trigger towards the neck, the ray leaves the trigger and enters
    // the neck at least the travel later (across its lower and middle part, below the head).
    const MeshRayCaster caster(o->surface);
    double z_lo = 1e300, z_hi = -1e300;
    for (const auto& p : trigger.points) z_lo = std::min(z_lo, p.z()), z_hi = std::max(z_hi, p.z());
    for (const double f : {0.25, 0.5}) {
      Eigen::Vector3d inside = meanPoint(trigger);
      inside.z() = z_lo + f * (z_hi - z_lo);
      const auto exit = caster.intersect(inside, t.axis);
      ASSERT_TRUE(exit.has_value()) << f;
      const auto entry = caster.intersect(inside, t.axis, 1.0, exit->distance + 1e-6);
      ASSERT_TRUE(entry.has_value()) << f;
      EXPECT_GE(entry->distance - exit->distance, t.travel) << f;
    }
  }
}

TEST(SprayBottle, TheRightHandWrapsTheNeckFromBehindTheLeftHoldsTheBody) {
  for (const ObjectInstance* o : allInstances()) {
    SCOPED_TRACE(o->name);
    const HandGrasp& right = o->right;
    EXPECT_EQ(right.region, "neck");
    // Palm normal +x (the hand behind the neck), the bar upright.
    EXPECT_LT((right.T_object_grasp.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), kUnitTol);
    EXPECT_LT((right.T_object_grasp.linear().col(1) - Eigen::Vector3d::UnitZ()).norm(), kUnitTol);
    const Eigen::Vector3d contact = graspAnchor(right);
    const double neck_radius = o->parameters.at("neck_radius");
    EXPECT_LT(std::abs((contact.head<2>() - neckAxis(*o)).norm() - neck_radius), kNeckContactTol);
    EXPECT_LT(contact.x(), neckAxis(*o).x());  // on the neck's back
    EXPECT_LT(distanceToSurface(o->surface, contact), kSurfaceContactTol);
    EXPECT_LT(regionNamed(*o, "neck").distanceToCore(contact), regionNamed(*o, "neck").radius + neck_radius);

    const HandGrasp& left = o->left;
    EXPECT_EQ(left.region, "body");
    EXPECT_LT(distanceToSurface(o->surface, graspAnchor(left)), kSurfaceContactTol);
    // Both palms outside the object.
    for (const HandGrasp* g : {&left, &right})
      for (const auto& part : o->collision)
        EXPECT_GT(partHull(part).distance(g->T_object_grasp.translation()), 0.0) << g->region << " in " << part.name;
  }
}

TEST(SprayBottle, EveryInstanceCompilesWithItsTriggerAndRestsOnTheTable) {
  if (!std::filesystem::exists(test::kRobotUrdf)) GTEST_SKIP() << "no robot model";
  for (const ObjectInstance* o : allInstances()) {
    SCOPED_TRACE(o->name);
    const sim::ModelPtr m = sim::loadModelFromXmlString(sim::standaloneMjcf(*o), o->name);
    EXPECT_EQ(m->nbody, 3);  // world, the bottle and its trigger
    const sim::RestResult rest = sim::checkRestsOnTable(*o);
    EXPECT_TRUE(rest.ok) << rest.reason;
  }
}

}  // namespace
}  // namespace dualpick::objects
