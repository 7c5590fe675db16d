// Reading and writing canonical grasping motions (grasp_file.h), strictly: every key known.
#include "dualpick/core/shape/grasp_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dualpick::shape {
namespace {

constexpr double kUnitTolerance = 1e-6;  // |q| of a written quaternion (9 digits)

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw std::runtime_error("grasp file '" + path_ + "': " + field + ": " + why);
  }
  void onlyKeys(const YAML::Node& n, const std::string& where, const std::set<std::string>& keys) const {
    if (!n.IsMap()) fail(where.empty() ? "top level" : where, "must be a map");
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) fail(where.empty() ? "top level" : where, "has a key that is not a name");
      const std::string key = kv.first.Scalar();
      if (!keys.count(key)) {
        std::string known;
        for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
        fail(where + (where.empty() ? "" : ".") + key, "unknown field (known: " + known + ")");
      }
    }
  }
  YAML::Node at(const YAML::Node& n, const std::string& where, const std::string& key) const {
    const YAML::Node v = n[key];
    if (!v) fail(where + (where.empty() ? "" : ".") + key, "missing");
    return v;
  }
  std::string text(const YAML::Node& n, const std::string& where, const std::string& key) const {
    const YAML::Node v = at(n, where, key);
    if (!v.IsScalar() || v.as<std::string>().empty()) fail(where + "." + key, "must be a non-empty string");
    return v.as<std::string>();
  }
  Eigen::VectorXd numbers(const YAML::Node& n, const std::string& field, int count) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != count)
      fail(field, "must be a list of " + std::to_string(count) + " numbers");
    Eigen::VectorXd v(count);
    for (int k = 0; k < count; ++k) {
      try {
        v[k] = n[static_cast<std::size_t>(k)].as<double>();
      } catch (const YAML::Exception&) {
        fail(field, "element " + std::to_string(k) + " is not a number");
      }
      if (!std::isfinite(v[k])) fail(field, "element " + std::to_string(k) + " is not finite");
    }
    return v;
  }
  Eigen::Isometry3d pose(const YAML::Node& n, const std::string& where) const {
    onlyKeys(n, where, {"position", "quaternion"});
    const Eigen::VectorXd p = numbers(at(n, where, "position"), where + ".position", 3);
    const Eigen::VectorXd q = numbers(at(n, where, "quaternion"), where + ".quaternion", 4);
    if (std::abs(q.norm() - 1.0) > kUnitTolerance) fail(where + ".quaternion", "must be a unit quaternion [w, x, y, z]");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    T.translation() = p;
    return T;
  }
  CanonicalHandMotion hand(const YAML::Node& n, const std::string& where) const {
    onlyKeys(n, where, {"region", "posture", "function", "pregrasp", "grasp", "anchor"});
    CanonicalHandMotion h;
    h.region = text(n, where, "region");
    h.posture = text(n, where, "posture");
    const std::string f = text(n, where, "function");
    if (f == "trigger") h.function = GraspFunction::kTrigger;
    else if (f == "region") h.function = GraspFunction::kRegion;
    else if (f == "hold") h.function = GraspFunction::kHold;
    else fail(where + ".function", "'" + f + "' is not trigger, region or hold");
    h.T_canonical_pregrasp = pose(at(n, where, "pregrasp"), where + ".pregrasp");
    h.T_canonical_grasp = pose(at(n, where, "grasp"), where + ".grasp");
    h.anchor = numbers(at(n, where, "anchor"), where + ".anchor", 3);
    return h;
  }

 private:
  std::string path_;
};

std::string num(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;  // round-off of a zero, written as one
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string poseYaml(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  return "{position: [" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "], quaternion: [" + num(q.w()) + ", " +
         num(q.x()) + ", " + num(q.y()) + ", " + num(q.z()) + "]}";
}

}  // namespace

const char* toString(GraspFunction f) {
  switch (f) {
    case GraspFunction::kTrigger: return "trigger";
    case GraspFunction::kRegion: return "region";
    case GraspFunction::kHold: return "hold";
  }
  return "unknown";
}

AnchoredGrasp CanonicalVariant::anchored() const {
  return anchorGrasp({left.T_canonical_pregrasp, left.T_canonical_grasp, right.T_canonical_pregrasp, right.T_canonical_grasp},
                     left.anchor, right.anchor);
}

const CanonicalVariant& CanonicalGrasps::variant(const std::string& name) const {
  std::string known;
  for (const auto& v : variants) {
    if (v.name == name) return v;
    known += (known.empty() ? "" : ", ") + v.name;
  }
  throw std::invalid_argument("the " + category + " grasps have no variant '" + name + "' (known: " + known + ")");
}

CanonicalGrasps loadCanonicalGrasps(const std::string& path) {
  const Reader r(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error("grasp file '" + path + "': cannot open");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("grasp file '" + path + "': not valid YAML: " + e.what());
  }
  r.onlyKeys(root, "", {"format_version", "category", "canonical_instance", "variants"});
  const YAML::Node version = r.at(root, "", "format_version");
  if (!version.IsScalar() || version.as<std::string>() != std::to_string(CanonicalGrasps::kFormatVersion))
    r.fail("format_version", "must be " + std::to_string(CanonicalGrasps::kFormatVersion));
  CanonicalGrasps g;
  g.category = r.text(root, "", "category");
  g.canonical_instance = r.text(root, "", "canonical_instance");
  const YAML::Node variants = r.at(root, "", "variants");
  if (!variants.IsSequence() || variants.size() == 0) r.fail("variants", "must be a non-empty list");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string where = "variants[" + std::to_string(i) + "]";
    r.onlyKeys(variants[i], where, {"name", "designed_on", "left", "right"});
    CanonicalVariant v;
    v.name = r.text(variants[i], where, "name");
    v.designed_on = r.text(variants[i], where, "designed_on");
    v.left = r.hand(r.at(variants[i], where, "left"), where + ".left");
    v.right = r.hand(r.at(variants[i], where, "right"), where + ".right");
    if (v.left.function == GraspFunction::kHold && v.right.function == GraspFunction::kHold)
      r.fail(where, "variant '" + v.name + "' has no functional constraint (a hand with function trigger or region)");
    for (const auto& known : g.variants)
      if (known.name == v.name) r.fail(where + ".name", "'" + v.name + "' is given twice");
    g.variants.push_back(v);
  }
  return g;
}

std::string canonicalGraspsYaml(const CanonicalGrasps& g, const std::string& header_comment) {
  std::ostringstream y;
  std::istringstream comment(header_comment);
  for (std::string line; std::getline(comment, line);) y << "# " << line << "\n";
  y << "format_version: " << CanonicalGrasps::kFormatVersion << "\n"
    << "category: " << g.category << "\n"
    << "canonical_instance: " << g.canonical_instance << "\n"
    << "variants:\n";
  for (const auto& v : g.variants) {
    y << "  - name: " << v.name << "\n    designed_on: " << v.designed_on << "\n";
    for (const auto* h : {&v.left, &v.right}) {
      y << "    " << (h == &v.left ? "left" : "right") << ":\n"
        << "      region: " << h->region << "\n"
        << "      posture: " << h->posture << "\n"
        << "      function: " << toString(h->function) << "\n"
        << "      pregrasp: " << poseYaml(h->T_canonical_pregrasp) << "\n"
        << "      grasp: " << poseYaml(h->T_canonical_grasp) << "\n"
        << "      anchor: [" << num(h->anchor.x()) << ", " << num(h->anchor.y()) << ", " << num(h->anchor.z()) << "]\n";
    }
  }
  return y.str();
}

void checkAnchors(const CanonicalGrasps& g, const std::vector<Eigen::Vector3d>& points, const std::string& instance,
                  const std::string& source, double margin) {
  if (points.empty()) throw std::runtime_error(source + ": instance '" + instance + "' has no points");
  Eigen::Vector3d lo = points.front(), hi = lo;
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const auto& v : g.variants)
    for (const auto* h : {&v.left, &v.right})
      if ((h->anchor.array() < lo.array() - margin).any() || (h->anchor.array() > hi.array() + margin).any())
        throw std::runtime_error(source + ": variant '" + v.name + "', " + (h == &v.left ? "left" : "right") +
                                 " hand: anchor outside '" + instance + "''s bounding box (grown by " + num(margin) + " m)");
}

void checkAgainst(const CanonicalGrasps& g, const objects::ObjectInstance& o, const std::string& source, double margin) {
  if (o.surface.vertices.empty()) throw std::runtime_error(source + ": instance '" + o.name + "' has no surface");
  checkAnchors(g, o.surface.vertices, o.name, source, margin);
  for (const auto& v : g.variants)
    for (const auto* h : {&v.left, &v.right}) {
      if (h->function != GraspFunction::kRegion) continue;
      bool found = false;
      for (const auto& f : o.functional) found = found || f.name == h->region;
      if (!found)
        throw std::runtime_error(source + ": variant '" + v.name + "', " + (h == &v.left ? "left" : "right") + " hand: '" +
                                 o.name + "' has no functional region '" + h->region + "'");
    }
}

}  // namespace dualpick::shape
