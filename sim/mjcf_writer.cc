#include "dualpick/sim/mjcf_writer.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dualpick::sim {
namespace {

using kinematics::JointType;
using kinematics::Shape;
using kinematics::ShapeType;

// Full precision so that MuJoCo's body frames equal the URDF's to round-off.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string vec(const Eigen::VectorXd& v) {
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? " " : "") + num(v[i]);
  return s;
}

std::string poseAttributes(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return "pos=\"" + vec(T.translation()) + "\" quat=\"" + vec(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())) + "\"";
}

bool sameShape(const Shape& a, const Shape& b) {
  constexpr double kTol = 1e-9;
  return a.type == b.type && (a.box_size - b.box_size).norm() < kTol && std::abs(a.radius - b.radius) < kTol &&
         std::abs(a.length - b.length) < kTol && (a.T_link_shape.matrix() - b.T_link_shape.matrix()).norm() < kTol;
}

std::string geomShape(const Shape& s) {
  switch (s.type) {
    case ShapeType::kBox: return "type=\"box\" size=\"" + vec(0.5 * s.box_size) + "\"";
    case ShapeType::kSphere: return "type=\"sphere\" size=\"" + num(s.radius) + "\"";
    case ShapeType::kCylinder: return "type=\"cylinder\" size=\"" + num(s.radius) + " " + num(0.5 * s.length) + "\"";
    case ShapeType::kCapsule: return "type=\"capsule\" size=\"" + num(s.radius) + " " + num(0.5 * s.length) + "\"";
  }
  return "";
}

int groupBits(LinkGroup g) {
  switch (g) {
    case LinkGroup::kLeftArm: return ContactBits::kLeft;
    case LinkGroup::kRightArm: return ContactBits::kRight;
    case LinkGroup::kBody: return ContactBits::kBody;
  }
  return ContactBits::kBody;
}

class Writer {
 public:
  Writer(const kinematics::RobotModel& model, const RobotLayout& layout, const SimOptions& options)
      : model_(model), layout_(layout), o_(options) {}

  std::string write(const std::string& extra_worldbody, const std::string& extra_assets) {
    writeHead(extra_assets, 0.0);
    out_ << "    <camera name=\"overview\" pos=\"2.3 -1.6 2.0\" xyaxes=\"0.57 0.82 0 -0.38 0.27 0.88\" fovy=\"50\"/>\n"
         << "    <camera name=\"front\" pos=\"2.6 0 1.5\" xyaxes=\"0 1 0 -0.25 0 0.97\" fovy=\"45\"/>\n";
    writeTable();
    for (const int j : model_.links()[0].child_joints) writeBody(j, 2);
    writeGeoms(0, 2);
    out_ << extra_worldbody << "  </worldbody>\n";
    writeContactExcludes(-1);
    writeEqualities(-1);
    writeActuators(-1);
    out_ << "</mujoco>\n";
    return out_.str();
  }

  // The hand below `root_link` on a free body ("hand_mount") welded to a mocap body
  // ("hand_target"), both at the world origin, and a table whose top centre is the origin.
  std::string writeFloatingHand(int root_link, double weld_timeconst, const std::string& extra_worldbody,
                                const std::string& extra_assets) {
    writeHead(extra_assets, -o_.table.height);
    const auto& t = o_.table;
    out_ << "    <camera name=\"overview\" pos=\"0.55 -0.55 0.45\" xyaxes=\"0.71 0.71 0 -0.38 0.38 0.84\" fovy=\"45\"/>\n";
    if (t.enabled)
      out_ << "    <geom name=\"table_top\" type=\"box\" size=\"0.4 0.4 " << num(0.5 * t.thickness) << "\" pos=\"0 0 "
           << num(-0.5 * t.thickness) << "\" material=\"table_mat\" contype=\"" << ContactBits::kWorld
           << "\" conaffinity=\"15\"/>\n";
    // The wrist flange the weld pulls: MuJoCo needs mass on a free body; 0.3 kg about the SVH's.
    out_ << "    <body name=\"hand_mount\">\n      <freejoint name=\"hand_mount_joint\"/>\n"
         << "      <inertial pos=\"0 0 0\" mass=\"0.3\" diaginertia=\"0.0003 0.0003 0.0003\"/>\n";
    writeGeoms(root_link, 3);
    for (const int j : model_.links()[root_link].child_joints) writeBody(j, 3);
    out_ << "    </body>\n"
         << "    <body name=\"hand_target\" mocap=\"true\"/>\n"
         << extra_worldbody << "  </worldbody>\n";
    writeContactExcludes(root_link);
    out_ << "  <equality>\n    <weld name=\"hand_weld\" body1=\"hand_mount\" body2=\"hand_target\" solref=\""
         << num(weld_timeconst) << " 1\"/>\n";
    writeEqualities(root_link, false);
    out_ << "  </equality>\n";
    writeActuators(root_link);
    out_ << "</mujoco>\n";
    return out_.str();
  }

 private:
  // Whether link l is `root` or below it; root < 0: every link.
  bool below(int l, int root) const {
    if (root < 0) return true;
    for (int k = l; k >= 0;) {
      if (k == root) return true;
      const int j = model_.links()[k].parent_joint;
      if (j < 0) return false;
      k = model_.joints()[j].parent_link;
    }
    return false;
  }

  // floor_z: the floor plane's height (the floating hand's world has its table top at z = 0).
  void writeHead(const std::string& extra_assets, double floor_z) {
    checkMasses();
    const auto& c = o_.contacts;
    out_ << "<mujoco model=\"" << model_.name() << "\">\n"
         << "  <!-- Generated by dualpick from " << model_.source() << "; edit the URDF or the options, not this. -->\n"
         << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\" boundmass=\"0\" boundinertia=\"0\"/>\n"
         << "  <option timestep=\"" << num(o_.physics.timestep) << "\" integrator=\"" << integrator()
         << "\" gravity=\"0 0 " << num(o_.physics.gravity_z) << "\" impratio=\"" << num(o_.physics.impratio)
         << "\" cone=\"" << o_.physics.cone << "\" solver=\"" << solver() << "\" iterations=\""
         << o_.physics.iterations << "\" tolerance=\"" << num(o_.physics.tolerance) << "\"/>\n"
         // The pick trials use at most 103 constraint rows and 20 contacts (measured on ci_cans,
         // drill_sim, bar_lift). njmax sizes mjData's dense nefc^2 arrays, allocated by every trial's
         // mj_makeData, so a generous njmax costs time; an overflow throws (MujocoRobot::stepOnce).
         << "  <size njmax=\"500\" nconmax=\"200\"/>\n"
         << "  <visual>\n    <global offwidth=\"1280\" offheight=\"1024\"/>\n"
         << "    <quality shadowsize=\"2048\"/>\n    <map znear=\"0.01\" zfar=\"50\"/>\n  </visual>\n"
         << "  <default>\n"
         << "    <geom condim=\"" << c.condim << "\" friction=\"" << num(c.friction) << " "
         << num(c.torsional_friction) << " " << num(c.rolling_friction) << "\" solref=\"" << num(c.solref_timeconst)
         << " " << num(c.solref_dampratio) << "\" margin=\"" << num(c.margin) << "\"/>\n"
         << "  </default>\n"
         << "  <asset>\n"
         << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.75 0.8 0.88\" rgb2=\"0.3 0.33 0.4\""
            " width=\"256\" height=\"256\"/>\n"
         << "    <texture name=\"floor_tex\" type=\"2d\" builtin=\"checker\" rgb1=\"0.55 0.57 0.6\" rgb2=\"0.45 0.47 0.5\""
            " width=\"256\" height=\"256\"/>\n"
         << "    <material name=\"floor_mat\" texture=\"floor_tex\" texrepeat=\"8 8\" reflectance=\"0.05\"/>\n"
         << "    <texture name=\"wood_tex\" type=\"2d\" builtin=\"flat\" rgb1=\"0.62 0.45 0.3\" width=\"64\" height=\"64\""
            " mark=\"random\" random=\"0.15\" markrgb=\"0.5 0.36 0.24\"/>\n"
         << "    <material name=\"table_mat\" texture=\"wood_tex\" texrepeat=\"4 4\"/>\n"
         << extra_assets << "  </asset>\n"
         << "  <worldbody>\n"
         << "    <light name=\"key\" pos=\"1.5 -1.5 3.5\" dir=\"-0.3 0.3 -1\" directional=\"true\" diffuse=\"0.7 0.7 0.7\""
            " castshadow=\"true\"/>\n"
         << "    <light name=\"fill\" pos=\"-1 1 3\" dir=\"0.3 -0.2 -1\" directional=\"true\" diffuse=\"0.35 0.35 0.35\""
            " castshadow=\"false\"/>\n"
         << "    <geom name=\"floor\" type=\"plane\" size=\"6 6 0.1\" material=\"floor_mat\" contype=\""
         << ContactBits::kWorld << "\" conaffinity=\"" << ContactBits::kWorld << "\" pos=\"0 0 " << num(floor_z) << "\"/>\n";
  }

  const char* solver() const {
    if (o_.physics.solver == "cg") return "CG";
    if (o_.physics.solver == "pgs") return "PGS";
    return "Newton";
  }

  const char* integrator() const {
    if (o_.physics.integrator == "euler") return "Euler";
    if (o_.physics.integrator == "rk4") return "RK4";
    return "implicit";
  }

  void checkMasses() const {
    for (const auto& joint : model_.joints()) {
      if (!joint.movable()) continue;
      const auto& link = model_.links()[joint.child_link];
      if (!link.inertial || link.inertial->mass <= 0)
        throw std::runtime_error("URDF '" + model_.source() + "': link '" + link.name +
                                 "' moves (joint '" + joint.name + "') but has no positive mass");
    }
  }

  void writeTable() {
    const auto& t = o_.table;
    if (!t.enabled) return;
    const double cx = t.front_x + 0.5 * t.depth;
    const double leg = t.height - t.thickness;
    out_ << "    <body name=\"table\" pos=\"" << num(cx) << " 0 0\">\n"
         << "      <geom name=\"table_top\" type=\"box\" size=\"" << num(0.5 * t.depth) << " " << num(0.5 * t.width)
         << " " << num(0.5 * t.thickness) << "\" pos=\"0 0 " << num(t.height - 0.5 * t.thickness)
         << "\" material=\"table_mat\" contype=\"" << ContactBits::kWorld << "\" conaffinity=\"15\"/>\n";
    int k = 0;
    for (const double sx : {-1.0, 1.0})
      for (const double sy : {-1.0, 1.0})
        out_ << "      <geom name=\"table_leg" << k++ << "\" type=\"box\" size=\"0.025 0.025 " << num(0.5 * leg)
             << "\" pos=\"" << num(sx * (0.5 * t.depth - 0.05)) << " " << num(sy * (0.5 * t.width - 0.05)) << " "
             << num(0.5 * leg) << "\" rgba=\"0.35 0.25 0.18 1\" contype=\"" << ContactBits::kWorld
             << "\" conaffinity=\"15\"/>\n";
    out_ << "    </body>\n";
  }

  void writeBody(int joint_index, int depth) {
    const auto& joint = model_.joints()[joint_index];
    const int link_index = joint.child_link;
    const auto& link = model_.links()[link_index];
    const std::string pad(depth * 2, ' ');
    out_ << pad << "<body name=\"" << link.name << "\" " << poseAttributes(joint.T_parent_joint) << ">\n";
    if (link.inertial && link.inertial->mass > 0) {
      const auto& I = link.inertial->inertia_link;
      Eigen::VectorXd full(6);
      full << I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2);
      out_ << pad << "  <inertial pos=\"" << vec(link.inertial->com_link) << "\" mass=\"" << num(link.inertial->mass)
           << "\" fullinertia=\"" << vec(full) << "\"/>\n";
    }
    if (joint.movable()) writeJoint(joint, pad + "  ");
    if (link.name == o_.kinect_frame)
      out_ << pad << "  <camera name=\"kinect2\" quat=\"0 1 0 0\" fovy=\"" << num(kinectFovyDegrees()) << "\"/>\n";
    writeGeoms(link_index, depth + 1);
    for (const int child : link.child_joints) writeBody(child, depth + 1);
    out_ << pad << "</body>\n";
  }

  double kinectFovyDegrees() const { return 2.0 * std::atan(0.5 * o_.kinect.height / o_.kinect.fy) * 180.0 / M_PI; }

  const ServoOptions& servoFor(int joint_index) const {
    const auto in = [&](const std::vector<int>& v) {
      for (const int j : v)
        if (j == joint_index) return true;
      return false;
    };
    if (in(layout_.torso)) return o_.actuators.torso;
    if (in(layout_.left_arm) || in(layout_.right_arm)) return o_.actuators.arm;
    return o_.actuators.hand;
  }

  void writeJoint(const kinematics::Joint& joint, const std::string& pad) {
    // Mimic joints take the damping/armature of their master's group so the coupling stays soft-free.
    const int group_joint = joint.mimic ? joint.mimic->master_joint : static_cast<int>(&joint - &model_.joints()[0]);
    const ServoOptions& servo = servoFor(group_joint);
    const bool hand = layout_.link_in_hand[joint.child_link];
    const double scale = hand ? 1.0 : joint.effort / 147.0;
    out_ << pad << "<joint name=\"" << joint.name << "\" type=\""
         << (joint.type == JointType::kPrismatic ? "slide" : "hinge") << "\" axis=\"" << vec(joint.axis) << "\"";
    if (joint.type != JointType::kContinuous)
      out_ << " limited=\"true\" range=\"" << num(joint.lower) << " " << num(joint.upper) << "\"";
    out_ << " damping=\"" << num(servo.damping * std::max(scale, 0.1)) << "\" armature=\"" << num(servo.armature)
         << "\" frictionloss=\"" << num(servo.frictionloss) << "\"/>\n";
  }

  void writeGeoms(int link_index, int depth) {
    const auto& link = model_.links()[link_index];
    const std::string pad(depth * 2, ' ');
    const int bits = groupBits(layout_.link_group[link_index]);
    const int affinity = (ContactBits::kWorld | ContactBits::kBody | ContactBits::kLeft | ContactBits::kRight) & ~bits;
    const bool finger = layout_.link_in_hand[link_index];
    std::vector<bool> visual_used(link.visuals.size(), false);
    int k = 0;
    for (const auto& shape : link.collisions) {
      Eigen::Vector4d rgba = shape.rgba;
      for (size_t v = 0; v < link.visuals.size(); ++v)
        if (!visual_used[v] && sameShape(shape, link.visuals[v])) {
          visual_used[v] = true;
          rgba = link.visuals[v].rgba;
          break;
        }
      out_ << pad << "<geom name=\"" << link.name << "_c" << k++ << "\" " << geomShape(shape) << " "
           << poseAttributes(shape.T_link_shape) << " rgba=\"" << vec(rgba) << "\" contype=\"" << bits
           << "\" conaffinity=\"" << affinity << "\"";
      if (finger) out_ << " condim=\"" << o_.contacts.finger_condim << "\"";
      out_ << "/>\n";
    }
    k = 0;
    for (size_t v = 0; v < link.visuals.size(); ++v) {
      if (visual_used[v]) continue;
      const auto& shape = link.visuals[v];
      out_ << pad << "<geom name=\"" << link.name << "_v" << k++ << "\" " << geomShape(shape) << " "
           << poseAttributes(shape.T_link_shape) << " rgba=\"" << vec(shape.rgba)
           << "\" contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n";
    }
  }

  // Links two or fewer moving joints apart in different collision groups (a shoulder against
  // the torso) touch by construction: exclude them. MuJoCo already filters parent and child.
  void writeContactExcludes(int root) {
    std::set<std::pair<std::string, std::string>> pairs;
    const auto& links = model_.links();
    for (size_t l = 0; l < links.size(); ++l) {
      if (links[l].collisions.empty() || !below(static_cast<int>(l), root)) continue;
      int moving = 0;
      for (int j = links[l].parent_joint; j >= 0; j = links[model_.joints()[j].parent_link].parent_joint) {
        if (model_.joints()[j].movable() && ++moving > 2) break;
        const int ancestor = model_.joints()[j].parent_link;
        if (!below(ancestor, root) || ancestor == root) break;  // the root is the mount's body
        if (links[ancestor].collisions.empty() || layout_.link_group[ancestor] == layout_.link_group[l]) continue;
        pairs.insert({links[ancestor].name, links[l].name});
      }
    }
    if (pairs.empty()) return;
    out_ << "  <contact>\n";
    for (const auto& [a, b] : pairs) out_ << "    <exclude body1=\"" << a << "\" body2=\"" << b << "\"/>\n";
    out_ << "  </contact>\n";
  }

  void writeEqualities(int root, bool own_section = true) {
    std::ostringstream eq;
    for (const auto& joint : model_.joints()) {
      if (!joint.mimic || !below(joint.child_link, root)) continue;
      eq << "    <joint name=\"mimic_" << joint.name << "\" joint1=\"" << joint.name << "\" joint2=\""
         << model_.joints()[joint.mimic->master_joint].name << "\" polycoef=\"" << num(joint.mimic->offset) << " "
         << num(joint.mimic->multiplier) << " 0 0 0\" solref=\"" << num(o_.actuators.mimic_solref_timeconst)
         << " 1\"/>\n";
    }
    if (!own_section) out_ << eq.str();
    else if (!eq.str().empty()) out_ << "  <equality>\n" << eq.str() << "  </equality>\n";
  }

  void writeActuators(int root) {
    out_ << "  <actuator>\n";
    auto servo = [&](int joint_index, bool hand) {
      const auto& joint = model_.joints()[joint_index];
      if (!below(joint.child_link, root)) return;
      const ServoOptions& s = servoFor(joint_index);
      const double effort = hand ? o_.actuators.hand_effort : joint.effort;
      const double scale = hand ? 1.0 : joint.effort / 147.0;
      const double kp = s.kp * scale, kv = s.kv * scale;
      out_ << "    <general name=\"" << joint.name << "\" joint=\"" << joint.name << "\" gaintype=\"fixed\" gainprm=\""
           << num(kp) << "\" biastype=\"affine\" biasprm=\"0 " << num(-kp) << " " << num(-kv) << "\" forcelimited=\"true\" forcerange=\""
           << num(-effort * s.effort_scale) << " " << num(effort * s.effort_scale) << "\"/>\n";
    };
    for (const int j : layout_.bodyJoints()) servo(j, false);
    for (const int j : layout_.left_hand) servo(j, true);
    for (const int j : layout_.right_hand) servo(j, true);
    out_ << "  </actuator>\n";
  }

  const kinematics::RobotModel& model_;
  const RobotLayout& layout_;
  const SimOptions& o_;
  std::ostringstream out_;
};

}  // namespace

std::string writeMjcf(const kinematics::RobotModel& model, const RobotLayout& layout, const SimOptions& options,
                      const std::string& extra_worldbody, const std::string& extra_assets) {
  return Writer(model, layout, options).write(extra_worldbody, extra_assets);
}

std::string writeFloatingHandMjcf(const kinematics::RobotModel& model, const RobotLayout& layout,
                                  const SimOptions& options, const std::string& hand_root_link, double weld_timeconst,
                                  const std::string& extra_worldbody, const std::string& extra_assets) {
  if (!model.hasLink(hand_root_link))
    throw std::runtime_error("URDF '" + model.source() + "': no hand root link '" + hand_root_link + "'");
  return Writer(model, layout, options).writeFloatingHand(model.linkIndex(hand_root_link), weld_timeconst, extra_worldbody, extra_assets);
}

}  // namespace dualpick::sim
