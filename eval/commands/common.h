// Helpers shared by the subcommands: options loading and result files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/core/shape/shape_space.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {

// Defaults, or the YAML file at `path` when it is not empty.
sim::SimOptions simOptionsFrom(const std::string& path);
// Writes JSON atomically (temp file + rename); throws naming the path on failure.
void writeJson(const std::string& path, const nlohmann::json& value);
// Creates the directory (and parents); throws naming it on failure.
void makeDirectories(const std::string& dir);
// The p-quantile (0..1) of v, linear between order statistics; NaN when v is empty.
double percentile(std::vector<double> v, double p);

// Points as the rows of an N x 3 matrix.
Eigen::MatrixXd toMatrix(const std::vector<Eigen::Vector3d>& points);
// The shape-space training record of an instance: its name, `cloud` (object frame), its
// HandGrasp control poses and their anchors (objects::graspAnchor).
shape::TrainingInstance trainingInstance(const objects::ObjectInstance& instance, Eigen::MatrixXd cloud);

}  // namespace dualpick::eval
