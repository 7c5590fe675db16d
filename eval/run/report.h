// DIR/report.md of a batch (the seed's Table 2 and Table 3 formats, failures per stage) and its
// two PNG plots. Free functions; thread-safe for distinct directories.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run/plot.h"
#include "run/trial_record.h"

namespace dualpick::eval {

// The markdown of report.md (what writeReport writes), from a summarise() result.
std::string reportMarkdown(const std::string& scenario_name, const std::vector<TrialRecord>& records,
                           const nlohmann::json& summary);
// The plots: success rate per instance (bars, %) and runtime per component (mean, std whiskers).
Canvas successPlot(const nlohmann::json& summary);
Canvas runtimePlot(const nlohmann::json& summary);

// Whether the trials stand at more than one place on the table (records' "placement": {x, y,
// yaw}, a scenario's placement region): then the report has a success map.
bool hasPlacementMap(const std::vector<TrialRecord>& records);
// The table seen from above (world x up, +y to the left): each trial a square at its (x, y),
// green when functional, light green when only successful, red when failed, with the number of
// its failed stage beside it (the legend under the map).
Canvas successMap(const std::vector<TrialRecord>& records, const std::string& title);

// Writes DIR/report.md, DIR/success_per_instance.png and DIR/runtime_per_component.png (each
// atomically), and DIR/success_map.png when hasPlacementMap; throws naming the file on failure.
void writeReport(const std::string& dir, const std::string& scenario_name, const std::vector<TrialRecord>& records,
                 const nlohmann::json& summary);

}  // namespace dualpick::eval
