// A mesh file's axes and units found from the category's shape space (objects import
// --auto-frame, a scenario's `meshes: [{auto_frame: true}]`).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "dualpick/core/objects/mesh_import.h"
#include "dualpick/core/shape/frame_search.h"

namespace dualpick::eval {

struct MeshFrame {
  shape::FrameSearchResult search;
  objects::MeshImportOptions import;  // the found rotation and scale; meaningful when search.ok()
};

// Samples the file's surface in its own units and frame and runs shape::findFrame against the
// model. Throws std::runtime_error naming the file when the mesh cannot be read.
MeshFrame findMeshFrame(const std::string& file, const shape::ShapeSpaceModel& model,
                        const std::array<double, 2>& scale_range, unsigned seed = 1);

// A wrong guess of a file's axes fails nowhere near the import (in the pick): checks the given
// axes against the search at the given scale. Throws std::runtime_error naming the file, the
// given and the found frame when the search is sure of another frame; returns the search (the
// caller logs it) otherwise, also when it is not sure.
shape::FrameSearchResult checkGivenFrame(const std::string& file, const shape::ShapeSpaceModel& model,
                                         const objects::MeshImportOptions& given, unsigned seed = 1);

// The choice, its confidence and the runners-up, for the log and the import summary.
nlohmann::json toJson(const shape::FrameSearchResult& r, int alternatives = 12);
// One line: up, forward, scale, fit, confidence.
std::string describe(const shape::FrameSearchResult& r);

}  // namespace dualpick::eval
