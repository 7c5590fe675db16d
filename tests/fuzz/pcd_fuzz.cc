// Point clouds (PCD, ASCII or binary): readPcd, the training clouds' and the users' format.
#include "dualpick/core/objects/training_clouds.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".pcd");
  dualpick::fuzz::expectNamedError(path, [&] { (void)dualpick::objects::readPcd(path); });
  return 0;
}
