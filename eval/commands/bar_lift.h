// The bar protocol's lift in the simulation (scenarios/bar_lift.yaml, plan.execute): a bar lies
// across both wrists, unsecured, and the planned lift must carry it (the seed's Fig. 6). The
// arms are put at the problem's start, the bar is dropped onto the backs of the hands from a few
// centimetres and settles, then the trajectory is executed and held. Success: the bar rose by at
// least `min_lift_fraction` of the hands' lift and turned by at most `max_tilt` from its rest (it
// rests tilted: the two hands' backs are not equally high).
#pragma once

#include <string>

#include "dualpick/core/planning/problem.h"
#include "dualpick/robot/joint_trajectory.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {

struct BarLiftOptions {
  double length = 1.0;       // m, along the world's y, across both hands
  double side = 0.04;        // m, square section
  double mass = 1.0;         // kg
  double drop_height = 0.10; // m, the bar's underside above the higher hand's palm frame at the start
  double settle_s = 1.5;     // s of physics before the lift
  double hold_s = 2.0;       // s after it
  double min_lift_fraction = 0.8;
  double max_tilt = 0.15;      // rad, the bar's rotation from rest to the end of the hold
  double max_rest_tilt = 0.6;  // rad, at rest (long axis against the horizontal, roll): beyond, it is not lying on both hands
};

struct BarLiftResult {
  bool success = false;
  std::string failed_stage;  // "approach" (the bar did not come to rest on the hands), "lift", "hold"
  std::string reason;
  double hand_lift_m = 0.0;  // the hands' planned rise (mean of the two palms)
  double bar_lift_m = 0.0;   // the bar's rise from rest after the hold
  double tilt_rad = 0.0;     // the bar's rotation from rest to the end of the hold
  double sim_time_s = 0.0;
};

BarLiftResult executeBarLift(const sim::SimOptions& options, const planning::DualArmProblem& problem,
                             const robot::JointTrajectory& trajectory, const std::string& video_path,
                             const BarLiftOptions& bar = {});

}  // namespace dualpick::eval
