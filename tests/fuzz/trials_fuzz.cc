// trials.jsonl, as merge, regress, report and --resume read it.
#include "fuzz_input.h"
#include "run/trial_record.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = dualpick::fuzz::writeInput(data, size, ".jsonl");
  dualpick::fuzz::expectNamedError(path, [&] { (void)dualpick::eval::readTrials(path); });
  return 0;
}
