#include "dualpick/sim/mujoco_handles.h"

#include "dualpick/sim/mujoco_errors.h"

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace dualpick::sim {
namespace {

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

const char* objectKind(mjtObj type) {
  switch (type) {
    case mjOBJ_BODY: return "body";
    case mjOBJ_JOINT: return "joint";
    case mjOBJ_GEOM: return "geom";
    case mjOBJ_SITE: return "site";
    case mjOBJ_CAMERA: return "camera";
    case mjOBJ_ACTUATOR: return "actuator";
    case mjOBJ_SENSOR: return "sensor";
    case mjOBJ_EQUALITY: return "equality";
    default: return "element";
  }
}

}  // namespace

ModelPtr loadModelFromXmlString(const std::string& xml, const std::string& source_name) {
  installMujocoErrorHandlers();
  // mjVFS holds 2000 fixed-size names: keep it off the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string file = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MJCF '" + source_name + "': cannot allocate the in-memory file");
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML(file.c_str(), vfs.get(), error, sizeof(error));
  if (!model) throw std::runtime_error("MJCF '" + source_name + "': " + error);
  return ModelPtr(model);
}

ModelPtr loadModelFromFile(const std::string& path) {
  installMujocoErrorHandlers();
  if (!std::ifstream(path)) throw std::runtime_error("MJCF '" + path + "': cannot open file");
  char error[1024] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!model) throw std::runtime_error("MJCF '" + path + "': " + error);
  return ModelPtr(model);
}

DataPtr makeData(const mjModel* model) {
  installMujocoErrorHandlers();
  mjData* data = mj_makeData(model);
  if (!data) throw std::runtime_error("MuJoCo: mj_makeData failed (out of memory?)");
  return DataPtr(data);
}

int requireId(const mjModel* model, mjtObj type, const std::string& name) {
  const int id = mj_name2id(model, type, name.c_str());
  if (id < 0) throw std::out_of_range(std::string("MuJoCo model has no ") + objectKind(type) + " '" + name + "'");
  return id;
}

}  // namespace dualpick::sim
