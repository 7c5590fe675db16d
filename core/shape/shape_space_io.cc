// The shape-space file: versioned JSON (format "dualpick-shape-space", version 4).
//
// Layout (top-level keys in this order; each row of a matrix on its own line):
//   format, version, category, canonical_instance, training_instances (n names),
//   canonical: M rows [x, y, z] (m, object frame), beta (m), rotation_radius (m),
//   normalisation: {"mean": [x, y, z], "scale": s},
//   w_mean: 3M values (row-major x y z per canonical point),
//   w_basis: q COLUMNS, each a list of 3M values (column k = principal axis k),
//   latent_variances: q, explained_ratio: q, training_latents: n rows of q,
//   canonical_grasps: n objects {"instance", "variant", "left_pregrasp", "left_grasp",
//     "right_pregrasp", "right_grasp"}, each pose anchored {"translation": [x, y, z],
//     "rotation": 3 rows of 3, "anchor_in_hand": [x, y, z]} (AnchoredGrasp),
//   grasp_regressions: one object per distinct variant {"variant", "offset": 48,
//     "matrix": 48 rows of q, "bar_fraction": [left, right], each in [0, 1] or null}
//     (descriptor = offset + matrix x; GraspRegression::bar_fraction, null for NaN).
// Versions 1 (hand poses without anchors), 2 (one regression for all variants) and 3 (no
// bar_fraction) are refused:
// retrain (models/shape_spaces/README.md).
// Doubles are written by nlohmann's shortest round-trip formatting (17 significant digits at
// most), so a load returns bit-identical values. Non-finite values are refused on save (JSON
// has none). Loading checks every field's presence, type and size and their consistency, and
// throws std::runtime_error "shape space file 'PATH': field 'FIELD': what".
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dualpick/core/shape/shape_space.h"

namespace dualpick::shape {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "dualpick-shape-space";
constexpr int kDescriptorSize = kGraspDescriptorSize;
const std::string kPoseNames[4] = {"left_pregrasp", "left_grasp", "right_pregrasp", "right_grasp"};

class FileError {
 public:
  explicit FileError(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void operator()(const std::string& field, const std::string& what) const {
    throw std::runtime_error("shape space file '" + path_ + "': field '" + field + "': " + what);
  }
  [[noreturn]] void file(const std::string& what) const {
    throw std::runtime_error("shape space file '" + path_ + "': " + what);
  }

 private:
  std::string path_;
};

std::string str(std::size_t v) { return std::to_string(v); }
std::string str(Eigen::Index v) { return std::to_string(v); }

// ---- checks shared by save and load --------------------------------------------------------

void checkFinite(const FileError& fail, const std::string& field, const Eigen::MatrixXd& m) {
  if (!m.allFinite()) fail(field, "has non-finite values");
}

void checkPose(const FileError& fail, const std::string& field, const Eigen::Isometry3d& T) {
  checkFinite(fail, field, T.matrix());
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 || R.determinant() < 0.0)
    fail(field + ".rotation", "is not a rotation matrix");
  if (T.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) fail(field, "is not an isometry");
}

void checkModel(const ShapeSpaceModel& m, const FileError& fail) {
  const Eigen::Index M = m.canonical.rows(), q = m.w_basis.cols();
  const auto n = static_cast<Eigen::Index>(m.training_instances.size());
  if (m.category.empty()) fail("category", "is empty");
  if (n < 1) fail("training_instances", "is empty");
  std::set<std::string> names(m.training_instances.begin(), m.training_instances.end());
  if (static_cast<Eigen::Index>(names.size()) != n) fail("training_instances", "has duplicate names");
  if (!names.count(m.canonical_instance))
    fail("canonical_instance", "'" + m.canonical_instance + "' is not one of training_instances");
  if (M < 1) fail("canonical", "has no points");
  if (m.canonical.cols() != 3) fail("canonical", "has " + str(m.canonical.cols()) + " columns, expected 3");
  checkFinite(fail, "canonical", m.canonical);
  if (!(m.beta > 0.0) || !std::isfinite(m.beta)) fail("beta", "must be positive and finite");
  if (!(m.rotation_radius >= 0.0) || !std::isfinite(m.rotation_radius))
    fail("rotation_radius", "must be >= 0 and finite");
  checkFinite(fail, "normalisation.mean", m.normalisation.mean);
  if (!(m.normalisation.scale > 0.0) || !std::isfinite(m.normalisation.scale))
    fail("normalisation.scale", "must be positive and finite");
  if (m.w_mean.size() != 3 * M)
    fail("w_mean", "has " + str(m.w_mean.size()) + " values, expected " + str(3 * M) + " (3 x " + str(M) +
                       " canonical points)");
  checkFinite(fail, "w_mean", m.w_mean);
  if (q < 1) fail("w_basis", "has no columns");
  if (m.w_basis.rows() != 3 * M)
    fail("w_basis", "columns have " + str(m.w_basis.rows()) + " values, expected " + str(3 * M) + " (3 x " + str(M) +
                        " canonical points)");
  checkFinite(fail, "w_basis", m.w_basis);
  const double ortho = (m.w_basis.transpose() * m.w_basis - Eigen::MatrixXd::Identity(q, q)).cwiseAbs().maxCoeff();
  if (ortho > 1e-6) fail("w_basis", "columns are not orthonormal (deviation " + std::to_string(ortho) + ")");
  if (m.latent_variances.size() != q)
    fail("latent_variances", "has " + str(m.latent_variances.size()) + " values, expected " + str(q) +
                                 " (the columns of w_basis)");
  checkFinite(fail, "latent_variances", m.latent_variances);
  if ((m.latent_variances.array() < 0.0).any()) fail("latent_variances", "has negative values");
  if (m.explained_ratio.size() != q)
    fail("explained_ratio", "has " + str(m.explained_ratio.size()) + " values, expected " + str(q) +
                                " (the columns of w_basis)");
  checkFinite(fail, "explained_ratio", m.explained_ratio);
  if (m.training_latents.rows() != n || m.training_latents.cols() != q)
    fail("training_latents", "is " + str(m.training_latents.rows()) + " x " + str(m.training_latents.cols()) +
                                 ", expected " + str(n) + " x " + str(q) + " (training_instances x w_basis columns)");
  checkFinite(fail, "training_latents", m.training_latents);
  if (static_cast<Eigen::Index>(m.canonical_grasps.size()) != n)
    fail("canonical_grasps", "has " + str(m.canonical_grasps.size()) + " entries, expected " + str(n) +
                                 " (training_instances)");
  for (std::size_t i = 0; i < m.canonical_grasps.size(); ++i) {
    const std::string f = "canonical_grasps[" + str(i) + "].";
    const ControlPoses& c = m.canonical_grasps[i].anchors;
    checkPose(fail, f + "left_pregrasp", c.left_pregrasp);
    checkPose(fail, f + "left_grasp", c.left_grasp);
    checkPose(fail, f + "right_pregrasp", c.right_pregrasp);
    checkPose(fail, f + "right_grasp", c.right_grasp);
    for (std::size_t k = 0; k < 4; ++k)
      checkFinite(fail, f + kPoseNames[k] + ".anchor_in_hand", m.canonical_grasps[i].anchor_in_hand[k]);
  }
  if (static_cast<Eigen::Index>(m.grasp_variants.size()) != n)
    fail("canonical_grasps", "has " + str(m.grasp_variants.size()) + " variants, expected " + str(n) +
                                 " (training_instances)");
  if (m.grasp_regressions.empty()) fail("grasp_regressions", "is empty");
  std::set<std::string> regressed;
  for (std::size_t v = 0; v < m.grasp_regressions.size(); ++v) {
    const GraspRegression& g = m.grasp_regressions[v];
    const std::string f = "grasp_regressions[" + str(v) + "]";
    if (!regressed.insert(g.variant).second) fail(f + ".variant", "'" + g.variant + "' appears twice");
    if (g.offset.size() != kDescriptorSize)
      fail(f + ".offset", "has " + str(g.offset.size()) + " values, expected " + str(static_cast<Eigen::Index>(kDescriptorSize)));
    checkFinite(fail, f + ".offset", g.offset);
    if (g.matrix.rows() != kDescriptorSize || g.matrix.cols() != q)
      fail(f + ".matrix", "is " + str(g.matrix.rows()) + " x " + str(g.matrix.cols()) + ", expected " +
                              str(static_cast<Eigen::Index>(kDescriptorSize)) + " x " + str(q) + " (w_basis columns)");
    checkFinite(fail, f + ".matrix", g.matrix);
    for (const double b : g.bar_fraction)
      if (!std::isnan(b) && !(b >= 0.0 && b <= 1.0)) fail(f + ".bar_fraction", "has " + std::to_string(b) + ", not in [0, 1]");
  }
  for (std::size_t i = 0; i < m.grasp_variants.size(); ++i)
    if (!regressed.count(m.grasp_variants[i]))
      fail("canonical_grasps[" + str(i) + "].variant", "'" + m.grasp_variants[i] + "' has no entry in grasp_regressions");
}

// ---- writing -------------------------------------------------------------------------------

json vectorJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json rowsJson(const Eigen::MatrixXd& m) {
  json a = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vectorJson(m.row(r).transpose()));
  return a;
}

json poseJson(const Eigen::Isometry3d& T) {
  return {{"translation", vectorJson(T.translation())}, {"rotation", rowsJson(T.linear())}};
}

// Top-level keys one per line; arrays of arrays or objects one element per line.
std::string render(const std::vector<std::pair<std::string, json>>& fields) {
  std::ostringstream out;
  out << "{\n";
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const auto& [key, value] = fields[k];
    out << "  " << json(key).dump() << ": ";
    const bool nested = value.is_array() && !value.empty() && (value[0].is_array() || value[0].is_object());
    if (!nested) {
      out << value.dump();
    } else {
      out << "[\n";
      for (std::size_t i = 0; i < value.size(); ++i) out << "    " << value[i].dump() << (i + 1 < value.size() ? ",\n" : "\n");
      out << "  ]";
    }
    out << (k + 1 < fields.size() ? ",\n" : "\n");
  }
  out << "}\n";
  return out.str();
}

// ---- reading -------------------------------------------------------------------------------

class Reader {
 public:
  explicit Reader(const FileError& fail) : fail_(fail) {}

  const json& member(const json& object, const std::string& key, const std::string& field) const {
    if (!object.is_object()) fail_(parentOf(field), "is not an object");
    const auto it = object.find(key);
    if (it == object.end()) fail_(field, "is missing");
    return *it;
  }
  std::string string(const json& v, const std::string& field) const {
    if (!v.is_string()) fail_(field, "is not a string");
    return v.get<std::string>();
  }
  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail_(field, "is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail_(field, "is not finite");
    return d;
  }
  const json& array(const json& v, const std::string& field) const {
    if (!v.is_array()) fail_(field, "is not an array");
    return v;
  }
  Eigen::VectorXd vector(const json& v, const std::string& field, Eigen::Index expected = -1) const {
    array(v, field);
    if (expected >= 0 && static_cast<Eigen::Index>(v.size()) != expected)
      fail_(field, "has " + str(v.size()) + " values, expected " + str(expected));
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
      out[static_cast<Eigen::Index>(i)] = number(v[i], field + "[" + str(i) + "]");
    return out;
  }
  // Rows of equal length (`cols` when >= 0, else the first row's).
  Eigen::MatrixXd rows(const json& v, const std::string& field, Eigen::Index cols = -1) const {
    array(v, field);
    if (cols < 0) cols = v.empty() ? 0 : static_cast<Eigen::Index>(array(v[0], field + "[0]").size());
    Eigen::MatrixXd out(static_cast<Eigen::Index>(v.size()), cols);
    for (std::size_t r = 0; r < v.size(); ++r)
      out.row(static_cast<Eigen::Index>(r)) = vector(v[r], field + "[" + str(r) + "]", cols).transpose();
    return out;
  }
  Eigen::Isometry3d pose(const json& v, const std::string& field) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = vector(member(v, "translation", field + ".translation"), field + ".translation", 3);
    const json& r = member(v, "rotation", field + ".rotation");
    if (!r.is_array() || r.size() != 3) fail_(field + ".rotation", "is not 3 rows");
    T.linear() = rows(r, field + ".rotation", 3);
    return T;
  }

 private:
  static std::string parentOf(const std::string& field) {
    const auto dot = field.rfind('.');
    return dot == std::string::npos ? "(document)" : field.substr(0, dot);
  }
  const FileError& fail_;
};

}  // namespace

void saveShapeSpace(const ShapeSpaceModel& m, const std::string& path) {
  const FileError fail(path);
  if (path.empty()) throw std::runtime_error("saveShapeSpace: empty path");
  checkModel(m, fail);
  json latents = rowsJson(m.training_latents);
  json basis = json::array();
  for (Eigen::Index k = 0; k < m.w_basis.cols(); ++k) basis.push_back(vectorJson(m.w_basis.col(k)));
  json grasps = json::array();
  for (std::size_t i = 0; i < m.canonical_grasps.size(); ++i) {
    const AnchoredGrasp& g = m.canonical_grasps[i];
    const Eigen::Isometry3d* poses[4] = {&g.anchors.left_pregrasp, &g.anchors.left_grasp, &g.anchors.right_pregrasp,
                                         &g.anchors.right_grasp};
    json entry = {{"instance", m.training_instances[i]}, {"variant", m.grasp_variants[i]}};
    for (std::size_t k = 0; k < 4; ++k) {
      json pose = poseJson(*poses[k]);
      pose["anchor_in_hand"] = vectorJson(g.anchor_in_hand[k]);
      entry[kPoseNames[k]] = pose;
    }
    grasps.push_back(entry);
  }
  json regressions = json::array();
  for (const GraspRegression& g : m.grasp_regressions)
  {
    json fractions = json::array();
    for (const double b : g.bar_fraction) fractions.push_back(std::isnan(b) ? json(nullptr) : json(b));
    regressions.push_back({{"variant", g.variant}, {"offset", vectorJson(g.offset)}, {"matrix", rowsJson(g.matrix)},
                           {"bar_fraction", fractions}});
  }
  const std::vector<std::pair<std::string, json>> fields = {
      {"format", kFormat},
      {"version", ShapeSpaceModel::kFormatVersion},
      {"category", m.category},
      {"canonical_instance", m.canonical_instance},
      {"training_instances", m.training_instances},
      {"canonical", rowsJson(m.canonical)},
      {"beta", m.beta},
      {"rotation_radius", m.rotation_radius},
      {"normalisation", {{"mean", vectorJson(m.normalisation.mean)}, {"scale", m.normalisation.scale}}},
      {"w_mean", vectorJson(m.w_mean)},
      {"w_basis", basis},
      {"latent_variances", vectorJson(m.latent_variances)},
      {"explained_ratio", vectorJson(m.explained_ratio)},
      {"training_latents", latents},
      {"canonical_grasps", grasps},
      {"grasp_regressions", regressions},
  };
  const std::string text = render(fields);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail.file("cannot open '" + tmp + "' for writing");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      fail.file("cannot write '" + tmp + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    fail.file("cannot rename '" + tmp + "': " + ec.message());
  }
}

ShapeSpaceModel loadShapeSpace(const std::string& path) {
  const FileError fail(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail.file("cannot open (missing or unreadable)");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    fail.file(std::string("corrupt JSON (parse error): ") + e.what());
  }
  const Reader r(fail);
  if (!doc.is_object()) fail("(document)", "is not a JSON object");
  const std::string format = r.string(r.member(doc, "format", "format"), "format");
  if (format != kFormat) fail("format", "is '" + format + "', expected '" + kFormat + "'");
  const json& version = r.member(doc, "version", "version");
  if (!version.is_number_integer()) fail("version", "is not an integer");
  if (version.get<long long>() != ShapeSpaceModel::kFormatVersion)
    fail("version", "is " + version.dump() + ", this program reads version " +
                        std::to_string(ShapeSpaceModel::kFormatVersion));

  ShapeSpaceModel m;
  auto get = [&](const char* key) -> const json& { return r.member(doc, key, key); };
  m.category = r.string(get("category"), "category");
  m.canonical_instance = r.string(get("canonical_instance"), "canonical_instance");
  const json& names = r.array(get("training_instances"), "training_instances");
  for (std::size_t i = 0; i < names.size(); ++i)
    m.training_instances.push_back(r.string(names[i], "training_instances[" + str(i) + "]"));
  m.canonical = r.rows(get("canonical"), "canonical", 3);
  m.beta = r.number(get("beta"), "beta");
  m.rotation_radius = r.number(get("rotation_radius"), "rotation_radius");
  const json& norm = get("normalisation");
  m.normalisation.mean = r.vector(r.member(norm, "mean", "normalisation.mean"), "normalisation.mean", 3);
  m.normalisation.scale = r.number(r.member(norm, "scale", "normalisation.scale"), "normalisation.scale");
  const Eigen::Index M = m.canonical.rows();
  m.w_mean = r.vector(get("w_mean"), "w_mean", 3 * M);
  const json& basis = r.array(get("w_basis"), "w_basis");
  if (basis.empty()) fail("w_basis", "has no columns");
  m.w_basis.resize(3 * M, static_cast<Eigen::Index>(basis.size()));
  for (std::size_t k = 0; k < basis.size(); ++k)
    m.w_basis.col(static_cast<Eigen::Index>(k)) = r.vector(basis[k], "w_basis[" + str(k) + "]", 3 * M);
  const Eigen::Index q = m.w_basis.cols();
  m.latent_variances = r.vector(get("latent_variances"), "latent_variances", q);
  m.explained_ratio = r.vector(get("explained_ratio"), "explained_ratio", q);
  m.training_latents = r.rows(get("training_latents"), "training_latents", q);
  const json& grasps = r.array(get("canonical_grasps"), "canonical_grasps");
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const std::string f = "canonical_grasps[" + str(i) + "]";
    if (i < m.training_instances.size()) {
      const std::string who = r.string(r.member(grasps[i], "instance", f + ".instance"), f + ".instance");
      if (who != m.training_instances[i])
        fail(f + ".instance", "is '" + who + "', expected '" + m.training_instances[i] + "' (training_instances order)");
    }
    m.grasp_variants.push_back(r.string(r.member(grasps[i], "variant", f + ".variant"), f + ".variant"));
    AnchoredGrasp g;
    Eigen::Isometry3d* poses[4] = {&g.anchors.left_pregrasp, &g.anchors.left_grasp, &g.anchors.right_pregrasp,
                                   &g.anchors.right_grasp};
    for (std::size_t k = 0; k < 4; ++k) {
      const std::string field = f + "." + kPoseNames[k];
      const json& pose = r.member(grasps[i], kPoseNames[k], field);
      *poses[k] = r.pose(pose, field);
      g.anchor_in_hand[k] = r.vector(r.member(pose, "anchor_in_hand", field + ".anchor_in_hand"),
                                     field + ".anchor_in_hand", 3);
    }
    m.canonical_grasps.push_back(g);
  }
  const json& regressions = r.array(get("grasp_regressions"), "grasp_regressions");
  for (std::size_t v = 0; v < regressions.size(); ++v) {
    const std::string f = "grasp_regressions[" + str(v) + "]";
    GraspRegression g;
    g.variant = r.string(r.member(regressions[v], "variant", f + ".variant"), f + ".variant");
    g.offset = r.vector(r.member(regressions[v], "offset", f + ".offset"), f + ".offset", kDescriptorSize);
    g.matrix = r.rows(r.member(regressions[v], "matrix", f + ".matrix"), f + ".matrix", q);
    const json& fractions = r.array(r.member(regressions[v], "bar_fraction", f + ".bar_fraction"), f + ".bar_fraction");
    if (fractions.size() != 2) fail(f + ".bar_fraction", "has " + str(fractions.size()) + " values, expected 2 (left, right)");
    for (std::size_t hand = 0; hand < 2; ++hand) {
      if (fractions[hand].is_null()) continue;
      if (!fractions[hand].is_number()) fail(f + ".bar_fraction", "value " + str(hand) + " is neither a number nor null");
      g.bar_fraction[hand] = fractions[hand].get<double>();
    }
    m.grasp_regressions.push_back(std::move(g));
  }
  checkModel(m, fail);  // the cross-field consistency (counts, orthonormality, rotations)
  return m;
}

}  // namespace dualpick::shape
