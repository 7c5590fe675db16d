// Canonical grasp files (models/grasps/*.yaml): loadCanonicalGrasps, and the YAML it writes
// read back.
#include "dualpick/core/shape/grasp_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".yaml");
  dualpick::fuzz::expectNamedError(path, [&] {
    const auto grasps = dualpick::shape::loadCanonicalGrasps(path);
    const std::string text = dualpick::shape::canonicalGraspsYaml(grasps);
    const std::string again = dualpick::fuzz::writeInput(reinterpret_cast<const uint8_t*>(text.data()), text.size(), ".yaml");
    (void)dualpick::shape::loadCanonicalGrasps(again);
  });
  return 0;
}
