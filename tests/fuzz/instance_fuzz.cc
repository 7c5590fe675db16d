// Object instance files (NAME.json beside NAME.obj): readInstance. The surface file it names is
// resolved beside the JSON, so mostly the JSON's own fields are exercised.
#include "dualpick/core/objects/object_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".json");
  dualpick::fuzz::expectNamedError(path, [&] { (void)dualpick::objects::readInstance(path); });
  return 0;
}
