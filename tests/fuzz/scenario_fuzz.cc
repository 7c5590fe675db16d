// Scenario YAML (dualpick run's input): loadScenario, then the placement of a few trials.
#include "commands/scenario.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".yaml");
  dualpick::fuzz::expectNamedError(path, [&] {
    const auto scenario = dualpick::eval::loadScenario(path);
    for (int cell = 0; cell < static_cast<int>(scenario.yaws.size()); ++cell)
      for (unsigned seed = 0; seed < 3; ++seed) (void)dualpick::eval::placementOf(scenario, cell, seed);
  });
  return 0;
}
