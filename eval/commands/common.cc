#include "commands/common.h"

#include "run/files.h"
#include "run/provenance.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/training_clouds.h"

namespace dualpick::eval {

sim::SimOptions simOptionsFrom(const std::string& path) {
  return path.empty() ? sim::SimOptions{} : sim::loadSimOptions(path);
}

void writeJson(const std::string& path, const nlohmann::json& value) { writeFileAtomically(path, value.dump(2) + "\n"); }

void writeResult(const std::string& path, const nlohmann::json& value) { writeJson(path, stamped(value)); }

void makeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory '" + dir + "': " + ec.message());
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = static_cast<size_t>(std::ceil(idx));
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Eigen::MatrixXd toMatrix(const std::vector<Eigen::Vector3d>& points) {
  Eigen::MatrixXd M(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) M.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return M;
}

Eigen::MatrixXd transformed(const Eigen::Isometry3d& T, const Eigen::MatrixXd& P) {
  return (P * T.linear().transpose()).rowwise() + T.translation().transpose();
}

shape::TrainingInstance trainingInstance(const objects::ObjectInstance& o, Eigen::MatrixXd cloud) {
  shape::TrainingInstance t;
  t.name = o.name;
  t.cloud = std::move(cloud);
  t.grasp = {o.left.T_object_pregrasp, o.left.T_object_grasp, o.right.T_object_pregrasp, o.right.T_object_grasp};
  t.left_anchor = objects::graspAnchor(o.left);
  t.right_anchor = objects::graspAnchor(o.right);
  t.grasp_variant = o.left.region + "+" + o.right.region;
  return t;
}

std::string lowerCaseExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::vector<Eigen::Vector3d> readCloud(const std::string& path) {
  if (lowerCaseExtension(path) != ".ply") return objects::readPcd(path);
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& v : objects::readPly(path).vertices)
    if (v.allFinite()) points.push_back(v);
  return points;
}

std::string categoryNames() {
  std::string names;
  for (const auto& c : objects::categories()) names += (names.empty() ? "" : "|") + c.name;
  return names;
}

std::string shapeSpaceFile(const std::string& category, const std::string& given) {
  return given.empty() ? objects::category(category).shapeSpaceFile() : given;
}

objects::ObjectInstance importedInstance(const std::string& file, const std::string& name, const std::string& category,
                                         const objects::MeshImportOptions& import,
                                         const objects::ConvexDecompositionOptions& decomposition, double density,
                                         double mass) {
  if ((density > 0.0) == (mass > 0.0))
    throw std::invalid_argument("mesh '" + file + "': give exactly one of a density and a mass");
  objects::ObjectInstance o;
  o.name = name;
  o.category = category;
  o.surface = objects::importMesh(file, import);
  o.collision = objects::decomposeConvex(o.surface, decomposition);
  const objects::MassProperties m = objects::massFromParts(o.collision);
  o.density = density > 0.0 ? density : mass / m.volume;
  o.mass = o.density * m.volume;
  o.com = m.centroid;
  o.inertia = o.density * m.inertia_unit;
  o.left.region = o.right.region = "";  // unknown: transferred by the shape space
  return o;
}

const std::vector<RealMesh>& realMeshes() {
  static const std::vector<RealMesh> meshes = {
      {"drill/costar_drill.stl", "drill", 1.0, "z", "x"},
      {"drill/gazebo_cordless_drill.stl", "drill", 1.0, "z", "y"},
      {"drill/ycb_035_power_drill.obj", "drill", 1.0, "-y", "-x"},
      {"watering_can/mandraker_watering_can.obj", "watering_can", 0.02, "y", "x"},
      {"watering_can/oyonale_watering_can.obj", "watering_can", 0.0075, "y", "z"},
  };
  return meshes;
}

objects::ObjectInstance importRealMesh(const RealMesh& m, const std::string& file) {
  objects::MeshImportOptions io;
  io.scale = m.scale;
  io.up_axis = m.up;
  io.forward_axis = m.forward;
  return importedInstance(file, std::filesystem::path(file).stem().string(), m.category, io, {}, kRealMeshDensity, 0.0);
}

void runParallel(const std::vector<int>& items, int jobs, const std::function<void(int)>& work) {
  if (jobs <= 1) {
    for (const int item : items) work(item);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::vector<std::thread> workers;
  for (int j = 0; j < jobs; ++j)
    workers.emplace_back([&] {
      for (std::size_t k = next++; k < items.size() && !failed; k = next++) {
        try {
          work(items[k]);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          failed = true;
        }
      }
    });
  for (auto& w : workers) w.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace dualpick::eval
