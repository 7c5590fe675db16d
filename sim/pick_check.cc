// checkPick (pick_check.h): the object's height and the contacts of the hands' bodies with it.
#include "dualpick/sim/pick_check.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace dualpick::sim {
namespace {

int bodyId(const MujocoRobot& robot, const std::string& body) {
  const int id = mj_name2id(robot.model(), mjOBJ_BODY, body.c_str());
  if (id < 0) throw std::invalid_argument("checkPick: no body '" + body + "' in the world");
  return id;
}

// Whether `body` is `root` or below it in the kinematic tree.
bool inSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return false;
}

}  // namespace

Eigen::Isometry3d bodyPose(const MujocoRobot& robot, const std::string& body) {
  const int id = bodyId(robot, body);
  const mjtNum* p = robot.data()->xpos + 3 * id;
  const mjtNum* q = robot.data()->xquat + 4 * id;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

PickCheck checkPick(const MujocoRobot& robot, const std::string& body, const objects::ObjectInstance& instance,
                    double rest_z, const PickCheckOptions& options) {
  const mjModel* m = robot.model();
  const mjData* d = robot.data();
  const int object = bodyId(robot, body);
  const int left_root = mj_name2id(m, mjOBJ_BODY, robot.options().left_hand_root.c_str());
  const int right_root = mj_name2id(m, mjOBJ_BODY, robot.options().right_hand_root.c_str());
  if (left_root < 0 || right_root < 0) throw std::logic_error("checkPick: hand bodies missing from the world");
  PickCheck c;
  const Eigen::Isometry3d T_world_object = bodyPose(robot, body);
  c.lift_height = T_world_object.translation().z() - rest_z;
  c.nearest_hand_contact.assign(instance.functional.size(), std::numeric_limits<double>::infinity());
  // The functional region of each hand's part (-1: the part has none).
  const auto regionOf = [&](const std::string& part) {
    for (std::size_t r = 0; r < instance.functional.size(); ++r)
      if (instance.functional[r].name == part) return static_cast<int>(r);
    return -1;
  };
  const int left_region = regionOf(instance.left.region), right_region = regionOf(instance.right.region);
  for (int k = 0; k < d->ncon; ++k) {
    const mjContact& con = d->contact[k];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    // The object's own subtree: a trigger is a child body on a slide joint.
    const bool on1 = inSubtree(m, b1, object), on2 = inSubtree(m, b2, object);
    const int other = on1 && !on2 ? b2 : on2 && !on1 ? b1 : -1;
    if (other < 0) continue;
    const bool left = inSubtree(m, other, left_root), right = inSubtree(m, other, right_root);
    c.left_contact = c.left_contact || left;
    c.right_contact = c.right_contact || right;
    if (!left && !right) continue;
    const Eigen::Vector3d p_object = T_world_object.inverse() * Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]);
    const auto onPart = [&](int region) {
      if (region < 0) return true;
      const objects::FunctionalRegion& f = instance.functional[static_cast<std::size_t>(region)];
      return f.distanceToCore(p_object) <= f.radius + options.region_margin;
    };
    c.left_on_part = c.left_on_part || (left && onPart(left_region));
    c.right_on_part = c.right_on_part || (right && onPart(right_region));
    for (std::size_t r = 0; r < instance.functional.size(); ++r)
      c.nearest_hand_contact[r] = std::min(c.nearest_hand_contact[r], instance.functional[r].distanceToCore(p_object));
  }
  std::string missed;
  for (std::size_t r = 0; r < instance.functional.size(); ++r) {
    const objects::FunctionalRegion& region = instance.functional[r];
    if (c.nearest_hand_contact[r] <= region.radius + options.region_margin) {
      c.regions_touched.push_back(region.name);
      continue;
    }
    missed += "; " + region.name + ": nearest hand contact " + std::to_string(c.nearest_hand_contact[r]) +
              " m from its core (at most " + std::to_string(region.radius + options.region_margin) + ")";
  }
  std::string why;
  if (c.lift_height < options.min_lift)
    why += "lifted " + std::to_string(c.lift_height) + " m < " + std::to_string(options.min_lift) + " m; ";
  if (!c.left_contact) why += "left hand not on the object; ";
  else if (!c.left_on_part) why += "left hand not on the " + instance.left.region + "; ";
  if (!c.right_contact) why += "right hand not on the object; ";
  else if (!c.right_on_part) why += "right hand not on the " + instance.right.region + "; ";
  c.success = why.empty();
  c.functional_success = c.success && c.regions_touched.size() == instance.functional.size();
  if (c.success && !c.functional_success) why = "functional regions touched " + std::to_string(c.regions_touched.size()) +
                                               " of " + std::to_string(instance.functional.size()) + missed;
  c.reason = why;
  return c;
}

}  // namespace dualpick::sim
