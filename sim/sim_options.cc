#include "dualpick/sim/sim_options.h"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <stdexcept>

#include "dualpick/util/yaml_fields.h"

namespace dualpick::sim {
namespace {

using Fields = util::YamlFields;

void readServo(Fields& f, ServoOptions& s) {
  f.read("kp", s.kp);
  f.read("kv", s.kv);
  f.read("armature", s.armature);
  f.read("damping", s.damping);
  f.read("frictionloss", s.frictionloss);
  f.read("effort_scale", s.effort_scale);
}

}  // namespace

SimOptions loadSimOptions(const std::string& path) {
  if (!std::ifstream(path)) throw std::runtime_error("options '" + path + "': cannot open file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("options '" + path + "': not valid YAML: " + e.what());
  }
  SimOptions o;
  Fields f(root, "", path, "options");
  f.read("urdf", o.urdf);
  f.section("physics", [&](Fields& p) {
    p.read("timestep", o.physics.timestep);
    p.read("integrator", o.physics.integrator);
    p.read("gravity_z", o.physics.gravity_z);
    p.read("impratio", o.physics.impratio);
    p.read("cone", o.physics.cone);
    p.read("solver", o.physics.solver);
    p.read("iterations", o.physics.iterations);
    p.read("tolerance", o.physics.tolerance);
  });
  f.section("actuators", [&](Fields& a) {
    a.section("torso", [&](Fields& s) { readServo(s, o.actuators.torso); });
    a.section("arm", [&](Fields& s) { readServo(s, o.actuators.arm); });
    a.section("hand", [&](Fields& s) { readServo(s, o.actuators.hand); });
    a.read("hand_effort", o.actuators.hand_effort);
    a.read("gravity_feedforward", o.actuators.gravity_feedforward);
    a.read("mimic_solref_timeconst", o.actuators.mimic_solref_timeconst);
  });
  f.section("contacts", [&](Fields& c) {
    c.read("friction", o.contacts.friction);
    c.read("torsional_friction", o.contacts.torsional_friction);
    c.read("rolling_friction", o.contacts.rolling_friction);
    c.read("finger_condim", o.contacts.finger_condim);
    c.read("condim", o.contacts.condim);
    c.read("solref_timeconst", o.contacts.solref_timeconst);
    c.read("solref_dampratio", o.contacts.solref_dampratio);
    c.read("margin", o.contacts.margin);
  });
  f.section("table", [&](Fields& t) {
    t.read("enabled", o.table.enabled);
    t.read("height", o.table.height);
    t.read("front_x", o.table.front_x);
    t.read("depth", o.table.depth);
    t.read("width", o.table.width);
    t.read("thickness", o.table.thickness);
  });
  f.section("kinect", [&](Fields& k) {
    k.read("width", o.kinect.width);
    k.read("height", o.kinect.height);
    k.read("fx", o.kinect.fx);
    k.read("fy", o.kinect.fy);
    k.read("cx", o.kinect.cx);
    k.read("cy", o.kinect.cy);
    k.read("min_depth", o.kinect.min_depth);
    k.read("max_depth", o.kinect.max_depth);
  });
  f.section("kinect_noise", [&](Fields& k) {
    auto& n = o.kinect_noise;
    k.read("enabled", n.enabled);
    k.read("seed", n.seed);
    k.read("axial_scale", n.axial_scale);
    k.read("lateral_sigma_px", n.lateral_sigma_px);
    k.read("max_incidence_deg", n.max_incidence_deg);
    k.read("edge_jump_min_m", n.edge_jump_min_m);
    k.read("edge_jump_rel", n.edge_jump_rel);
    k.read("dropout_rate", n.dropout_rate);
  });
  f.read("kinect_frame", o.kinect_frame);
  f.read("left_arm_root", o.left_arm_root);
  f.read("right_arm_root", o.right_arm_root);
  f.read("left_hand_root", o.left_hand_root);
  f.read("right_hand_root", o.right_hand_root);
  f.read("torso_joint", o.torso_joint);
  f.read("home", o.home);
  f.section("hands", [&](Fields& h) {
    h.read("left", o.hands.left);
    h.read("right", o.hands.right);
    h.read("close_time", o.hands.close_time);
    h.read("settle_time", o.hands.settle_time);
    h.read("blocked_error", o.hands.blocked_error);
  });
  f.section("execution", [&](Fields& e) {
    e.read("start_tolerance", o.execution.start_tolerance);
    e.read("abort_error", o.execution.abort_error);
    e.read("settle_time", o.execution.settle_time);
    e.read("velocity_margin", o.execution.velocity_margin);
  });
  f.finish();

  auto positive = [&](double v, const char* key) {
    if (!(v > 0)) f.fail(key, "must be positive (got " + std::to_string(v) + ")");
  };
  positive(o.physics.timestep, "physics.timestep");
  positive(o.contacts.solref_timeconst, "contacts.solref_timeconst");
  positive(o.kinect.fx, "kinect.fx");
  positive(o.kinect.fy, "kinect.fy");
  for (const auto* postures : {&o.hands.left, &o.hands.right})
    if (!postures->count("open")) f.fail(postures == &o.hands.left ? "hands.left" : "hands.right", "needs an 'open' posture");
  if (o.physics.integrator != "euler" && o.physics.integrator != "implicit" && o.physics.integrator != "rk4")
    f.fail("physics.integrator", "must be euler, implicit or rk4 (got '" + o.physics.integrator + "')");
  if (o.physics.cone != "pyramidal" && o.physics.cone != "elliptic")
    f.fail("physics.cone", "must be pyramidal or elliptic (got '" + o.physics.cone + "')");
  if (o.physics.solver != "newton" && o.physics.solver != "cg" && o.physics.solver != "pgs")
    f.fail("physics.solver", "must be newton, cg or pgs (got '" + o.physics.solver + "')");
  if (o.physics.iterations < 1) f.fail("physics.iterations", "must be >= 1 (got " + std::to_string(o.physics.iterations) + ")");
  if (!(o.physics.tolerance >= 0.0))
    f.fail("physics.tolerance", "must be >= 0 (got " + std::to_string(o.physics.tolerance) + ")");
  if (o.contacts.condim != 1 && o.contacts.condim != 3 && o.contacts.condim != 4 && o.contacts.condim != 6)
    f.fail("contacts.condim", "must be 1, 3, 4 or 6");
  if (o.contacts.finger_condim != 1 && o.contacts.finger_condim != 3 && o.contacts.finger_condim != 4 &&
      o.contacts.finger_condim != 6)
    f.fail("contacts.finger_condim", "must be 1, 3, 4 or 6");
  return o;
}

}  // namespace dualpick::sim
