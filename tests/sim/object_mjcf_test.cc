// objectMjcf / standaloneMjcf produce models MuJoCo compiles with the instance's mass
// properties, and a box built by hand rests still on the simulated table.
#include "dualpick/sim/object_mjcf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "dualpick/sim/mujoco_handles.h"
#include "dualpick/sim/rest_check.h"

namespace dualpick::sim {
namespace {

constexpr double kMassTolerance = 1e-9;      // kg, relative to printing 9 digits
constexpr double kInertiaTolerance = 1e-9;   // relative
constexpr double kMaxRestDrift = 0.002;      // m over 2 s (the rest criterion, RestCheckOptions)
constexpr double kMaxRestTilt = 0.01;        // rad
constexpr double kRestHeightTolerance = 0.002;  // m: the box bottom ends on the table top

// An axis-aligned box [-hx, hx] x [-hy, hy] x [0, 2 hz]: 12 outward triangles.
objects::TriangleMesh boxMesh(const Eigen::Vector3d& half) {
  objects::TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 2 : 0) * half.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

// The box with mass 0.6 kg, collision model = its two halves along x.
objects::ObjectInstance boxInstance() {
  const Eigen::Vector3d half(0.10, 0.05, 0.03);
  objects::ObjectInstance box;
  box.name = "test_box";
  box.category = "box";
  box.surface = boxMesh(half);
  for (int side = 0; side < 2; ++side) {
    objects::ConvexPart part;
    part.name = side == 0 ? "back" : "front";
    for (const auto& v : box.surface.vertices) {
      const double x = side == 0 ? std::min(v.x(), 0.0) : std::max(v.x(), 0.0);
      part.points.emplace_back(x, v.y(), v.z());
    }
    box.collision.push_back(part);
  }
  box.mass = 0.6;
  box.com = Eigen::Vector3d(0, 0, half.z());
  const Eigen::Vector3d size = 2.0 * half;
  box.inertia = (box.mass / 12.0 *
                 Eigen::Vector3d(size.y() * size.y() + size.z() * size.z(), size.x() * size.x() + size.z() * size.z(),
                                 size.x() * size.x() + size.y() * size.y()))
                    .asDiagonal();
  box.density = box.mass / size.prod();
  return box;
}

TEST(ObjectMjcfTest, StandaloneModelCompilesWithTheInstancesMassProperties) {
  const auto box = boxInstance();
  const std::string xml = standaloneMjcf(box);
  const ModelPtr model = loadModelFromXmlString(xml, "box standalone");
  const int body = requireId(model.get(), mjOBJ_BODY, "object");
  EXPECT_NEAR(model->body_mass[body], box.mass, kMassTolerance);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(model->body_ipos[3 * body + k], box.com[k], 1e-9);
  std::vector<double> expected = {box.inertia(0, 0), box.inertia(1, 1), box.inertia(2, 2)};
  std::vector<double> actual(model->body_inertia + 3 * body, model->body_inertia + 3 * body + 3);
  std::sort(expected.begin(), expected.end());
  std::sort(actual.begin(), actual.end());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(actual[k], expected[k], kInertiaTolerance * expected[k] + 1e-12);

  int visual = 0, colliding = 0;
  for (int g = 0; g < model->ngeom; ++g) {
    if (model->geom_bodyid[g] != body) continue;
    EXPECT_EQ(model->geom_type[g], mjGEOM_MESH);
    if (model->geom_contype[g] == 0 && model->geom_conaffinity[g] == 0) {
      ++visual;
    } else {
      ++colliding;
      EXPECT_EQ(model->geom_contype[g], 1);
      EXPECT_EQ(model->geom_conaffinity[g], 15);
      EXPECT_EQ(model->geom_condim[g], 4);
    }
  }
  EXPECT_EQ(visual, 1);
  EXPECT_EQ(colliding, 2);
  EXPECT_EQ(model->nmesh, 3);
  EXPECT_EQ(model->njnt, 1);
  EXPECT_EQ(model->jnt_type[0], mjJNT_FREE);
  // The visual mesh keeps all 8 corners and 12 faces.
  const int surface = requireId(model.get(), mjOBJ_MESH, "object_surface");
  EXPECT_EQ(model->mesh_vertnum[surface], 8);
  EXPECT_EQ(model->mesh_facenum[surface], 12);
}

TEST(ObjectMjcfTest, NamesArePrefixedAndThePoseIsApplied) {
  const auto box = boxInstance();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ObjectMjcf o = objectMjcf(box, "mybox", T);
  const std::string xml = "<mujoco><compiler inertiafromgeom=\"false\"/><asset>" + o.assets + "</asset><worldbody>" +
                          o.body + "</worldbody></mujoco>";
  const ModelPtr model = loadModelFromXmlString(xml, "prefixed");
  const int body = requireId(model.get(), mjOBJ_BODY, "mybox");
  EXPECT_GE(requireId(model.get(), mjOBJ_MESH, "mybox_surface"), 0);
  EXPECT_GE(requireId(model.get(), mjOBJ_MESH, "mybox_part1"), 0);
  EXPECT_GE(requireId(model.get(), mjOBJ_JOINT, "mybox_joint"), 0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(model->body_pos[3 * body + k], T.translation()[k], 1e-9);
  const Eigen::Quaterniond q(T.linear());
  EXPECT_NEAR(std::abs(model->body_quat[4 * body] * q.w() + model->body_quat[4 * body + 3] * q.z()), 1.0, 1e-9);
}

TEST(ObjectMjcfTest, RejectsInvalidInstances) {
  auto box = boxInstance();
  box.mass = 0.0;
  EXPECT_THROW(objectMjcf(box, "b", Eigen::Isometry3d::Identity()), std::invalid_argument);
  box = boxInstance();
  box.collision.clear();
  EXPECT_THROW(objectMjcf(box, "b", Eigen::Isometry3d::Identity()), std::invalid_argument);
  box = boxInstance();
  box.inertia(2, 2) = -1.0;
  EXPECT_THROW(objectMjcf(box, "b", Eigen::Isometry3d::Identity()), std::invalid_argument);
  box = boxInstance();
  try {
    objectMjcf(box, "bad name", Eigen::Isometry3d::Identity());
    FAIL() << "a body name with a space was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad name"), std::string::npos) << e.what();
  }
}

TEST(RestCheckTest, BoxRestsStillOnTheTable) {
  const auto box = boxInstance();
  const SimOptions sim;
  const RestResult r = checkRestsOnTable(box, sim, 0.5, 2.0);
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_LT(r.drift, kMaxRestDrift);
  EXPECT_LT(r.tilt, kMaxRestTilt);
  EXPECT_NEAR(r.height, 0.0, kRestHeightTolerance);  // fell the 1 mm clearance, sits on the top
  EXPECT_GT(r.drop, 0.0);
}

TEST(RestCheckTest, DetectsAnObjectThatRolls) {
  // A box whose collision model is one thin slab standing on its 1 mm edge, centre of mass high
  // and 1 cm beside the edge: it must topple, which the check reports as tilt or drift.
  auto slab = boxInstance();
  slab.collision.clear();
  objects::ConvexPart edge;
  edge.name = "edge";
  for (double x : {-0.1, 0.1})
    for (double y : {-0.0005, 0.0005})
      for (double z : {0.0, 0.3}) edge.points.emplace_back(x, y, z);
  slab.collision.push_back(edge);
  slab.com = Eigen::Vector3d(0.0, 0.01, 0.2);
  slab.surface = objects::TriangleMesh{};
  RestCheckOptions options;
  options.settle = 0.0;
  options.hold = 1.5;
  const RestResult r = checkRestsOnTable(slab, SimOptions{}, options);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.reason.empty());
}

}  // namespace
}  // namespace dualpick::sim
