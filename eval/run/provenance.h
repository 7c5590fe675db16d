// What made a result file: the command line, the commit of the build and the date, so that every
// published number can be traced and made again.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace dualpick::eval {

struct Provenance {
  std::string command;  // "dualpick bench sim --json ..." (empty when no command line was recorded)
  std::string commit;   // the build's commit, "-dirty" when its sources differed, "unknown" outside git
  std::string date;     // UTC, ISO 8601 (2026-12-24T10:19:07Z)
};

// The commit the running binary was built from (generated at build time).
const char* buildCommit();

// Records the process's command line for provenance(); the program's name becomes "dualpick".
// Arguments with characters a shell would split or expand are single-quoted.
void recordCommandLine(int argc, const char* const* argv);

// The recorded command line, the build's commit and the current date.
Provenance provenance();

nlohmann::json toJson(const Provenance& p);
// Throws std::invalid_argument naming `what` when a field is missing or not a string.
Provenance provenanceFromJson(const nlohmann::json& j, const std::string& what);

// `result` (a JSON object) with "provenance": toJson(provenance()) added.
nlohmann::json stamped(nlohmann::json result);

}  // namespace dualpick::eval
