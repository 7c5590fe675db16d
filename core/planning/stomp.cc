#include "dualpick/core/planning/stomp.h"

namespace dualpick::planning {

std::string invalidStompOptions(const StompOptions&) { return {}; }

PlanResult solveStomp(const DualArmProblem&, const PlanningOptions&, const StompOptions&, const Termination&) {
  PlanResult r;
  r.reason = "stomp: not implemented yet";
  return r;
}

}  // namespace dualpick::planning
