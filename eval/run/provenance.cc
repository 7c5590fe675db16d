#include "run/provenance.h"

#include <ctime>
#include <mutex>
#include <stdexcept>

namespace dualpick::eval {

namespace {

struct CommandLine {
  std::mutex mutex;
  std::string text;
};

// One per process: the command line is a fact about the process, set once by main.
CommandLine& commandLine() {
  static CommandLine c;
  return c;
}

std::string shellQuoted(const std::string& arg) {
  const bool plain = !arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                          "0123456789-_./=:,+@%") == std::string::npos;
  if (plain) return arg;
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace

void recordCommandLine(int argc, const char* const* argv) {
  std::string text = "dualpick";
  for (int i = 1; i < argc; ++i) text += " " + shellQuoted(argv[i]);
  std::lock_guard<std::mutex> lock(commandLine().mutex);
  commandLine().text = text;
}

Provenance provenance() {
  Provenance p;
  {
    std::lock_guard<std::mutex> lock(commandLine().mutex);
    p.command = commandLine().text;
  }
  p.commit = buildCommit();
  p.date = utcNow();
  return p;
}

nlohmann::json toJson(const Provenance& p) {
  return {{"command", p.command}, {"commit", p.commit}, {"date", p.date}};
}

Provenance provenanceFromJson(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) throw std::invalid_argument(what + ": provenance is not an object");
  auto field = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string())
      throw std::invalid_argument(what + ": provenance." + key + " is missing or not a string");
    return j[key].get<std::string>();
  };
  return {field("command"), field("commit"), field("date")};
}

nlohmann::json stamped(nlohmann::json result) {
  if (!result.is_object()) throw std::logic_error("stamped: a result must be a JSON object");
  result["provenance"] = toJson(provenance());
  return result;
}

}  // namespace dualpick::eval
