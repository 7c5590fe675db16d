// ObjectInstance: one object of a category with everything the simulation and the grasp stage
// need: surface, convex collision parts, mass properties, canonical frame and grasp ground
// truth. A plain value; copy freely.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "dualpick/core/objects/triangle_mesh.h"

namespace dualpick::objects {

enum class Split { kTrain, kTest };
const char* toString(Split split);
Split splitFromString(const std::string& name);  // throws std::invalid_argument naming the value

// One convex piece of the collision model: the convex hull of `points` (object frame).
struct ConvexPart {
  std::string name;
  std::vector<Eigen::Vector3d> points;
};

// Where one hand goes, in the object's canonical frame. The hand frames are the robot's
// `left_hand_palm` / `right_hand_palm`: x = palm normal (towards the object), z = fingers.
struct HandGrasp {
  std::string region;  // the part grasped, e.g. "top_handle"
  Eigen::Isometry3d T_object_pregrasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_object_grasp = Eigen::Isometry3d::Identity();
  std::string posture = "power";  // a posture of that hand (sim::HandOptions)
  // The point of the palm (its frame) on the grasped part at T_object_grasp: where the hand
  // holds the object (barCentreInPalm(right_hand, 0, seat) for bar grasps).
  Eigen::Vector3d palm_contact = Eigen::Vector3d::Zero();
};

// Where a bar sits in a power grasp. kFingers: over the palm plate, the fingers closing round
// it (thick grips: the drills'). kPalm: pressed into the SVH's palm below the knuckles, where its
// closed fist wraps a thin bar (the cans' 1-1.4 cm rear handles, which the fingers alone seldom
// hold). The HERI holds every bar at the base of its fingers.
enum class BarSeat { kFingers, kPalm };

// Where each robot hand holds a bar of `bar_radius` in a power grasp: the bar's centre in the
// palm frame, measured on the simulated hands (tests/sim/mujoco_robot_test.cc, HandGraspTest;
// the seats with bench grasp-execution). With bar_radius = 0 it is the point of the palm that
// touches the bar.
Eigen::Vector3d barCentreInPalm(bool right_hand, double bar_radius, BarSeat seat = BarSeat::kFingers);
// The point of the object the hand holds in `grasp` (object frame): grasp.palm_contact at
// T_object_grasp; on the grasped part's surface.
Eigen::Vector3d graspAnchor(const HandGrasp& grasp);

// A region that a functional grasp must touch (the drill's trigger, a can's handle): the ball of
// `radius` about `centre`, or, where `path` is given, the tube of `radius` about that polyline
// (a handle with its arms: a hand holding the arm of a can's rear handle is on the handle).
struct FunctionalRegion {
  std::string name;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // object frame
  double radius = 0.0;                               // m
  std::vector<Eigen::Vector3d> path;                 // object frame; empty: a ball
  // m from p (object frame) to the region's core: `centre`, or the nearest point of `path`.
  double distanceToCore(const Eigen::Vector3d& p) const;
};

// A spring-loaded trigger: the collision parts named `part` form a body that slides along `axis`
// (object frame, unit: the way a finger pulls it) by up to `travel` from its rest, pushed back by
// a spring (`stiffness`, with `preload` at rest). The simulation makes it a slide joint; a grasp
// is functional when the index finger closing further depresses it (sim::FloatingHand).
struct TriggerJoint {
  std::string part = "trigger";
  Eigen::Vector3d axis = -Eigen::Vector3d::UnitX();
  double travel = 0.008;      // m
  double stiffness = 500.0;   // N/m
  double preload = 1.5;       // N at rest
  double mass = 0.01;         // kg of the moving part (taken out of the object's)
  double damping = 1.0;       // N s/m
};

struct ObjectInstance {
  std::string name;      // unique, e.g. "watering_can_train_03"
  std::string category;  // registry name
  Split split = Split::kTrain;
  unsigned long long seed = 0;
  std::map<std::string, double> parameters;  // the sampled shape parameters (SI units)

  // Canonical frame: z up, x towards the spout or chuck, origin on the bottom (resting plane)
  // below the centroid.
  TriangleMesh surface;              // one closed surface
  std::vector<ConvexPart> collision;  // union of convex parts
  double density = 0.0;              // kg/m^3 of the solid the surface bounds
  double mass = 0.0;                 // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, kg m^2

  HandGrasp left, right;
  std::vector<FunctionalRegion> functional;
  // Drills and spray bottles: the trigger (empty: the object is one rigid body).
  std::vector<TriggerJoint> triggers;
};

}  // namespace dualpick::objects
