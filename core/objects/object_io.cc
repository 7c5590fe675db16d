#include "dualpick/core/objects/object_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace dualpick::objects {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", vec(T.translation())}, {"quaternion_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

json grasp(const HandGrasp& g) {
  return {{"region", g.region},
          {"posture", g.posture},
          {"T_object_pregrasp", pose(g.T_object_pregrasp)},
          {"T_object_grasp", pose(g.T_object_grasp)},
          {"palm_contact", vec(g.palm_contact)}};
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error("object file '" + file_ + "': '" + field + "' " + what);
  }
  const json& at(const json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) fail(path + key, "is missing");
    return j.at(key);
  }
  double number(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_number()) fail(path + key, "must be a number");
    return v.get<double>();
  }
  std::string text(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_string()) fail(path + key, "must be a string");
    return v.get<std::string>();
  }
  Eigen::Vector3d vector(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      fail(path, "must be [x, y, z]");
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  }
  Eigen::Isometry3d isometry(const json& j, const std::string& path) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = vector(at(j, "position", path + "."), path + ".position");
    const json& q = at(j, "quaternion_wxyz", path + ".");
    if (!q.is_array() || q.size() != 4) fail(path + ".quaternion_wxyz", "must be [w, x, y, z]");
    const Eigen::Quaterniond quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
    if (std::abs(quat.norm() - 1.0) > 1e-6) fail(path + ".quaternion_wxyz", "is not a unit quaternion");
    T.linear() = quat.toRotationMatrix();
    return T;
  }
  HandGrasp handGrasp(const json& j, const std::string& path) const {
    HandGrasp g;
    g.region = text(j, "region", path + ".");
    g.posture = text(j, "posture", path + ".");
    g.T_object_pregrasp = isometry(at(j, "T_object_pregrasp", path + "."), path + ".T_object_pregrasp");
    g.T_object_grasp = isometry(at(j, "T_object_grasp", path + "."), path + ".T_object_grasp");
    g.palm_contact = vector(at(j, "palm_contact", path + "."), path + ".palm_contact");
    return g;
  }

 private:
  std::string file_;
};

void writeText(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out || !(out << text)) throw std::runtime_error("cannot write '" + path + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot write '" + path + "': " + ec.message());
}

// OBJ with the vertices and faces only, read back by readInstance.
TriangleMesh readObj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("surface file '" + path + "': cannot open");
  TriangleMesh mesh;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(ls >> v.x() >> v.y() >> v.z())) throw std::runtime_error("surface file '" + path + "': bad vertex on line " + std::to_string(number));
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      Eigen::Vector3i f;
      if (!(ls >> f.x() >> f.y() >> f.z())) throw std::runtime_error("surface file '" + path + "': bad face on line " + std::to_string(number));
      f.array() -= 1;
      if ((f.array() < 0).any() || (f.array() >= static_cast<int>(mesh.vertices.size())).any())
        throw std::runtime_error("surface file '" + path + "': face index out of range on line " + std::to_string(number));
      mesh.triangles.push_back(f);
    }
  }
  return mesh;
}

}  // namespace

void writeInstance(const std::string& dir, const ObjectInstance& o) {
  json parts = json::array();
  for (const auto& part : o.collision) {
    json points = json::array();
    for (const auto& p : part.points) points.push_back(vec(p));
    parts.push_back({{"name", part.name}, {"points", points}});
  }
  json functional = json::array();
  for (const auto& f : o.functional) {
    json region = {{"name", f.name}, {"centre", vec(f.centre)}, {"radius", f.radius}};
    if (!f.path.empty()) {
      region["path"] = json::array();
      for (const auto& p : f.path) region["path"].push_back(vec(p));
    }
    functional.push_back(region);
  }
  json triggers = json::array();
  for (const auto& t : o.triggers)
    triggers.push_back({{"part", t.part}, {"axis", vec(t.axis)}, {"travel", t.travel}, {"stiffness", t.stiffness},
                        {"preload", t.preload}, {"mass", t.mass}, {"damping", t.damping}});
  json inertia = json::array();
  for (int r = 0; r < 3; ++r) inertia.push_back(vec(o.inertia.row(r).transpose()));
  const json j = {{"name", o.name},
                  {"category", o.category},
                  {"split", toString(o.split)},
                  {"seed", o.seed},
                  {"parameters", o.parameters},
                  {"surface", o.name + ".obj"},
                  {"density", o.density},
                  {"mass", o.mass},
                  {"com", vec(o.com)},
                  {"inertia", inertia},
                  {"collision", parts},
                  {"grasps", {{"left", grasp(o.left)}, {"right", grasp(o.right)}}},
                  {"functional", functional},
                  {"triggers", triggers}};
  writeText(dir + "/" + o.name + ".json", j.dump(1) + "\n");
  writeObj(dir + "/" + o.name + ".obj", o.surface);
}

ObjectInstance readInstance(const std::string& json_path) {
  std::ifstream in(json_path);
  if (!in) throw std::runtime_error("object file '" + json_path + "': cannot open");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error("object file '" + json_path + "': not valid JSON: " + e.what());
  }
  const Reader r(json_path);
  ObjectInstance o;
  o.name = r.text(j, "name", "");
  o.category = r.text(j, "category", "");
  try {
    o.split = splitFromString(r.text(j, "split", ""));
  } catch (const std::invalid_argument& e) {
    r.fail("split", e.what());
  }
  o.seed = static_cast<unsigned long long>(r.number(j, "seed", ""));
  for (const auto& [key, value] : r.at(j, "parameters", "").items()) {
    if (!value.is_number()) r.fail("parameters." + key, "must be a number");
    o.parameters[key] = value.get<double>();
  }
  o.density = r.number(j, "density", "");
  o.mass = r.number(j, "mass", "");
  if (!(o.mass > 0)) r.fail("mass", "must be positive");
  o.com = r.vector(r.at(j, "com", ""), "com");
  const json& inertia = r.at(j, "inertia", "");
  if (!inertia.is_array() || inertia.size() != 3) r.fail("inertia", "must be a 3x3 matrix");
  for (int row = 0; row < 3; ++row) o.inertia.row(row) = r.vector(inertia[static_cast<size_t>(row)], "inertia").transpose();
  const json& parts = r.at(j, "collision", "");
  if (!parts.is_array() || parts.empty()) r.fail("collision", "must be a non-empty list of parts");
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string path = "collision[" + std::to_string(i) + "]";
    ConvexPart part;
    part.name = r.text(parts[i], "name", path + ".");
    const json& points = r.at(parts[i], "points", path + ".");
    if (!points.is_array() || points.size() < 4) r.fail(path + ".points", "needs at least 4 points");
    for (const auto& p : points) part.points.push_back(r.vector(p, path + ".points"));
    o.collision.push_back(part);
  }
  const json& grasps = r.at(j, "grasps", "");
  o.left = r.handGrasp(r.at(grasps, "left", "grasps."), "grasps.left");
  o.right = r.handGrasp(r.at(grasps, "right", "grasps."), "grasps.right");
  for (const auto& f : r.at(j, "functional", "")) {
    FunctionalRegion region;
    region.name = r.text(f, "name", "functional.");
    region.centre = r.vector(r.at(f, "centre", "functional."), "functional.centre");
    region.radius = r.number(f, "radius", "functional.");
    if (f.contains("path")) {  // optional: a tube about the polyline
      const json& path = f.at("path");
      if (!path.is_array() || path.size() < 2) r.fail("functional." + region.name + ".path", "needs at least 2 points");
      for (const auto& p : path) region.path.push_back(r.vector(p, "functional." + region.name + ".path"));
    }
    o.functional.push_back(region);
  }
  if (j.contains("triggers")) {  // optional: rigid objects have none
    const json& triggers = j.at("triggers");
    if (!triggers.is_array()) r.fail("triggers", "must be a list");
    for (size_t i = 0; i < triggers.size(); ++i) {
      const std::string path = "triggers[" + std::to_string(i) + "]";
      TriggerJoint t;
      t.part = r.text(triggers[i], "part", path + ".");
      t.axis = r.vector(r.at(triggers[i], "axis", path + "."), path + ".axis");
      if (!(std::abs(t.axis.norm() - 1.0) < 1e-6)) r.fail(path + ".axis", "must be a unit vector");
      t.travel = r.number(triggers[i], "travel", path + ".");
      t.stiffness = r.number(triggers[i], "stiffness", path + ".");
      t.preload = r.number(triggers[i], "preload", path + ".");
      t.mass = r.number(triggers[i], "mass", path + ".");
      t.damping = r.number(triggers[i], "damping", path + ".");
      if (!(t.travel > 0) || !(t.stiffness > 0) || !(t.preload >= 0) || !(t.mass > 0) || !(t.mass < o.mass) ||
          !(t.damping >= 0))
        r.fail(path, "needs travel, stiffness and mass > 0 (mass below the object's), preload and damping >= 0");
      bool found = false;
      for (const auto& part : o.collision) found = found || part.name == t.part;
      if (!found) r.fail(path + ".part", "names no collision part ('" + t.part + "')");
      o.triggers.push_back(t);
    }
  }
  const std::string surface = r.text(j, "surface", "");
  try {
    o.surface = readObj((std::filesystem::path(json_path).parent_path() / surface).string());
  } catch (const std::runtime_error& e) {
    r.fail("surface", e.what());
  }
  return o;
}

}  // namespace dualpick::objects
