// Splitting a batch of trials across machines: `--shard I/N`, 0-based (0 <= I < N), so that
// Slurm's `--array=0-7` ids and GNU parallel's `::: 0 1 2 3` pass straight through. Pure functions.
#pragma once

#include <string>

namespace dualpick::eval {

struct Shard {
  int index = 0;  // I, 0-based
  int count = 1;  // N >= 1
};

// Parses "I/N"; throws std::invalid_argument naming the value when it is not two integers with
// 0 <= I < N.
Shard parseShard(const std::string& value);

// Round robin: trial k belongs to shard k mod N, so shards stay balanced however many trials
// there are and every trial is in exactly one shard.
bool inShard(int trial, int shard_index, int shard_count);
inline bool inShard(int trial, const Shard& shard) { return inShard(trial, shard.index, shard.count); }

}  // namespace dualpick::eval
