#include "dualpick/core/planning/ompl_planners.h"

namespace dualpick::planning {

std::string invalidOmplOptions(const OmplOptions&) { return {}; }

PlanResult solveOmplRrtConnect(const DualArmProblem&, const PlanningOptions&, const OmplOptions&, const Termination&) {
  PlanResult r;
  r.reason = "ompl_rrtconnect: not implemented yet";
  return r;
}
PlanResult solveOmplProjected(const DualArmProblem&, const PlanningOptions&, const OmplOptions&, const Termination&) {
  PlanResult r;
  r.reason = "ompl_projected: not implemented yet";
  return r;
}

}  // namespace dualpick::planning
