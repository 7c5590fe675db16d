// --shard I/N: the value must be refused naming it, or give 0 <= I < N.
#include <cstdlib>

#include "fuzz_input.h"
#include "run/shard.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // A command-line argument holds no NUL.
  std::string value(reinterpret_cast<const char*>(data), size);
  value = value.substr(0, value.find('\0'));
  dualpick::fuzz::expectNamedError(value, [&] {
    const auto shard = dualpick::eval::parseShard(value);
    if (!(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count)) std::abort();
  });
  return 0;
}
