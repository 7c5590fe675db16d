#include "dualpick/sim/object_mjcf.h"

#include <Eigen/Eigenvalues>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dualpick/core/objects/convex_decomposition.h"

namespace dualpick::sim {
namespace {

// printf's %.9g (9 digits hold a float, MuJoCo's mesh type), without printf's locale and parsing:
// a can's surface has ~130 000 coordinates and 260 000 indices.
void appendNum(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 9);
  s.append(buf, r.ptr);
}

std::string num(double v) {
  std::string s;
  appendNum(s, v);
  return s;
}

std::string vertexList(const std::vector<Eigen::Vector3d>& vertices) {
  std::string s;
  s.reserve(vertices.size() * 30);
  for (size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (i || k) s += ' ';
      appendNum(s, vertices[i][k]);
    }
  }
  return s;
}

std::string faceList(const std::vector<Eigen::Vector3i>& triangles) {
  std::string s;
  s.reserve(triangles.size() * 18);
  char buf[16];
  for (size_t i = 0; i < triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (i || k) s += ' ';
      s.append(buf, std::to_chars(buf, buf + sizeof(buf), triangles[i][k]).ptr);
    }
  }
  return s;
}

bool validName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

}  // namespace

double lowestCollisionPoint(const objects::ObjectInstance& instance) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& part : instance.collision) {
    for (const auto& p : part.points) lowest = std::min(lowest, p.z());
  }
  if (!std::isfinite(lowest)) {
    throw std::invalid_argument("object '" + instance.name + "' has no collision points");
  }
  return lowest;
}

ObjectMjcf objectMjcf(const objects::ObjectInstance& instance, const std::string& body_name,
                      const Eigen::Isometry3d& T_world_object, const ObjectMjcfOptions& options) {
  const std::string what = "object '" + instance.name + "'";
  if (!validName(body_name)) throw std::invalid_argument(what + ": bad MJCF body name '" + body_name + "'");
  if (instance.collision.empty()) throw std::invalid_argument(what + " has no collision parts");
  if (!(instance.mass > 0.0) || !std::isfinite(instance.mass)) {
    throw std::invalid_argument(what + " has a non-positive mass " + num(instance.mass));
  }
  const Eigen::Matrix3d I = 0.5 * (instance.inertia + instance.inertia.transpose());
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  if (!(eig.minCoeff() > 0.0) || !I.allFinite()) {
    throw std::invalid_argument(what + " has an inertia that is not positive definite");
  }
  // MuJoCo's compiler checks the triangle inequality of the principal moments.
  if (eig[0] + eig[1] < eig[2] * (1.0 - 1e-9)) {
    throw std::invalid_argument(what + " has principal moments that violate the triangle inequality");
  }

  ObjectMjcf out;
  std::ostringstream assets, body;
  const std::string p = body_name + "_";
  if (options.visual && !instance.surface.empty()) {
    assets << "    <mesh name=\"" << p << "surface\" vertex=\"" << vertexList(instance.surface.vertices) << "\" face=\""
           << faceList(instance.surface.triangles) << "\"/>\n";
  }
  for (size_t k = 0; k < instance.collision.size(); ++k) {
    const auto hull = objects::partHull(instance.collision[k], options.min_part_thickness);
    assets << "    <mesh name=\"" << p << "part" << k << "\" vertex=\"" << vertexList(hull.vertices) << "\" face=\""
           << faceList(hull.triangles) << "\"/>\n";
  }

  // Parts of a trigger go into a child body on a spring-loaded slide joint; the rest is the
  // object's rigid body. A trigger naming no part is a generator bug.
  std::vector<int> part_trigger(instance.collision.size(), -1);
  for (size_t t = 0; t < instance.triggers.size(); ++t) {
    bool found = false;
    for (size_t k = 0; k < instance.collision.size(); ++k)
      if (instance.collision[k].name == instance.triggers[t].part) part_trigger[k] = static_cast<int>(t), found = true;
    if (!found) throw std::invalid_argument(what + ": trigger part '" + instance.triggers[t].part + "' is no collision part");
  }
  double trigger_mass = 0.0;
  for (const auto& t : instance.triggers) trigger_mass += t.mass;
  if (!(trigger_mass < instance.mass)) throw std::invalid_argument(what + ": its triggers weigh as much as the whole");
  const auto partGeom = [&](size_t k, const std::string& pad) {
    body << pad << "<geom name=\"" << p << instance.collision[k].name << "_" << k << "\" type=\"mesh\" mesh=\"" << p
         << "part" << k << "\" contype=\"1\" conaffinity=\"15\" condim=\"" << options.condim << "\" friction=\""
         << options.friction << "\" group=\"" << options.collision_group << "\" rgba=\"" << options.collision_rgba
         << "\" mass=\"0\"/>\n";
  };

  const Eigen::Vector3d pos = T_world_object.translation();
  const Eigen::Quaterniond q(T_world_object.linear());
  const double body_mass = instance.mass - trigger_mass;
  const Eigen::Matrix3d I_body = I * (body_mass / instance.mass);
  body << "    <body name=\"" << body_name << "\" pos=\"" << num(pos.x()) << " " << num(pos.y()) << " " << num(pos.z())
       << "\" quat=\"" << num(q.w()) << " " << num(q.x()) << " " << num(q.y()) << " " << num(q.z()) << "\">\n"
       << "      <freejoint name=\"" << p << "joint\"/>\n"
       << "      <inertial pos=\"" << num(instance.com.x()) << " " << num(instance.com.y()) << " " << num(instance.com.z())
       << "\" mass=\"" << num(body_mass) << "\" fullinertia=\"" << num(I_body(0, 0)) << " " << num(I_body(1, 1)) << " "
       << num(I_body(2, 2)) << " " << num(I_body(0, 1)) << " " << num(I_body(0, 2)) << " " << num(I_body(1, 2)) << "\"/>\n";
  if (options.visual && !instance.surface.empty()) {
    body << "      <geom name=\"" << p << "surface\" type=\"mesh\" mesh=\"" << p << "surface\" contype=\"0\" conaffinity=\"0\""
         << " group=\"" << options.visual_group << "\" rgba=\"" << options.rgba << "\" mass=\"0\"/>\n";
  }
  for (size_t k = 0; k < instance.collision.size(); ++k)
    if (part_trigger[k] < 0) partGeom(k, "      ");
  for (size_t t = 0; t < instance.triggers.size(); ++t) {
    const objects::TriggerJoint& trigger = instance.triggers[t];
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    int count = 0;
    for (size_t k = 0; k < instance.collision.size(); ++k)
      if (part_trigger[k] == static_cast<int>(t))
        for (const auto& point : instance.collision[k].points) centre += point, ++count;
    centre /= std::max(count, 1);
    // A small solid the size of a trigger (2 cm): its inertia only has to be positive and plausible.
    const double inertia = trigger.mass * 0.02 * 0.02 / 6.0;
    const std::string name = p + "trigger" + std::to_string(t);
    body << "      <body name=\"" << name << "\">\n"
         << "        <joint name=\"" << name << "\" type=\"slide\" axis=\"" << num(trigger.axis.x()) << " "
         << num(trigger.axis.y()) << " " << num(trigger.axis.z()) << "\" limited=\"true\" range=\"0 "
         << num(trigger.travel) << "\" stiffness=\"" << num(trigger.stiffness) << "\" springref=\""
         << num(-trigger.preload / trigger.stiffness) << "\" damping=\"" << num(trigger.damping) << "\"/>\n"
         << "        <inertial pos=\"" << num(centre.x()) << " " << num(centre.y()) << " " << num(centre.z())
         << "\" mass=\"" << num(trigger.mass) << "\" diaginertia=\"" << num(inertia) << " " << num(inertia) << " "
         << num(inertia) << "\"/>\n";
    for (size_t k = 0; k < instance.collision.size(); ++k)
      if (part_trigger[k] == static_cast<int>(t)) partGeom(k, "        ");
    body << "      </body>\n";
  }
  body << "    </body>\n";
  out.assets = assets.str();
  out.body = body.str();
  return out;
}

std::string standaloneMjcf(const objects::ObjectInstance& instance, const ObjectMjcfOptions& options) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = -lowestCollisionPoint(instance);
  const ObjectMjcf o = objectMjcf(instance, "object", T, options);
  std::ostringstream xml;
  xml << "<mujoco model=\"" << (validName(instance.name) ? instance.name : std::string("object")) << "\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "  <option timestep=\"0.002\" cone=\"elliptic\" impratio=\"5\"/>\n"
      << "  <asset>\n"
      << o.assets << "  </asset>\n"
      << "  <worldbody>\n"
      << "    <light pos=\"0 0 3\" dir=\"0 0 -1\"/>\n"
      << "    <geom name=\"floor\" type=\"plane\" size=\"2 2 0.1\" contype=\"1\" conaffinity=\"15\" rgba=\"0.8 0.8 0.8 1\"/>\n"
      << o.body << "  </worldbody>\n"
      << "</mujoco>\n";
  return xml.str();
}

}  // namespace dualpick::sim
