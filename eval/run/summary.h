// The summary.json of a batch: success rates overall and per instance, the attempts protocol of
// the seed's Table 2, and component times and success rates (Table 3). Pure function.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run/trial_record.h"

namespace dualpick::eval {

// The components of the summary and which record stages each covers ("pose" = cloud + pose,
// "grasp" = grasp + ik). "pipeline" is reached by every trial and passed by a successful one.
const std::vector<std::string>& componentNames();

// {"scenario", "trials", "successes", "functional_successes", "success_rate",
//  "functional_success_rate", "first_attempt_success_rate", "failures": {stage: count},
//  "per_instance": {name: {"category", "trials", "successes", "functional_successes",
//      "success_rate", "functional_success_rate",
//      "orientations": {"<yaw %+.2f>": {"orientation", "attempts", "attempts_until_success": k|null,
//                                        "first_attempt_success"}}}},
//  "components": {name: {"n", "mean_s", "std_s", "reached", "passed", "success_rate"}},
//  "speed": {"sim_s", "wall_s", "realtime_factor" (sum of sim / sum of wall), "realtime_factor_median"
//            (per trial), "pipeline_s_median" (perception to trajectory)}}
// Orientations are grouped by the records' orientation index and keyed by the yaw of the
// group's first trial (records should carry the scenario's nominal yaw).
// Rates are null when there is nothing to divide by. first_attempt_success_rate is over the
// records with attempt 1. Component times: mean and sample std (n - 1) of times_s[name] over
// the records that have it (null when none); success_rate = passed / trials, i.e. the fraction
// of all trials that reached the component and passed it.
// Deterministic: the records are taken in trial order, so any order of the same set gives the
// same JSON. Throws std::invalid_argument on a duplicate trial index or a record of another
// scenario (naming the trial).
nlohmann::json summarise(const std::string& scenario, std::vector<TrialRecord> records);

// "+0.25": the key of an orientation in the summary and the report.
std::string yawKey(double yaw);

}  // namespace dualpick::eval
