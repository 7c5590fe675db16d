#include "dualpick/core/planning/planners.h"

#include <stdexcept>

namespace dualpick::planning {

const std::vector<PlannerEntry>& planners() {
  static const std::vector<PlannerEntry> list = {
      {"stomp_new", "STOMP-New with the closure term (Humanoids 2018), closure projection on", true, true,
       [](const DualArmProblem& p, const PlanningOptions& c, const PlannerConfig& cfg, const Termination& t) {
         return solveStompNew(p, c, cfg.stomp_new, t);
       },
       [](const PlannerConfig& cfg) { return settingsOf(cfg.stomp_new); }},
      {"stomp", "original STOMP (Kalakrishnan et al. 2011), the same cost terms", true, true,
       [](const DualArmProblem& p, const PlanningOptions& c, const PlannerConfig& cfg, const Termination& t) {
         return solveStomp(p, c, cfg.stomp, t);
       },
       [](const PlannerConfig& cfg) { return settingsOf(cfg.stomp); }},
      {"ompl_rrtconnect", "OMPL RRTConnect + PathSimplifier, no closure", true, false,
       [](const DualArmProblem& p, const PlanningOptions& c, const PlannerConfig& cfg, const Termination& t) {
         return solveOmplRrtConnect(p, c, cfg.ompl, t);
       },
       [](const PlannerConfig& cfg) { return settingsOf(cfg.ompl); }},
      {"ompl_projected", "OMPL ProjectedStateSpace (closure as a constraint) + RRTConnect", false, true,
       [](const DualArmProblem& p, const PlanningOptions& c, const PlannerConfig& cfg, const Termination& t) {
         return solveOmplProjected(p, c, cfg.ompl, t);
       },
       [](const PlannerConfig& cfg) { return settingsOf(cfg.ompl); }},
      {"ompl_biest", "OMPL BiEST (bidirectional EST) + PathSimplifier, no closure", true, false,
       [](const DualArmProblem& p, const PlanningOptions& c, const PlannerConfig& cfg, const Termination& t) {
         return solveOmplBiEst(p, c, cfg.ompl, t);
       },
       [](const PlannerConfig& cfg) { return settingsOf(cfg.ompl); }},
      {"ompl_projected_biest", "OMPL ProjectedStateSpace (closure as a constraint) + BiEST", false, true,
       [](const DualArmProblem& p, const PlanningOptions& c, const PlannerConfig& cfg, const Termination& t) {
         return solveOmplProjectedBiEst(p, c, cfg.ompl, t);
       },
       [](const PlannerConfig& cfg) { return settingsOf(cfg.ompl); }},
  };
  return list;
}

const PlannerEntry& planner(const std::string& name) {
  std::string known;
  for (const auto& e : planners()) {
    if (name == e.name) return e;
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  }
  throw std::invalid_argument("unknown planner '" + name + "' (known: " + known + ")");
}

}  // namespace dualpick::planning
