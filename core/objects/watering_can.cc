// Watering cans: a body (cylindrical, tapered, oval or rounded), a spout with or without a
// rose, a top handle (arch or bar on posts) and a rear handle, as a hollow plastic shell.
// Canonical frame: z up, x towards the spout, origin at the bottom centre.
#include <cmath>

#include "instance_builder.h"

namespace dualpick::objects {
namespace {

constexpr double kBlend = 0.008;  // m: fillet between parts
// rad: the HERI's palm normal on the top handle, from straight down towards the robot. The HERI
// holds a bar between its finger row and its thumb, 6-9 cm under the bar centre with the palm
// down: more than the handle's 4.5-7.5 cm above the can, so sliding in palm down, the thumb
// sweeps the can's top and tips it. Pitched down this much the thumb sits behind the bar and
// clears the top; less does not clear it, and more puts the grasp out of reach.
constexpr double kTopHandleTilt = 0.9;

}  // namespace

ObjectInstance generateWateringCan(const GenerateOptions& options, Split split, int index) {
  detail::ParameterSampler s("watering_can", options.seed, split, index);
  do {
    s.restart();
    const int shape = s.choice("body_shape", 4);  // 0 cylindrical, 1 tapered, 2 oval, 3 rounded
    s.uniform("body_height", 0.18, 0.26);
    s.uniform("body_radius", 0.070, 0.095);
    s.uniform("taper", shape == 1 ? 0.70 : 0.97, shape == 1 ? 0.88 : 1.0);
    s.uniform("oval_ratio", shape == 2 ? 0.65 : 0.97, shape == 2 ? 0.85 : 1.0);
    s.uniform("rounding", shape == 3 ? 0.03 : 0.008, shape == 3 ? 0.045 : 0.015);
    s.uniform("wall", 0.002, 0.0035);
    s.uniform("density", 950.0, 1250.0);
    s.uniform("spout_height", 0.12, 0.30);  // fraction of the body height
    s.uniform("spout_angle", 0.55, 0.95);   // rad above horizontal
    s.uniform("spout_length", 0.16, 0.28);
    s.uniform("spout_radius", 0.008, 0.013);
    s.bernoulli("spout_rose", 0.5);
    s.uniform("rose_radius", 0.018, 0.028);
    s.choice("top_handle_style", 2);        // 0 arch, 1 bar on posts
    s.uniform("top_handle_height", 0.045, 0.075);
    s.uniform("top_handle_span", 0.45, 0.80);  // fraction of the top's diameter
    s.uniform("top_handle_radius", 0.010, 0.014);
    s.uniform("rear_handle_offset", 0.045, 0.070);
    s.uniform("rear_handle_top", 0.75, 0.92);     // fraction of the body height
    s.uniform("rear_handle_bottom", 0.30, 0.50);  // fraction of the body height
    s.uniform("rear_handle_radius", 0.010, 0.014);
  } while (split == Split::kTest && !s.novel());
  const auto& p = s.values();
  const double H = p.at("body_height"), R = p.at("body_radius"), taper = p.at("taper"), ratio = p.at("oval_ratio");
  auto rx = [&](double z) { return R * (1.0 - (1.0 - taper) * z / H); };  // body's x semi-axis at z

  detail::PartBuilder parts(kBlend);
  parts.taperedBody("body", 0.0, H, Eigen::Vector2d(R, R * ratio), Eigen::Vector2d(R * taper, R * taper * ratio),
                    p.at("rounding"));

  // Spout: straight from low on the front of the body, outwards and up.
  const double zs = p.at("spout_height") * H, a = p.at("spout_angle"), L = p.at("spout_length");
  const Eigen::Vector3d spout_dir(std::cos(a), 0.0, std::sin(a));
  const Eigen::Vector3d spout_base(rx(zs) - 0.015, 0.0, zs);
  const Eigen::Vector3d spout_tip = spout_base + L * spout_dir;
  parts.tube("spout", {spout_base, spout_base + 0.5 * L * spout_dir, spout_tip}, p.at("spout_radius"));
  if (p.at("spout_rose") > 0.5) parts.sphere("rose", spout_tip + 0.4 * p.at("rose_radius") * spout_dir, p.at("rose_radius"));

  // Top handle over the opening, along x.
  const double ha = p.at("top_handle_height"), rt = p.at("top_handle_radius");
  const double xf = p.at("top_handle_span") * rx(H), xb = -xf;
  const double inset = H - 0.012;
  std::vector<Eigen::Vector3d> top;
  if (p.at("top_handle_style") < 0.5)
    top = {{xf, 0, inset}, {0.55 * xf, 0, H + ha}, {0.55 * xb, 0, H + ha}, {xb, 0, inset}};
  else
    top = {{xf, 0, inset}, {xf, 0, H + ha}, {xb, 0, H + ha}, {xb, 0, inset}};
  parts.tube("top_handle", top, rt);

  // Rear handle: a loop behind the body, its grip roughly vertical.
  const double zt = p.at("rear_handle_top") * H, zb = p.at("rear_handle_bottom") * H, out = p.at("rear_handle_offset");
  const double rr = p.at("rear_handle_radius");
  const std::vector<Eigen::Vector3d> rear = {{-rx(zt) + 0.012, 0, zt},
                                             {-rx(zt) - out, 0, zt - 0.02},
                                             {-rx(zb) - out, 0, zb + 0.02},
                                             {-rx(zb) + 0.012, 0, zb}};
  parts.tube("rear_handle", rear, rr);

  ObjectInstance o = detail::newInstance("watering_can", options, split, index, s);
  detail::finishInstance(o, parts, p.at("density"), p.at("wall"), options.mesh_cell);

  // Placed with the spout to the robot's left (object x = world +y), the left hand (HERI) takes
  // the top handle between its fingers (above) and thumb (below), fingers away from the robot
  // and pitched down by kTopHandleTilt;
  // the right hand (SVH) the rear
  // handle from outside the loop (palm towards the body), fingers away from the robot and
  // through the loop, the forearm coming from behind: the natural reach of the right arm.
  const Eigen::Vector3d top_centre = 0.5 * (top[1] + top[2]);
  o.left = detail::barGrasp("top_handle", false, top_centre, Eigen::Vector3d::UnitX(),
                            Eigen::Vector3d(0.0, std::sin(kTopHandleTilt), -std::cos(kTopHandleTilt)), rt);
  const Eigen::Vector3d rear_centre = 0.5 * (rear[1] + rear[2]);
  o.right = detail::barGrasp("rear_handle", true, rear_centre, (rear[1] - rear[2]).normalized(),
                             Eigen::Vector3d::UnitX(), rr, BarSeat::kPalm);
  // The handles whole, arms and all (the rear grip is 2-6 cm long; a hand that holds its arm
  // still holds the handle).
  o.functional = {{"top_handle", top_centre, rt, top}, {"rear_handle", rear_centre, rr, rear}};
  return o;
}

}  // namespace dualpick::objects
