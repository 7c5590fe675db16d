// Writes the MJCF world (robot from the URDF, actuators, finger couplings, table, cameras)
// that the simulation loads. The URDF stays the single source of kinematics, inertias and
// limits: every URDF link becomes a MuJoCo body of the same name and frame. Pure function.
#pragma once

#include <string>

#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick/sim/robot_layout.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::sim {

// Contact bit masks: robot geoms of one group never collide with their own group, so
// self-collision inside an arm (which the planner prevents) costs nothing per step.
struct ContactBits {
  static constexpr int kWorld = 1, kBody = 2, kLeft = 4, kRight = 8;
};

// `extra_worldbody` is MJCF inserted in <worldbody> (objects of a scenario); `extra_assets`
// in <asset>. Throws std::runtime_error naming the link when the model cannot be simulated
// (a moving link without mass).
std::string writeMjcf(const kinematics::RobotModel& model, const RobotLayout& layout, const SimOptions& options,
                      const std::string& extra_worldbody = "", const std::string& extra_assets = "");

// One hand alone (sim::FloatingHand): the links below `hand_root_link` with the robot's finger
// joints, couplings, actuators and contact parameters, on a free body "hand_mount" welded (time
// constant `weld_timeconst`, s) to a mocap body "hand_target", both at the origin; a table top
// whose upper face is the plane z = 0 about the origin. Throws std::runtime_error naming a
// missing link.
std::string writeFloatingHandMjcf(const kinematics::RobotModel& model, const RobotLayout& layout,
                                  const SimOptions& options, const std::string& hand_root_link, double weld_timeconst,
                                  const std::string& extra_worldbody = "", const std::string& extra_assets = "");

}  // namespace dualpick::sim
