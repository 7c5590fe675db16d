#include "commands/shape_space_from_files.h"

#include <fnmatch.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "commands/common.h"
#include "run/files.h"

namespace dualpick::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::vector<std::string> sortedFiles(const fs::path& dir, const std::string& option,
                                     const std::function<bool(const fs::path&)>& take) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(option + ": '" + dir.string() + "' is not a folder");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && take(e.path())) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());  // directory order is the file system's
  return files;
}

std::vector<std::string> inputFiles(const FileTrainingOptions& o) {
  if (o.meshes.empty() == o.clouds.empty()) throw std::runtime_error("train shape-space: give exactly one of --meshes and --clouds");
  if (!o.meshes.empty())
    return sortedFiles(o.meshes, "--meshes '" + o.meshes + "'", [](const fs::path& p) {
      const std::string e = lowerCaseExtension(p.string());
      return e == ".obj" || e == ".stl" || e == ".ply" || e == ".dae";
    });
  const fs::path pattern(o.clouds);
  const std::string name = pattern.filename().string();
  const fs::path dir = pattern.has_parent_path() ? pattern.parent_path() : fs::path(".");
  if (dir.string().find_first_of("*?[") != std::string::npos)
    throw std::runtime_error("--clouds '" + o.clouds + "': only the file name may hold a pattern");
  return sortedFiles(dir, "--clouds '" + o.clouds + "'", [&](const fs::path& p) {
    const std::string e = lowerCaseExtension(p.string());
    return (e == ".pcd" || e == ".ply") && fnmatch(name.c_str(), p.filename().string().c_str(), 0) == 0;
  });
}

// A given cloud into the canonical frame as importMesh puts a mesh: rotated, scaled, the origin
// at the bottom below the points' centroid.
std::vector<Eigen::Vector3d> cloudInstance(const std::string& file, const FileTrainingOptions& o) {
  const Eigen::Matrix3d R = o.import.rotation ? *o.import.rotation : objects::canonicalRotation(o.import.up_axis, o.import.forward_axis);
  std::vector<Eigen::Vector3d> points = readCloud(file);
  if (points.empty()) throw std::runtime_error("cloud '" + file + "': no finite points");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double bottom = std::numeric_limits<double>::infinity();
  for (Eigen::Vector3d& p : points) {
    p = o.import.scale * (R * p);
    centroid += p;
    bottom = std::min(bottom, p.z());
  }
  centroid /= static_cast<double>(points.size());
  if (!o.keep_origin) {
    const Eigen::Vector3d origin(centroid.x(), centroid.y(), bottom);
    for (Eigen::Vector3d& p : points) p -= origin;
  }
  return objects::voxelDownsample(points, o.cloud_voxel);
}

}  // namespace

std::string trainingRecordPath(const std::string& model_path) {
  const fs::path model(model_path);
  if (model.parent_path().filename() != "shape_spaces")
    throw std::runtime_error("--out '" + model_path + "': a category from files is written as FOLDER/shape_spaces/NAME.json");
  return (model.parent_path().parent_path() / "training" / model.filename()).string();
}

void writeTrainingRecord(const std::string& path, const FileTrainingOptions& o, const std::vector<std::string>& inputs) {
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& f : inputs) files.push_back(fs::absolute(f).lexically_normal().string());
  nlohmann::json import = {{"scale", o.import.scale}, {"up", o.import.up_axis}, {"forward", o.import.forward_axis}};
  const nlohmann::json record = {{"format", "dualpick-category-training"},
                                 {"version", FileTrainingRecord::kFormatVersion},
                                 {"category", o.category},
                                 {"inputs", o.meshes.empty() ? "clouds" : "meshes"},
                                 {"files", files},
                                 {"grasps", fs::absolute(o.grasps).lexically_normal().string()},
                                 {"import", import},
                                 {"keep_origin", o.keep_origin},
                                 {"shape", {{"canonical_points", o.shape.canonical_points},
                                            {"variance_fraction", o.shape.variance_fraction},
                                            {"regression_ridge", o.shape.regression_ridge}}}};
  makeDirectories(fs::path(path).parent_path().string());
  writeFileAtomically(path, record.dump(1) + "\n");
}

FileTrainingRecord readTrainingRecord(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("training record '" + path + "': cannot be read (train the category with --meshes again)");
  FileTrainingRecord r;
  std::string field = "format";
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at(field).get<std::string>() != "dualpick-category-training") throw std::runtime_error("not a training record");
    field = "version";
    if (j.at(field).get<int>() != FileTrainingRecord::kFormatVersion) throw std::runtime_error("unknown version");
    field = "category";
    r.category = j.at(field).get<std::string>();
    field = "inputs";
    const std::string inputs = j.at(field).get<std::string>();
    if (inputs != "meshes" && inputs != "clouds") throw std::runtime_error("must be 'meshes' or 'clouds'");
    r.from_meshes = inputs == "meshes";
    field = "files";
    r.files = j.at(field).get<std::vector<std::string>>();
    field = "grasps";
    r.grasps = j.at(field).get<std::string>();
    field = "import";
    r.import.scale = j.at(field).at("scale").get<double>();
    r.import.up_axis = j.at(field).at("up").get<std::string>();
    r.import.forward_axis = j.at(field).at("forward").get<std::string>();
    field = "keep_origin";
    r.keep_origin = j.at(field).get<bool>();
    field = "shape";
    r.shape.canonical_points = j.at(field).at("canonical_points").get<int>();
    r.shape.variance_fraction = j.at(field).at("variance_fraction").get<double>();
    r.shape.regression_ridge = j.at(field).at("regression_ridge").get<double>();
  } catch (const std::exception& e) {
    throw std::runtime_error("training record '" + path + "': '" + field + "': " + e.what());
  }
  r.import.centre_on_bottom = !r.keep_origin;
  return r;
}

std::vector<objects::ObjectInstance> trainingMeshInstances(const FileTrainingRecord& r, const std::string& record_path,
                                                           const shape::ShapeSpaceModel& model,
                                                           const shape::CanonicalGrasps& grasps, double mass) {
  const std::string source = "training record '" + record_path + "'";
  if (!r.from_meshes)
    throw std::runtime_error(source + ": category '" + r.category + "' was trained from clouds; the floating hand needs meshes");
  if (r.files.size() != model.training_instances.size())
    throw std::runtime_error(source + ": " + std::to_string(r.files.size()) + " files, the model has " +
                             std::to_string(model.training_instances.size()) + " training instances (retrain it)");
  std::vector<objects::ObjectInstance> out;
  for (std::size_t i = 0; i < r.files.size(); ++i) {
    const std::string name = fs::path(r.files[i]).stem().string();
    if (name != model.training_instances[i])
      throw std::runtime_error(source + ": file " + std::to_string(i) + " is '" + name + "', the model's instance '" +
                               model.training_instances[i] + "' (retrain it)");
    objects::ObjectInstance o = importedInstance(r.files[i], name, r.category, r.import, {}, 0.0, mass);
    const shape::CanonicalVariant& v = grasps.variant(model.grasp_variants[i]);
    const shape::AnchoredGrasp moved = onTrainingInstance(model, i, v.anchored());
    o.left.region = v.left.region;
    o.right.region = v.right.region;
    for (const bool right : {false, true}) {
      const std::string& region = right ? v.right.region : v.left.region;
      const bool taken = std::any_of(o.functional.begin(), o.functional.end(), [&](const auto& f) { return f.name == region; });
      if (!taken)
        o.functional.push_back({region, (right ? moved.anchors.right_grasp : moved.anchors.left_grasp).translation(),
                                kFileRegionRadius, {}});
    }
    spdlog::info("{}: imported, {:.3f} kg, {} convex parts", name, o.mass, o.collision.size());
    out.push_back(std::move(o));
  }
  return out;
}

FileTraining trainShapeSpaceFromFiles(const FileTrainingOptions& o) {
  const Clock::time_point start = Clock::now();
  const bool valid_name = !o.category.empty() && std::all_of(o.category.begin(), o.category.end(), [](unsigned char c) {
    return std::islower(c) || std::isdigit(c) || c == '_';
  });
  if (!valid_name)
    throw std::runtime_error("--category '" + o.category + "': a category trained from files is named with lower-case letters, digits and '_'");
  for (const auto& c : objects::categories())
    if (c.name == o.category && c.generated())
      throw std::runtime_error("--category '" + o.category + "' is a generated family: train it from its generator (no --meshes/--clouds)");
  if (o.grasps.empty()) throw std::runtime_error("train shape-space: --meshes/--clouds need --grasps (the canonical motion file)");
  if (!(o.cloud_voxel > 0.0)) throw std::runtime_error("--voxel " + std::to_string(o.cloud_voxel) + ": must be positive");

  FileTraining t;
  const shape::CanonicalGrasps grasps = shape::loadCanonicalGrasps(o.grasps);  // throws naming the file and the field
  const std::string grasp_source = "grasp file '" + o.grasps + "'";
  if (grasps.category != o.category)
    throw std::runtime_error(grasp_source + ": 'category' is '" + grasps.category + "', training '" + o.category + "'");
  if (grasps.variants.size() != 1)
    throw std::runtime_error(grasp_source + ": 'variants' has " + std::to_string(grasps.variants.size()) +
                             "; a category trained from files takes one grasp variant");

  t.files = inputFiles(o);
  if (!o.canonical.empty()) {
    if (!fs::is_regular_file(o.canonical)) throw std::runtime_error("--canonical '" + o.canonical + "': no such file");
    const std::string stem = fs::path(o.canonical).stem().string();
    if (stem != grasps.canonical_instance)
      throw std::runtime_error("--canonical '" + o.canonical + "' is '" + stem + "'; the " + grasp_source +
                               " was designed on '" + grasps.canonical_instance + "'");
    const bool listed = std::any_of(t.files.begin(), t.files.end(), [&](const std::string& f) {
      return fs::equivalent(f, o.canonical);
    });
    if (!listed) t.files.push_back(o.canonical);
  }
  const std::string inputs = o.meshes.empty() ? "--clouds '" + o.clouds + "'" : "--meshes '" + o.meshes + "'";
  if (t.files.size() < 3)
    throw std::runtime_error(inputs + ": " + std::to_string(t.files.size()) + " files; a shape space needs at least 3");
  std::map<std::string, std::string> by_name;
  for (const std::string& f : t.files) {
    const auto [it, fresh] = by_name.emplace(fs::path(f).stem().string(), f);
    if (!fresh) throw std::runtime_error(inputs + ": '" + it->second + "' and '" + f + "' are both instance '" + it->first + "'");
  }
  if (!by_name.count(grasps.canonical_instance))
    throw std::runtime_error(grasp_source + ": canonical_instance '" + grasps.canonical_instance + "' is none of the " +
                             std::to_string(t.files.size()) + " inputs of " + inputs + " (add --canonical FILE)");

  const shape::CanonicalVariant& v = grasps.variants.front();
  const shape::AnchoredGrasp canonical_grasp = v.anchored();
  objects::MeshImportOptions import = o.import;
  import.centre_on_bottom = !o.keep_origin;
  std::vector<shape::TrainingInstance> data;
  for (const std::string& f : t.files) {
    const Clock::time_point t0 = Clock::now();
    shape::TrainingInstance d;
    d.name = fs::path(f).stem().string();
    std::vector<Eigen::Vector3d> points;
    try {
      points = o.meshes.empty() ? cloudInstance(f, o) : objects::fullCloud(objects::importMesh(f, import), o.full);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("'" + f + "': " + e.what());
    }
    if (d.name == grasps.canonical_instance) shape::checkAnchors(grasps, points, d.name, grasp_source);
    d.cloud = toMatrix(points);
    d.grasp = shape::handPoses(canonical_grasp);  // replaced by the transferred motion below
    d.left_anchor = v.left.anchor;
    d.right_anchor = v.right.anchor;
    d.grasp_variant = v.name;
    spdlog::info("{}: {} {} points ({:.2f} s)", d.name, o.meshes.empty() ? "cloud" : "full cloud", d.cloud.rows(),
                 std::chrono::duration<double>(Clock::now() - t0).count());
    data.push_back(std::move(d));
  }
  t.trained.data_seconds = std::chrono::duration<double>(Clock::now() - start).count();

  shape::ShapeSpaceOptions options = o.shape;
  options.canonical = grasps.canonical_instance;
  options.progress = cpdProgressLog(data.size());
  // The fields first; then each instance's control poses are the canonical motion moved by its
  // field, and the regression is trained on those.
  const shape::TrainResult fields = shape::trainShapeSpace(o.category, data, options);
  if (!fields.ok()) throw std::runtime_error("train shape-space: " + fields.reason);
  for (std::size_t i = 0; i < data.size(); ++i) {
    const shape::AnchoredGrasp moved = onTrainingInstance(fields.model, i, canonical_grasp);
    data[i].grasp = shape::handPoses(moved);
    data[i].left_anchor = moved.anchors.left_grasp.translation();
    data[i].right_anchor = moved.anchors.right_grasp.translation();
  }
  t.trained.result = shape::trainShapeSpace(o.category, data, options);
  if (!t.trained.result.ok()) throw std::runtime_error("train shape-space: " + t.trained.result.reason);
  t.trained.data = std::move(data);
  return t;
}

}  // namespace dualpick::eval
