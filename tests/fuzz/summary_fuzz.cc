// summary.json, as regress reads it: loaded, compared with itself, the table formatted.
#include "fuzz_input.h"
#include "run/regression.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".json");
  dualpick::fuzz::expectNamedError(path, [&] {
    const auto summary = dualpick::eval::loadSummary(path);
    const auto result = dualpick::eval::compareSummaries(summary, path, summary, path, 0.95);
    (void)dualpick::eval::formatRegression(result);
  });
  return 0;
}
