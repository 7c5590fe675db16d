// Training a category's shape space from a user's files (`train shape-space --meshes DIR |
// --clouds PATTERN --grasps FILE`): the instances are meshes (ray cast into full clouds, as the
// families' are) or full point clouds, all in one unit and one frame; the control poses are the
// canonical motion file's, moved into each instance by its CPD field (warpGrasp, as the transfer
// does). The result is a category found from its model file (objects::categoriesFromFiles).
#pragma once

#include <string>
#include <vector>

#include "commands/shape_space_training.h"
#include "dualpick/core/objects/mesh_import.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/shape/grasp_file.h"

namespace dualpick::eval {

struct FileTrainingOptions {
  std::string category;  // the new category's name: lower-case letters, digits and '_'
  std::string meshes;    // a folder: its OBJ, STL, PLY and DAE files are the instances
  std::string clouds;    // or a pattern DIR/NAME: the PCD or PLY files whose names match ('*', '?', '[...]')
  // The canonical instance's file; empty: the input named as the grasp file's canonical_instance.
  std::string canonical;
  std::string grasps;                 // the canonical motion file (shape/grasp_file.h), one variant
  objects::MeshImportOptions import;  // the files' unit and axes (every file alike)
  // Keep the files' origin (which must lie on the resting plane) rather than centring each
  // instance on its bottom: for a grasp file designed in the files' own coordinates.
  bool keep_origin = false;
  objects::FullCloudOptions full;     // the meshes' full clouds
  // m: a given cloud is down-sampled to this leaf (the meshes' full clouds have full.voxel).
  double cloud_voxel = 0.005;
  shape::ShapeSpaceOptions shape;
};

struct FileTraining {
  std::vector<std::string> files;  // the instances' files, in training order (names: their stems)
  TrainedShapeSpace trained;       // the model on the transferred control poses
};

// What a category from files was trained from, written beside its model as
// F/training/NAME.json (F/shape_spaces/NAME.json the model): `train grasps` imports the same
// files the same way.
struct FileTrainingRecord {
  static constexpr int kFormatVersion = 1;
  std::string category;
  bool from_meshes = true;         // else clouds
  std::vector<std::string> files;  // absolute, training order
  std::string grasps;              // absolute
  objects::MeshImportOptions import;
  bool keep_origin = false;
  shape::ShapeSpaceOptions shape;  // canonical_points, variance_fraction, regression_ridge as trained
};
// F/training/NAME.json for the model path F/shape_spaces/NAME.json; throws std::runtime_error
// naming `--out` when the model is not in a folder named shape_spaces.
std::string trainingRecordPath(const std::string& model_path);
void writeTrainingRecord(const std::string& path, const FileTrainingOptions& options, const std::vector<std::string>& files);
// Throws std::runtime_error naming the file and the field when it is missing or malformed.
FileTrainingRecord readTrainingRecord(const std::string& path);

// A category from files' training meshes as object instances for the floating hand: imported as
// training imported them, decomposed into convex parts at `mass` kg, and given for each hand a
// functional region (a ball of kFileRegionRadius named by the grasp file) at the anchor the
// model's field moves the canonical motion's to. Throws std::runtime_error naming the record
// when it is of clouds or its files are not the model's training instances.
constexpr double kFileRegionRadius = 0.03;  // m: a 1-3 cm handle's width and the fingers' span along it
std::vector<objects::ObjectInstance> trainingMeshInstances(const FileTrainingRecord& record, const std::string& record_path,
                                                           const shape::ShapeSpaceModel& model,
                                                           const shape::CanonicalGrasps& grasps, double mass);

// Throws std::runtime_error naming the option, file or field: no such folder, fewer than 3
// inputs, two inputs with one stem, a grasp file of another category, with other than one
// variant or whose canonical instance is not among the inputs, an anchor off the canonical
// instance, a failed training (its reason).
FileTraining trainShapeSpaceFromFiles(const FileTrainingOptions& options);

}  // namespace dualpick::eval
