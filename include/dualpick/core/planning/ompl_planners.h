// OMPL peers of STOMP-New on the same problems and the same cost terms (OMPL 1.5 from Debian):
// - ompl_rrtconnect: RRTConnect in the planned joints' box, a state valid when no cost term is
//   violated at it (costs.h), motions checked at the same density as STOMP-New; the path
//   shortcut and smoothed by OMPL's PathSimplifier. Problems without closure only.
// - ompl_projected: constrained planning for closed chains: a ProjectedStateSpace over the
//   closure error (the 6-vector of DualArmCosts::closureError, its analytic Jacobian) with
//   RRTConnect, then the same simplification and check.
// Every answer goes through planner.h's checkPath, so "valid" means the same as for STOMP-New.
#pragma once

#include "dualpick/core/planning/planner.h"

namespace dualpick::planning {

struct OmplOptions {
  double range = 0.0;               // RRTConnect's step (rad); 0: OMPL's default from the space extent
  double simplify_time_s = 0.5;     // at most this of the remaining time goes to simplification
  // ProjectedStateSpace: tolerance on |closure error| (m and rad mixed as in closureError) and the
  // step along the manifold (delta).
  double constraint_tolerance = 1e-4;
  double manifold_delta = 0.05;
};
std::string invalidOmplOptions(const OmplOptions& o);

PlanResult solveOmplRrtConnect(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                               const Termination& termination = {});
PlanResult solveOmplProjected(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                              const Termination& termination = {});

}  // namespace dualpick::planning
