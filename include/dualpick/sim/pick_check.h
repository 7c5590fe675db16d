// Success of a pick in the simulation: the object lifted >= min_lift above where it rested and
// each hand on the part it grasped (a contact within that part's functional region, e.g. a can's
// handle; a part without a region, like a pistol drill's body: any contact), and functionally: every functional region of the object
// (objects::FunctionalRegion: a drill's trigger, a can's handles) touched by a robot hand.
// Reads the world's state; does not step it. Not thread-safe (reads one MujocoRobot).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/sim/mujoco_robot.h"

namespace dualpick::sim {

struct PickCheckOptions {
  double min_lift = 0.10;        // m above the resting height
  double region_margin = 0.015;  // m added to a functional region's radius
};

struct PickCheck {
  bool success = false, functional_success = false;
  std::string reason;            // why not, when not
  double lift_height = 0.0;      // m, object origin above its resting height
  bool left_contact = false, right_contact = false;
  // Each hand touches the part of its grasp (instance.left / right.region; see above).
  bool left_on_part = false, right_on_part = false;
  std::vector<std::string> regions_touched;
  // Per functional region (instance.functional's order): the distance of the nearest hand
  // contact with the object from the region's core (FunctionalRegion::distanceToCore; m,
  // infinity when no hand touches the object).
  std::vector<double> nearest_hand_contact;
};

// `body`: the object's body name (objectMjcf's); `rest_z`: its origin's world height at rest.
// Throws std::invalid_argument naming an unknown body.
PickCheck checkPick(const MujocoRobot& robot, const std::string& body, const objects::ObjectInstance& instance,
                    double rest_z, const PickCheckOptions& options = {});

// The world pose of a body (throws std::invalid_argument naming an unknown body).
Eigen::Isometry3d bodyPose(const MujocoRobot& robot, const std::string& body);

}  // namespace dualpick::sim
