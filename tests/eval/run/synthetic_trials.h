// Synthetic trial records for the eval/run tests: the attempts protocol over instances and
// orientations, seeded, with stages and times like the pick loop's. Header-only test helper.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "run/trial_record.h"

namespace dualpick::eval::test {

inline const std::vector<std::string>& pipelineStages() {
  static const std::vector<std::string> s = {"segmentation", "cloud",    "pose", "grasp", "ik",
                                             "trajectory",   "approach", "grasping", "lift", "hold"};
  return s;
}

// For each instance (success probability p[i]) and each yaw, attempts until success or
// `max_attempts`; trials numbered in that order.
inline std::vector<TrialRecord> syntheticTrials(const std::vector<double>& p, int max_attempts, unsigned seed,
                                                const std::string& scenario = "watering_can_sim") {
  const std::vector<double> yaws = {0.25, 0.0, -0.25};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<TrialRecord> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t o = 0; o < yaws.size(); ++o)
      for (int attempt = 1; attempt <= max_attempts; ++attempt) {
        TrialRecord r;
        r.trial = static_cast<int>(out.size());
        r.seed = 1000 + static_cast<std::uint64_t>(r.trial);
        r.scenario = scenario;
        r.instance = "watering_can_test_0" + std::to_string(i);
        r.category = "watering_can";
        r.yaw = yaws[o];
        r.orientation = static_cast<int>(o);
        r.attempt = attempt;
        r.success = u(rng) < p[i];
        r.functional_success = r.success && u(rng) < 0.5;
        const std::size_t fail_at =
            r.success ? pipelineStages().size() : static_cast<std::size_t>(u(rng) * pipelineStages().size());
        for (std::size_t s = 0; s < pipelineStages().size() && s <= fail_at; ++s)
          r.stages[pipelineStages()[s]] = {s != fail_at, 0.01 + 0.1 * u(rng), nlohmann::json::object()};
        if (!r.success) {
          r.failed_stage = pipelineStages()[fail_at];
          r.reason = "synthetic failure at " + r.failed_stage;
        }
        r.times_s = {{"segmentation", 0.7 + 0.1 * u(rng)}, {"pipeline", 6.0 + u(rng)}};
        if (fail_at >= 2) r.times_s["pose"] = 0.13 + 0.02 * u(rng);
        if (fail_at >= 4) r.times_s["grasp"] = 4.5 + u(rng);
        if (fail_at >= 5) r.times_s["trajectory"] = 0.9 + 0.2 * u(rng);
        r.lift_height_m = r.success ? 0.12 : 0.0;
        r.sim_time_s = 14.0 + u(rng);
        r.wall_s = 3.0 + u(rng);
        out.push_back(r);
        if (r.success) break;
      }
  return out;
}

}  // namespace dualpick::eval::test
