// OMPL peers of STOMP-New on the same problems and the same cost terms (OMPL 1.5 from Debian):
// - ompl_rrtconnect: RRTConnect in the planned joints' box, a state valid when no cost term is
//   violated at it (costs.h), motions checked at the same density as STOMP-New; the path
//   shortcut and smoothed by OMPL's PathSimplifier. Problems without closure only.
// - ompl_projected: constrained planning for closed chains: a ProjectedStateSpace over the
//   closure error (the 6-vector of DualArmCosts::closureError, its analytic Jacobian) with
//   RRTConnect, then the same simplification and check.
// - ompl_biest, ompl_projected_biest: the same two with OMPL's bidirectional EST (BiEST) in
//   place of RRTConnect (a second sampling-based peer; KPIECE1 is not one because its grid's
//   random generator cannot be seeded per run).
// Every answer goes through planner.h's checkPath, so "valid" means the same as for STOMP-New.
// ompl_rrtconnect's motions are checked at exactly the configurations checkPath visits on a
// segment; ompl_projected's keyframes are its path interpolated along the manifold (about
// manifold_delta / 2 apart) and bisected where a straight joint-space segment between two of them
// would leave a tolerance. Results are reproducible per PlanningOptions::seed (every OMPL random
// generator involved is seeded locally, see ompl_planners.cc) as long as planning and
// simplification end before their time limits.
#pragma once

#include "dualpick/core/planning/planner.h"

namespace dualpick::planning {

struct OmplOptions {
  // ompl_rrtconnect, ompl_biest: the planner's step (rad); 0: OMPL's default (0.2 of the joint
  // box diagonal).
  double range = 0.0;
  // ompl_projected, ompl_projected_biest: the step along the manifold (rad, joint-space distance); 0: OMPL's
  // default (about 3.2 here), which plans far slower on table1 with self-collision: long
  // geodesics run into limits and collisions more often.
  double manifold_range = 1.0;
  double simplify_time_s = 0.5;     // at most this of the remaining time goes to simplification
  // ProjectedStateSpace: tolerance on |closure error| (m and rad mixed as in closureError) and the
  // step along the manifold (delta).
  double constraint_tolerance = 1e-4;
  double manifold_delta = 0.05;
  // ompl_projected: the interpolated path's straight joint-space segments (what the common dense
  // check and the timed trajectory follow) are bisected, midpoints projected onto the manifold,
  // where they leave a cost term's tolerance; at most this many rounds.
  int refine_rounds = 6;
};
std::string invalidOmplOptions(const OmplOptions& o);
Settings settingsOf(const OmplOptions& o);

PlanResult solveOmplRrtConnect(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                               const Termination& termination = {});
PlanResult solveOmplProjected(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                              const Termination& termination = {});
PlanResult solveOmplBiEst(const DualArmProblem& problem, const PlanningOptions& common, const OmplOptions& options,
                          const Termination& termination = {});
PlanResult solveOmplProjectedBiEst(const DualArmProblem& problem, const PlanningOptions& common,
                                   const OmplOptions& options, const Termination& termination = {});

}  // namespace dualpick::planning
