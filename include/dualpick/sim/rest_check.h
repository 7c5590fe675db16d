// Rest-stability check of an object instance: does it stand still on the simulated table?
// Builds its own MujocoRobot per call; thread-safe between calls on different threads only as
// far as MuJoCo's compiler is (one call per thread is fine).
#pragma once

#include <string>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::sim {

struct RestResult {
  double drift = 0.0;   // m: displacement of the object's centre of mass over the hold window
  double tilt = 0.0;    // rad: rotation of the object over the hold window
  double drop = 0.0;    // m: how far the centre of mass fell during settling (> 0 down)
  double height = 0.0;  // m: the object frame's origin above the table top after the hold
  bool ok = false;      // drift < max_drift, tilt < max_tilt, still on the table
  std::string reason;   // empty when ok
};

struct RestCheckOptions {
  double x = 0.9, y = 0.0, yaw = 0.0;  // placement on the table (world x, y; rad about z)
  double clearance = 0.001;            // m: lowest collision point above the table top at start
  double settle = 0.5;                 // s stepped before the hold window
  double hold = 2.0;                   // s over which drift and tilt are measured
  double max_drift = 0.002;            // m
  double max_tilt = 0.02;              // rad
};

// Places the object on the table (options.x, y; lowest collision point `clearance` above the
// top), the robot at home, steps `settle` s and measures the motion over the next `hold` s.
// Throws std::runtime_error when the model does not compile (naming the instance).
RestResult checkRestsOnTable(const objects::ObjectInstance& instance, const SimOptions& sim,
                             const RestCheckOptions& options);
RestResult checkRestsOnTable(const objects::ObjectInstance& instance, const SimOptions& sim = {},
                             double settle = 0.5, double hold = 2.0);

}  // namespace dualpick::sim
