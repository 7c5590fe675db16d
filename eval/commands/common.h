// Helpers shared by the subcommands: options loading and result files.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dualpick/core/objects/convex_decomposition.h"
#include "dualpick/core/objects/mesh_import.h"
#include "dualpick/core/objects/object_instance.h"
#include "dualpick/core/shape/shape_space.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {

// The categories' names joined by '|' (CLI help), from the registry.
std::string categoryNames();
// `given`, or the category's shape space (models/shape_spaces/CATEGORY.json, or its folder's for a
// category trained from files) when empty; throws naming the category when it is unknown.
std::string shapeSpaceFile(const std::string& category, const std::string& given = "");

// Defaults, or the YAML file at `path` when it is not empty.
sim::SimOptions simOptionsFrom(const std::string& path);
// Writes JSON atomically (temp file + rename); throws naming the path on failure.
void writeJson(const std::string& path, const nlohmann::json& value);
// A result file: writeJson of `value` with its "provenance" (command, commit, date) added.
void writeResult(const std::string& path, const nlohmann::json& value);
// Creates the directory (and parents); throws naming it on failure.
void makeDirectories(const std::string& dir);
// Runs work(item) for every item on `jobs` threads (jobs = 1: in this thread, in order). The
// first exception a worker throws stops the others from taking new items and is rethrown here.
void runParallel(const std::vector<int>& items, int jobs, const std::function<void(int)>& work);
// The p-quantile (0..1) of v, linear between order statistics; NaN when v is empty.
double percentile(std::vector<double> v, double p);

// The file name's extension in lower case, with its dot ("" when none).
std::string lowerCaseExtension(const std::string& path);
// A PCD file's points, or a PLY's vertices (a point cloud's or a mesh's); non-finite points
// dropped. Throws std::runtime_error naming the file when it is missing or malformed.
std::vector<Eigen::Vector3d> readCloud(const std::string& path);
// Points as the rows of an N x 3 matrix.
Eigen::MatrixXd toMatrix(const std::vector<Eigen::Vector3d>& points);
// The rows of P (N x 3 points) mapped by T.
Eigen::MatrixXd transformed(const Eigen::Isometry3d& T, const Eigen::MatrixXd& P);
// The shape-space training record of an instance: its name, `cloud` (object frame), its
// HandGrasp control poses and their anchors (objects::graspAnchor).
shape::TrainingInstance trainingInstance(const objects::ObjectInstance& instance, Eigen::MatrixXd cloud);

// A real mesh as an object instance of `category`: imported (axes, scale, origin on its
// bottom), decomposed into convex parts, its mass properties from the parts (real meshes are
// often open or self-intersecting) at `density` kg/m^3 or scaled to `mass` kg (exactly one > 0;
// else std::invalid_argument). It carries no grasps and no functional regions.
objects::ObjectInstance importedInstance(const std::string& file, const std::string& name, const std::string& category,
                                         const objects::MeshImportOptions& import,
                                         const objects::ConvexDecompositionOptions& decomposition, double density,
                                         double mass);

// The real meshes of ../shared/assets/objects with the import settings of
// models/objects/README.md (the benches' real-mesh rows); `file` is relative to ASSETS/objects.
struct RealMesh {
  const char* file;
  const char* category;
  double scale;
  const char* up;
  const char* forward;
};
const std::vector<RealMesh>& realMeshes();
// The mesh imported from `file` (the path of m.file) with m's settings, as importedInstance at
// kRealMeshDensity, named after the file's stem.
objects::ObjectInstance importRealMesh(const RealMesh& m, const std::string& file);
// The density only matters to a scene's physics.
constexpr double kRealMeshDensity = 1000.0;  // kg/m^3

}  // namespace dualpick::eval
