// Mesh import (objects import, scenarios' meshes) of .ply files: assimp, then the checks
// and the welding of our own importer.
#include "dualpick/core/objects/mesh_import.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".ply");
  dualpick::fuzz::expectNamedError(path, [&] { (void)dualpick::objects::importMesh(path); });
  return 0;
}
