// The registry of dual-arm planners (one plug-in axis, as mjpc's tasks): names, what they can
// solve and how to call them come from the entries, nowhere else.
#pragma once

#include <string>
#include <vector>

#include "dualpick/core/planning/ompl_planners.h"
#include "dualpick/core/planning/planner.h"
#include "dualpick/core/planning/stomp.h"
#include "dualpick/core/planning/stomp_new.h"

namespace dualpick::planning {

// Every planner's own options, with defaults (a YAML section per planner fills them).
struct PlannerConfig {
  StompNewOptions stomp_new;
  StompOptions stomp;
  OmplOptions ompl;
};

struct PlannerEntry {
  const char* name;
  const char* description;
  bool without_closure;  // solves problems without the closure constraint
  bool with_closure;     // solves problems with it
  PlanResult (*solve)(const DualArmProblem& problem, const PlanningOptions& common, const PlannerConfig& config,
                      const Termination& termination);
  Settings (*settings)(const PlannerConfig& config);  // the options it reads, for the record
  bool handles(const DualArmProblem& problem) const { return problem.closure ? with_closure : without_closure; }
};

const std::vector<PlannerEntry>& planners();
// Throws std::invalid_argument listing the known names.
const PlannerEntry& planner(const std::string& name);

}  // namespace dualpick::planning
