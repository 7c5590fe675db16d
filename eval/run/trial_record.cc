#include "run/trial_record.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dualpick::eval {

using nlohmann::json;

const std::vector<std::string>& trialStageNames() {
  static const std::vector<std::string> names = {"capture", "segmentation", "cloud", "pose",     "grasp", "ik",
                                                 "trajectory", "approach", "grasping", "lift", "hold"};
  return names;
}

namespace {

bool knownStage(const std::string& name) {
  const auto& n = trialStageNames();
  return std::find(n.begin(), n.end(), name) != n.end();
}

[[noreturn]] void fieldError(const std::string& where, const std::string& field, const std::string& what) {
  throw std::invalid_argument(where + ": field '" + field + "': " + what);
}

const json& need(const json& j, const std::string& key, const std::string& where, const std::string& prefix = "") {
  const auto it = j.find(key);
  if (it == j.end()) fieldError(where, prefix + key, "missing");
  return *it;
}

std::string getString(const json& j, const std::string& key, const std::string& where) {
  const json& v = need(j, key, where);
  if (!v.is_string()) fieldError(where, key, "expected a string, got " + v.dump());
  return v.get<std::string>();
}

bool getBool(const json& v, const std::string& field, const std::string& where) {
  if (!v.is_boolean()) fieldError(where, field, "expected true or false, got " + v.dump());
  return v.get<bool>();
}

// Numbers; null stands for NaN (nlohmann writes NaN as null).
double getDouble(const json& v, const std::string& field, const std::string& where) {
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) fieldError(where, field, "expected a number, got " + v.dump());
  return v.get<double>();
}

long long getInteger(const json& v, const std::string& field, const std::string& where, long long lo, long long hi) {
  if (!v.is_number_integer()) fieldError(where, field, "expected an integer, got " + v.dump());
  long long x = 0;
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<long long>::max())) fieldError(where, field, "out of range");
    x = static_cast<long long>(u);
  } else {
    x = v.get<long long>();
  }
  if (x < lo || x > hi) fieldError(where, field, v.dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

const char* const kKnownKeys[] = {"trial",        "seed",   "scenario", "instance",      "category",   "yaw",
                                  "orientation",  "attempt", "success", "functional_success", "failed_stage",
                                  "reason",       "stages", "times_s",  "lift_height_m", "sim_time_s", "wall_s"};

}  // namespace

json toJson(const TrialRecord& r) {
  json j = r.extra.is_object() ? r.extra : json::object();
  j["trial"] = r.trial;
  j["seed"] = r.seed;
  j["scenario"] = r.scenario;
  j["instance"] = r.instance;
  j["category"] = r.category;
  j["yaw"] = r.yaw;
  j["orientation"] = r.orientation;
  j["attempt"] = r.attempt;
  j["success"] = r.success;
  j["functional_success"] = r.functional_success;
  j["failed_stage"] = r.failed_stage;
  j["reason"] = r.reason;
  json stages = json::object();
  for (const auto& [name, s] : r.stages) {
    json sj = s.extra.is_object() ? s.extra : json::object();
    sj["ok"] = s.ok;
    sj["time_s"] = s.time_s;
    stages[name] = sj;
  }
  j["stages"] = stages;
  j["times_s"] = r.times_s;
  j["lift_height_m"] = r.lift_height_m;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_s"] = r.wall_s;
  return j;
}

TrialRecord trialFromJson(const json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected a JSON object, got " + j.dump());
  TrialRecord r;
  r.trial = static_cast<int>(getInteger(need(j, "trial", where), "trial", where, 0, std::numeric_limits<int>::max()));
  r.seed = static_cast<std::uint64_t>(
      getInteger(need(j, "seed", where), "seed", where, 0, std::numeric_limits<long long>::max()));
  r.scenario = getString(j, "scenario", where);
  if (r.scenario.empty()) fieldError(where, "scenario", "empty");
  r.instance = getString(j, "instance", where);
  if (r.instance.empty()) fieldError(where, "instance", "empty");
  r.category = getString(j, "category", where);
  r.yaw = getDouble(need(j, "yaw", where), "yaw", where);
  r.orientation = static_cast<int>(getInteger(need(j, "orientation", where), "orientation", where, -1, 1 << 20));
  r.attempt = static_cast<int>(getInteger(need(j, "attempt", where), "attempt", where, 1, 1 << 20));
  r.success = getBool(need(j, "success", where), "success", where);
  r.functional_success = getBool(need(j, "functional_success", where), "functional_success", where);
  r.failed_stage = getString(j, "failed_stage", where);
  if (!r.failed_stage.empty() && !knownStage(r.failed_stage))
    fieldError(where, "failed_stage", "unknown stage '" + r.failed_stage + "'");
  if (r.success && !r.failed_stage.empty())
    fieldError(where, "failed_stage", "'" + r.failed_stage + "' on a successful trial");
  if (!r.success && r.failed_stage.empty()) fieldError(where, "failed_stage", "empty on a failed trial");
  if (r.functional_success && !r.success) fieldError(where, "functional_success", "true on a failed trial");
  if (j.contains("reason")) r.reason = getString(j, "reason", where);

  const json& stages = need(j, "stages", where);
  if (!stages.is_object()) fieldError(where, "stages", "expected an object, got " + stages.dump());
  for (const auto& [name, sj] : stages.items()) {
    const std::string field = "stages." + name;
    if (!knownStage(name)) fieldError(where, field, "unknown stage");
    if (!sj.is_object()) fieldError(where, field, "expected an object, got " + sj.dump());
    StageResult s;
    s.ok = getBool(need(sj, "ok", where, field + "."), field + ".ok", where);
    s.time_s = getDouble(need(sj, "time_s", where, field + "."), field + ".time_s", where);
    for (const auto& [k, v] : sj.items())
      if (k != "ok" && k != "time_s") s.extra[k] = v;
    r.stages[name] = std::move(s);
  }
  const json& times = need(j, "times_s", where);
  if (!times.is_object()) fieldError(where, "times_s", "expected an object, got " + times.dump());
  for (const auto& [name, v] : times.items()) r.times_s[name] = getDouble(v, "times_s." + name, where);
  r.lift_height_m = getDouble(need(j, "lift_height_m", where), "lift_height_m", where);
  r.sim_time_s = getDouble(need(j, "sim_time_s", where), "sim_time_s", where);
  r.wall_s = getDouble(need(j, "wall_s", where), "wall_s", where);
  for (const auto& [k, v] : j.items())
    if (std::find(std::begin(kKnownKeys), std::end(kKnownKeys), k) == std::end(kKnownKeys)) r.extra[k] = v;
  return r;
}

TrialFile readTrials(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  TrialFile file;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::string line = text.substr(pos, complete ? nl - pos : std::string::npos);
    const std::string where = path + ":" + std::to_string(line_no);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      // Only the writer's crash can leave a line without its newline: anything else is damage.
      if (!complete) {
        spdlog::warn("{}: ignoring the truncated last line (a trial cut short by a crash)", where);
        file.truncated_tail = true;
        break;
      }
      throw std::invalid_argument(where + ": not a JSON object: " + e.what());
    }
    file.records.push_back(trialFromJson(j, where));
    pos = complete ? nl + 1 : text.size();
    file.valid_bytes = pos;
  }
  return file;
}

std::set<int> doneTrials(const std::vector<TrialRecord>& records) {
  std::set<int> done;
  for (const auto& r : records) done.insert(r.trial);
  return done;
}

TrialLog::~TrialLog() { close(); }

void TrialLog::open(const std::string& path, bool resume) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) throw std::logic_error("TrialLog::open: '" + path_ + "' is already open");
  existing_.clear();
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (resume && exists) {
    TrialFile file = readTrials(path);
    if (file.truncated_tail && ::truncate(path.c_str(), static_cast<off_t>(file.valid_bytes)) != 0)
      throw std::runtime_error("cannot cut the truncated last line off '" + path + "': " + std::strerror(errno));
    existing_ = std::move(file.records);
  } else if (!resume && exists && st.st_size > 0) {
    throw std::runtime_error("'" + path + "' already holds trials: pass --resume to continue it, or remove it");
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open '" + path + "' for appending: " + std::strerror(errno));
  path_ = path;
  // A last line cut exactly before its newline still parses: end it so the next append starts a line.
  if (resume && exists) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const auto size = static_cast<long long>(in.tellg());
    char last = '\n';
    if (size > 0 && in.seekg(size - 1) && in.get(last) && last != '\n' && ::write(fd_, "\n", 1) != 1)
      throw std::runtime_error("cannot append to '" + path + "': " + std::strerror(errno));
  }
}

void TrialLog::append(const TrialRecord& record) {
  const std::string line = toJson(record).dump() + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0) throw std::logic_error("TrialLog::append: the log is not open");
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("cannot append to '" + path_ + "': " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) throw std::runtime_error("cannot flush '" + path_ + "': " + std::strerror(errno));
}

void TrialLog::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace dualpick::eval
