#include "run/shard.h"

#include <cctype>
#include <stdexcept>

namespace dualpick::eval {

namespace {

// A non-negative decimal integer without sign, spaces or overflow, or -1.
long parseIndex(const std::string& s) {
  if (s.empty() || s.size() > 9) return -1;
  for (const char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
  return std::stol(s);
}

}  // namespace

Shard parseShard(const std::string& value) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--shard '" + value + "': " + why + " (expected I/N with 0 <= I < N, e.g. 0/8)");
  };
  const auto slash = value.find('/');
  if (slash == std::string::npos) throw bad("no '/'");
  const long i = parseIndex(value.substr(0, slash)), n = parseIndex(value.substr(slash + 1));
  if (i < 0 || n < 0) throw bad("not two non-negative integers");
  if (n < 1) throw bad("N must be at least 1");
  if (i >= n) throw bad("I must be below N (shards are 0-based)");
  return {static_cast<int>(i), static_cast<int>(n)};
}

bool inShard(int trial, int shard_index, int shard_count) {
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count || trial < 0)
    throw std::invalid_argument("inShard: trial " + std::to_string(trial) + " shard " + std::to_string(shard_index) +
                                "/" + std::to_string(shard_count) + " out of range");
  return trial % shard_count == shard_index;
}

}  // namespace dualpick::eval
