// Shape-space model files (models/shape_spaces/*.json). A file that loads must be usable: its
// mean shape, grasp variant and transferred grasp are evaluated.
#include <Eigen/Core>

#include "dualpick/core/shape/shape_space.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".json");
  dualpick::fuzz::expectNamedError(path, [&] {
    const auto model = dualpick::shape::loadShapeSpace(path);
    const Eigen::VectorXd mean = Eigen::VectorXd::Zero(model.latentDimension());
    (void)model.shape(mean);
    (void)model.transferGrasp(mean);
  });
  return 0;
}
