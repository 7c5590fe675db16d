#include "run/batch.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "run/files.h"
#include "run/provenance.h"
#include "run/report.h"
#include "run/summary.h"

namespace dualpick::eval {

namespace fs = std::filesystem;

namespace {

void sortByTrial(std::vector<TrialRecord>& records) {
  std::stable_sort(records.begin(), records.end(),
                   [](const TrialRecord& a, const TrialRecord& b) { return a.trial < b.trial; });
}

}  // namespace

Batch readBatch(const std::string& dir) {
  const std::string path = (fs::path(dir) / "trials.jsonl").string();
  Batch b;
  b.records = readTrials(path).records;
  if (b.records.empty()) throw std::invalid_argument(path + ": no trials");
  sortByTrial(b.records);
  b.scenario = b.records.front().scenario;
  for (std::size_t i = 0; i < b.records.size(); ++i) {
    const TrialRecord& r = b.records[i];
    if (r.scenario != b.scenario)
      throw std::invalid_argument(path + ": trial " + std::to_string(r.trial) + " is of scenario '" + r.scenario +
                                  "', trial " + std::to_string(b.records.front().trial) + " of '" + b.scenario + "'");
    if (i > 0 && r.trial == b.records[i - 1].trial)
      throw std::invalid_argument(path + ": trial " + std::to_string(r.trial) + " appears twice");
  }
  return b;
}

Batch mergeBatches(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw std::invalid_argument("merge: no directories");
  Batch merged;
  std::map<int, std::string> owner;  // trial -> the directory it came from
  std::string scenario_dir;
  for (const auto& dir : dirs) {
    Batch b = readBatch(dir);
    if (merged.scenario.empty()) {
      merged.scenario = b.scenario;
      scenario_dir = dir;
    } else if (b.scenario != merged.scenario) {
      throw std::invalid_argument("merge: '" + dir + "' holds scenario '" + b.scenario + "' but '" + scenario_dir +
                                  "' holds '" + merged.scenario + "'");
    }
    for (auto& r : b.records) {
      const auto [it, fresh] = owner.emplace(r.trial, dir);
      if (!fresh)
        throw std::invalid_argument("merge: trial " + std::to_string(r.trial) + " is in both '" + it->second +
                                    "' and '" + dir + "' (overlapping shards?)");
      merged.records.push_back(std::move(r));
    }
  }
  sortByTrial(merged.records);
  return merged;
}

void writeBatchResults(const std::string& dir, const Batch& batch, bool write_trials) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory '" + dir + "': " + ec.message());
  if (write_trials) {
    std::string text;
    for (const auto& r : batch.records) text += toJson(r).dump() + "\n";
    writeFileAtomically((fs::path(dir) / "trials.jsonl").string(), text);
  }
  const nlohmann::json summary = stamped(summarise(batch.scenario, batch.records));
  writeFileAtomically((fs::path(dir) / "summary.json").string(), summary.dump(2) + "\n");
  writeReport(dir, batch.scenario, batch.records, summary);
}

}  // namespace dualpick::eval
