// One trial of `dualpick run` as a value, its JSON line in trials.jsonl, and the append-only
// log that `run` writes. Values and free functions are thread-safe; TrialLog::append is
// thread-safe (one mutex); a TrialLog owns its file descriptor.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace dualpick::eval {

// The stage names a record may carry in "stages" and "failed_stage" (the pick loop's order).
const std::vector<std::string>& trialStageNames();

struct StageResult {
  bool ok = false;
  double time_s = 0.0;
  nlohmann::json extra = nlohmann::json::object();  // fields added later, kept as they are
};

// Mirrors the trial record field by field. Unknown fields are kept in `extra` and written back,
// so merging files written by a newer `run` loses nothing. Doubles that are NaN are written as
// null and null reads back as NaN.
struct TrialRecord {
  int trial = 0;
  std::uint64_t seed = 0;
  std::string scenario, instance, category;
  double yaw = 0.0;
  int orientation = -1;  // index of `yaw` in the scenario's list, -1 when not from a list
  int attempt = 1;       // 1-based attempt for this instance + orientation
  bool success = false;
  bool functional_success = false;
  std::string failed_stage;  // empty on success, else one of trialStageNames()
  std::string reason;
  std::map<std::string, StageResult> stages;  // only the stages that ran
  std::map<std::string, double> times_s;      // segmentation, pose, grasp, trajectory, pipeline
  double lift_height_m = 0.0;
  double sim_time_s = 0.0;
  double wall_s = 0.0;
  nlohmann::json extra = nlohmann::json::object();
};

nlohmann::json toJson(const TrialRecord& record);
// Throws std::invalid_argument "WHERE: field 'NAME': ..." on a missing or mistyped field or an
// unknown stage name; `where` is e.g. "out/trials.jsonl:12".
TrialRecord trialFromJson(const nlohmann::json& j, const std::string& where);

struct TrialFile {
  std::vector<TrialRecord> records;  // in file order
  bool truncated_tail = false;       // the last line was cut short (a crash mid-write) and ignored
  std::uint64_t valid_bytes = 0;     // length of the file up to the end of the last complete line
};

// Reads a trials.jsonl. A missing file is an error naming it. The last line is ignored with a
// warning only when it lacks its newline and does not parse (a crash mid-write); any other bad
// line, blank lines included, throws std::invalid_argument naming the file and line.
TrialFile readTrials(const std::string& path);

// The trial indices present in `records` (what --resume skips).
std::set<int> doneTrials(const std::vector<TrialRecord>& records);

// Append-only trials.jsonl: each append writes one whole line and fsyncs it, so a crash loses at
// most the trial being written.
class TrialLog {
 public:
  TrialLog() = default;
  ~TrialLog();
  TrialLog(const TrialLog&) = delete;
  TrialLog& operator=(const TrialLog&) = delete;

  // resume = false: creates `path`; refuses (std::runtime_error naming it) a non-empty existing
  // file, so a finished batch is never overwritten by accident. resume = true: reads the records
  // already there (readTrials), cuts a truncated last line off the file, appends after them.
  void open(const std::string& path, bool resume);
  void append(const TrialRecord& record);
  void close();

  // The records found on open(path, true); empty otherwise.
  const std::vector<TrialRecord>& existing() const { return existing_; }
  std::set<int> done() const { return doneTrials(existing_); }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
  std::vector<TrialRecord> existing_;
  std::mutex mutex_;
};

}  // namespace dualpick::eval
