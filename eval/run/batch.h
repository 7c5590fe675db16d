// A batch directory (trials.jsonl, summary.json, report.md, plots): writing its result files
// and merging shard directories (`dualpick merge`). Free functions; thread-safe for distinct dirs.
#pragma once

#include <string>
#include <vector>

#include "run/trial_record.h"

namespace dualpick::eval {

struct Batch {
  std::string scenario;
  std::vector<TrialRecord> records;  // sorted by trial index
};

// The records of DIR/trials.jsonl, sorted by trial. Throws std::invalid_argument naming the
// file on a duplicate trial index, records of several scenarios, or no records at all.
Batch readBatch(const std::string& dir);

// The union of the shards' records, sorted by trial. Throws std::invalid_argument naming both
// directories when two hold the same trial index or different scenarios.
Batch mergeBatches(const std::vector<std::string>& dirs);

// Writes DIR/summary.json (summarise, stamped with its provenance) and DIR/report.md with its plots (writeReport); with
// `write_trials` also DIR/trials.jsonl, replaced atomically. Creates DIR.
void writeBatchResults(const std::string& dir, const Batch& batch, bool write_trials);

}  // namespace dualpick::eval
