// Drills: pistol drills (battery, grip at an angle, motor body, chuck, trigger) and two-handed
// drills with a side handle. Solid, with an effective density for motor and battery.
// Canonical frame: z up, x towards the chuck, origin under the battery's centre.
#include <algorithm>
#include <cmath>

#include "instance_builder.h"

namespace dualpick::objects {
namespace {

constexpr double kBlend = 0.006;  // m
constexpr double kMinMass = 1.2, kMaxMass = 2.8;  // kg

}  // namespace

ObjectInstance generateDrill(const GenerateOptions& options, Split split, int index) {
  detail::ParameterSampler s("drill", options.seed, split, index);
  do {
    s.restart();
    const bool two_handed = s.choice("two_handed", 2) == 1;
    s.uniform("battery_length", 0.095, 0.125);  // along x
    s.uniform("battery_width", 0.070, 0.085);
    s.uniform("battery_height", 0.060, 0.085);
    s.uniform("grip_length", 0.085, 0.115);
    s.uniform("grip_radius", 0.016, 0.020);
    s.uniform("grip_angle", 0.15, 0.40);  // rad, top leaning towards the chuck
    s.uniform("body_radius", two_handed ? 0.032 : 0.025, two_handed ? 0.040 : 0.032);
    s.uniform("body_back", 0.040, 0.070);  // behind the grip's top
    s.uniform("body_front", two_handed ? 0.08 : 0.05, two_handed ? 0.11 : 0.08);
    s.uniform("chuck_length", 0.040, 0.070);
    s.uniform("chuck_radius", 0.015, 0.022);
    s.uniform("side_handle_length", 0.09, 0.13);
    s.uniform("side_handle_radius", 0.015, 0.019);
    s.uniform("density", 850.0, 1150.0);
  } while (split == Split::kTest && !s.novel());
  const auto& p = s.values();
  const bool two_handed = p.at("two_handed") > 0.5;

  detail::PartBuilder parts(kBlend);
  const Eigen::Vector3d battery_half(0.5 * p.at("battery_length"), 0.5 * p.at("battery_width"),
                                     0.5 * p.at("battery_height"));
  Eigen::Isometry3d T_battery = Eigen::Isometry3d::Identity();
  T_battery.translation() = Eigen::Vector3d(0, 0, battery_half.z());
  parts.box("battery", T_battery, battery_half, 0.008);

  const double ga = p.at("grip_angle"), gl = p.at("grip_length"), gr = p.at("grip_radius");
  const Eigen::Vector3d grip_dir(std::sin(ga), 0.0, std::cos(ga));
  // The motor body's middle sits over the battery, as on real drills (they stand on it).
  const double body_middle = 0.5 * (p.at("body_front") - p.at("body_back")) + 0.5 * p.at("chuck_length");
  // ... as far as the grip still stands on the battery.
  const double grip_x = std::max(-gl * std::sin(ga) - body_middle, -(battery_half.x() - gr));
  const Eigen::Vector3d grip_bottom(grip_x, 0.0, 2 * battery_half.z() - 0.01);
  const Eigen::Vector3d grip_top = grip_bottom + gl * grip_dir;
  parts.capsule("grip", grip_bottom, grip_top, gr);

  const double br = p.at("body_radius");
  const double zb = grip_top.z() + 0.6 * br;
  const Eigen::Vector3d body_back(grip_top.x() - p.at("body_back"), 0, zb);
  const Eigen::Vector3d body_front(grip_top.x() + p.at("body_front"), 0, zb);
  parts.capsule("body", body_back, body_front, br);
  const Eigen::Vector3d chuck_end = body_front + Eigen::Vector3d(p.at("chuck_length") + br, 0, 0);
  parts.capsule("chuck", body_front, chuck_end, p.at("chuck_radius"));

  // Trigger: a small block on the grip's front, just under the body.
  Eigen::Isometry3d T_trigger = Eigen::Isometry3d::Identity();
  T_trigger.linear() = Eigen::AngleAxisd(ga, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T_trigger.translation() = grip_top - 0.025 * grip_dir + Eigen::Vector3d(gr + 0.004, 0, 0) - Eigen::Vector3d(0, 0, 0.3 * br);
  const Eigen::Vector3d trigger_half(0.008, 0.006, 0.012);
  parts.box("trigger", T_trigger, trigger_half, 0.003);

  Eigen::Vector3d side_a, side_b;
  const double sr = p.at("side_handle_radius");
  if (two_handed) {  // on the left (+y) of the body, near its front
    side_a = Eigen::Vector3d(body_front.x() - 0.03, 0.5 * br, zb);
    side_b = side_a + Eigen::Vector3d(0, 0.5 * br + p.at("side_handle_length"), 0);
    parts.capsule("side_handle", side_a, side_b, sr);
  }

  ObjectInstance o = detail::newInstance("drill", options, split, index, s);
  detail::finishInstance(o, parts, p.at("density"), 0.0, options.mesh_cell);
  // Motor and battery make real drills 1.2-2.8 kg whatever their size: the effective density
  // is clamped to that band.
  const double volume = o.mass / o.density;
  const double density = std::clamp(o.density, kMinMass / volume, kMaxMass / volume);
  o.inertia *= density / o.density;
  o.mass = density * volume;
  o.density = density;
  o.parameters["density"] = density;

  // Placed with the chuck away from the robot (object x = world +x): the right hand (SVH)
  // holds the grip from the drill's right side, fingers wrapping its front with the index at
  // the trigger; the left hand (HERI) the side handle or, on a pistol drill, the back of the
  // motor body from above, between its fingers (above) and thumb (below).
  const Eigen::Vector3d grip_centre = grip_bottom + 0.6 * gl * grip_dir;
  o.right = detail::barGrasp("grip", true, grip_centre, grip_dir, Eigen::Vector3d::UnitY(), gr);
  if (two_handed) {
    const Eigen::Vector3d centre = 0.5 * (side_a + side_b) + Eigen::Vector3d(0, 0.25 * (side_b - side_a).norm(), 0);
    o.left = detail::barGrasp("side_handle", false, centre, Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ(), sr);
  } else {
    const Eigen::Vector3d centre = body_back + Eigen::Vector3d(0.3 * p.at("body_back"), 0, 0);
    o.left = detail::barGrasp("body", false, centre, -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), br);
  }
  o.functional = {{"trigger", T_trigger.translation(), trigger_half.norm(), {}}, {"grip", grip_centre, 0.5 * gl, {}}};
  if (two_handed) o.functional.push_back({"side_handle", 0.5 * (side_a + side_b), 0.5 * (side_b - side_a).norm(), {}});
  // The trigger slides into the grip along its own -x (perpendicular to the grip, away from the
  // chuck) by a real drill's 8 mm, against a spring of about 1.5 N at rest and 5.5 N pulled.
  objects::TriggerJoint trigger;
  trigger.part = "trigger";
  trigger.axis = -T_trigger.linear().col(0);
  o.triggers.push_back(trigger);
  return o;
}

}  // namespace dualpick::objects
