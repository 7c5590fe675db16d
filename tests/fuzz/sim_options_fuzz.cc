// Simulation options YAML (scenarios' sim_options, dualpick demo --sim-options).
#include "dualpick/sim/sim_options.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".yaml");
  dualpick::fuzz::expectNamedError(path, [&] { (void)dualpick::sim::loadSimOptions(path); });
  return 0;
}
