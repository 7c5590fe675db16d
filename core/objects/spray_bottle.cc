// Spray bottles (RA-L 2018's second category): an elliptic bottle, a neck the hand wraps, a
// trigger head with its nozzle, and a spring-loaded trigger in front of the neck. A hollow
// plastic shell partly filled with liquid.
// Canonical frame: z up, x towards the nozzle, origin under the body's centre.
#include <algorithm>
#include <cmath>

#include "instance_builder.h"

namespace dualpick::objects {
namespace {

constexpr double kBlend = 0.004;  // m: small, so that the fillets leave the trigger's gaps open
constexpr double kMinMass = 0.3, kMaxMass = 0.9;  // kg
constexpr double kNeckEmbed = 0.012;        // m: the neck starts this far inside the body
constexpr double kTriggerEmbed = 0.004;     // m: the trigger's top at least this far inside the head
constexpr double kTriggerClearance = 0.006; // m: trigger bottom above the body, wider than the blend
constexpr double kHeriClearance = 0.005;    // m: the HERI's palm origin beside the body

// Distance along unit `dir` from `inside` (field < 0) to the surface, by bisection.
double toSurface(const sdf::Field& field, const Eigen::Vector3d& inside, const Eigen::Vector3d& dir,
                 double max_distance) {
  double lo = 0.0, hi = max_distance;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (field(inside + mid * dir) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// I about the combined centre of mass of two bodies (mass, centre, I about their own centre).
Eigen::Matrix3d shifted(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I, const Eigen::Vector3d& to) {
  const Eigen::Vector3d d = c - to;
  return I + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

}  // namespace

ObjectInstance generateSprayBottle(const GenerateOptions& options, Split split, int index) {
  detail::ParameterSampler s("spray_bottle", options.seed, split, index);
  do {
    s.restart();
    s.uniform("body_height", 0.16, 0.24);
    s.uniform("body_width", 0.070, 0.100);  // along y
    s.uniform("body_depth", 0.045, 0.070);  // along x
    s.uniform("body_taper", 0.85, 1.0);     // the top's width over the bottom's
    s.uniform("shoulder_height", 0.015, 0.030);
    s.uniform("shoulder_taper", 0.55, 0.80);  // its top's semi-axes over the body's
    s.uniform("neck_radius", 0.014, 0.019);
    s.uniform("neck_length", 0.028, 0.045); // visible, body top to head
    s.uniform("neck_offset", 0.0, 0.5);     // backwards, fraction of the room behind it
    s.uniform("head_height", 0.021, 0.029);
    s.uniform("head_length", 0.030, 0.045); // in front of the neck
    s.uniform("head_back", 0.002, 0.008);   // behind the neck
    s.uniform("head_width", 0.85, 1.05);    // fraction of the neck's diameter
    s.uniform("head_rounding", 0.003, 0.006);
    s.uniform("nozzle_length", 0.006, 0.012);
    s.uniform("nozzle_radius", 0.004, 0.006);
    s.uniform("trigger_thickness", 0.008, 0.010);  // along x
    s.uniform("trigger_width", 0.010, 0.014);
    s.uniform("trigger_height", 0.020, 0.030);
    // Trigger to neck: the test range (widened by a quarter) stays above the 8 mm travel plus
    // the collision hull's circumscription of the neck.
    s.uniform("trigger_gap", 0.009, 0.012);
    s.uniform("wall", 0.0012, 0.002);
    s.uniform("density", 920.0, 980.0);  // HDPE / PP
    s.uniform("fill", 0.35, 0.85);       // liquid height over the inside height below the shoulder
    s.uniform("liquid_density", 1000.0, 1080.0);
  } while (split == Split::kTest && !s.novel());
  const auto& p = s.values();

  detail::PartBuilder parts(kBlend);
  // Body and shoulder with sharp edges: the elliptic field's rounding bulges an eccentric
  // cross-section out of its collision hull (by up to 4 mm at 2 mm rounding and these
  // proportions); the 4 mm mesh and the fillets soften the edges instead.
  const double H = p.at("body_height"), a = 0.5 * p.at("body_depth"), b = 0.5 * p.at("body_width");
  const double r = p.at("neck_radius"), neck_length = p.at("neck_length"), hh = p.at("head_height");
  const double body_top = H - p.at("shoulder_height");
  const Eigen::Vector2d bottom(a, b), top(a, b * p.at("body_taper"));
  parts.taperedBody("body", 0.0, body_top, bottom, top, 0.0);
  // Shoulder: narrows the body's top towards the neck (never narrower than the neck).
  const Eigen::Vector2d shoulder =
      (p.at("shoulder_taper") * top).cwiseMax(Eigen::Vector2d::Constant(r + 0.002)).cwiseMin(top);
  parts.taperedBody("shoulder", body_top, H, top, shoulder, 0.0);

  // Neck: upright, set back from the body's centre as real sprayers are; it ends inside the head.
  const double neck_x = -p.at("neck_offset") * std::max(shoulder.x() - r, 0.0);
  const double head_bottom = H + neck_length;
  Eigen::Isometry3d T_neck = Eigen::Isometry3d::Identity();
  T_neck.translation() = Eigen::Vector3d(neck_x, 0, 0);
  parts.taperedBody("neck", H - kNeckEmbed, head_bottom + 0.5 * hh, Eigen::Vector2d(r, r), Eigen::Vector2d(r, r), 0.002,
                    T_neck);

  // Head: from just behind the neck forwards; the nozzle at its front.
  const double head_back_x = neck_x - r - p.at("head_back"), head_front_x = neck_x + r + p.at("head_length");
  const Eigen::Vector3d head_half(0.5 * (head_front_x - head_back_x), p.at("head_width") * r, 0.5 * hh);
  Eigen::Isometry3d T_head = Eigen::Isometry3d::Identity();
  T_head.translation() = Eigen::Vector3d(0.5 * (head_front_x + head_back_x), 0, head_bottom + head_half.z());
  parts.box("head", T_head, head_half, p.at("head_rounding"));
  const double nr = p.at("nozzle_radius");
  const Eigen::Vector3d nozzle_back(head_front_x - nr, 0, T_head.translation().z());
  parts.capsule("nozzle", nozzle_back, nozzle_back + Eigen::Vector3d(nr + p.at("nozzle_length"), 0, 0), nr);

  // Trigger: hangs from the head in front of the neck. Its top goes up into the head as far as
  // it must to clear the body (a short neck); the sampled ranges keep it inside the head.
  const double th = p.at("trigger_height");
  const Eigen::Vector3d trigger_half(0.5 * p.at("trigger_thickness"), 0.5 * p.at("trigger_width"), 0.5 * th);
  const double trigger_top = head_bottom + std::max(kTriggerEmbed, th + kTriggerClearance - neck_length);
  Eigen::Isometry3d T_trigger = Eigen::Isometry3d::Identity();
  T_trigger.translation() =
      Eigen::Vector3d(neck_x + r + p.at("trigger_gap") + trigger_half.x(), 0, trigger_top - trigger_half.z());
  parts.box("trigger", T_trigger, trigger_half, 0.002);

  ObjectInstance o = detail::newInstance("spray_bottle", options, split, index, s);
  const double wall = p.at("wall");
  detail::finishInstance(o, parts, p.at("density"), wall, options.mesh_cell);

  // The liquid: the inside of the shell up to the fill height (in the body, below the shoulder).
  const double fill_z = wall + p.at("fill") * (body_top - wall);
  const sdf::Field outer = parts.field();
  const sdf::Field liquid_field = [outer, wall, fill_z](const Eigen::Vector3d& q) {
    return std::max(outer(q) + wall, q.z() - fill_z);
  };
  const double margin = 3 * options.mesh_cell;
  const Eigen::AlignedBox3d liquid_bounds(Eigen::Vector3d(-a - margin, -b - margin, -margin),
                                          Eigen::Vector3d(a + margin, b + margin, fill_z + margin));
  const MassProperties liquid = massProperties(sdf::mesh(liquid_field, liquid_bounds, options.mesh_cell));
  // Real trigger bottles weigh 0.3-0.9 kg: the liquid's effective density (a fuller or emptier
  // bottle of the same centre of mass) is clamped to that band.
  const double shell_mass = o.mass;
  const double liquid_density = std::clamp(p.at("liquid_density"), (kMinMass - shell_mass) / liquid.volume,
                                           (kMaxMass - shell_mass) / liquid.volume);
  const double liquid_mass = liquid_density * liquid.volume;
  const Eigen::Vector3d com = (shell_mass * o.com + liquid_mass * liquid.centroid) / (shell_mass + liquid_mass);
  o.inertia = shifted(shell_mass, o.com, o.inertia, com) +
              shifted(liquid_mass, liquid.centroid, liquid_density * liquid.inertia_unit, com);
  o.com = com;
  o.mass = shell_mass + liquid_mass;
  o.parameters["liquid_density"] = liquid_density;

  // Placed with the nozzle away from the robot: the right hand (SVH) wraps the neck with its
  // palm on the neck's back, thumb up, fingers round its front, the index at the trigger; the
  // left hand (HERI) holds the body from its left side (+y), front and back faces between its
  // fingers and thumb, the palm just beside the body.
  const Eigen::Vector3d neck_centre(neck_x, 0, H + 0.5 * neck_length);
  o.right = detail::barGrasp("neck", true, neck_centre, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), r);
  const sdf::Field& field = parts.field();
  const double zl = 0.5 * H, far = 2 * (a + b);
  const double side = toSurface(field, Eigen::Vector3d(0, 0, zl), Eigen::Vector3d::UnitY(), far);
  const double yl = side + kHeriClearance - barCentreInPalm(false, 0.0).z();
  const Eigen::Vector3d across(0, yl, zl);
  const double front = toSurface(field, across, Eigen::Vector3d::UnitX(), far);
  const double back = toSurface(field, across, -Eigen::Vector3d::UnitX(), far);
  const double body_bar = 0.5 * (front + back);
  o.left = detail::barGrasp("body", false, across + Eigen::Vector3d(0.5 * (front - back), 0, 0),
                            Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), body_bar);
  // Derived: the half-thickness the left hand holds, as "<region>_radius" names each hand's bar.
  o.parameters["body_radius"] = body_bar;

  o.functional = {{"trigger", T_trigger.translation(), trigger_half.norm(), {}},
                  {"neck", neck_centre, 0.5 * neck_length, {}}};
  // A sprayer's trigger moves about 8 mm towards the neck, against a spring of about 1 N at rest
  // and 4 N pulled.
  TriggerJoint trigger;
  trigger.part = "trigger";
  trigger.axis = Eigen::Vector3d(-1.0, 0.0, 0.0);  // not -UnitX(): its -0s would go into the files
  trigger.travel = 0.008;
  trigger.stiffness = 400.0;
  trigger.preload = 1.0;
  trigger.mass = 0.01;
  o.triggers.push_back(trigger);
  return o;
}

}  // namespace dualpick::objects
