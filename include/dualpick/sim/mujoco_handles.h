// RAII owners of MuJoCo's model and data. A Model may be shared read-only between threads;
// each thread steps its own Data.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace dualpick::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles MJCF text; `source_name` names it in errors. Throws std::runtime_error with
// MuJoCo's message when the text does not compile.
ModelPtr loadModelFromXmlString(const std::string& xml, const std::string& source_name);
// Throws std::runtime_error naming the file when it is missing or does not compile.
ModelPtr loadModelFromFile(const std::string& path);
DataPtr makeData(const mjModel* model);

// Index of a named element or a thrown std::out_of_range naming it and its kind.
int requireId(const mjModel* model, mjtObj type, const std::string& name);

}  // namespace dualpick::sim
