// The clutter of a trial: the objects of the scenario's `distractors` drawn round its placement,
// from their own stream of the trial's seed, on the table top, clear of the object to pick and
// of each other. The same scenario, placement and seed give the same clutter.
#pragma once

#include <string>
#include <vector>

#include "commands/scenario.h"
#include "dualpick/core/objects/object_instance.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {

struct Distractor {
  std::string kind;                  // "box", "cylinder" or a category's name
  objects::ObjectInstance instance;  // named "distractor_<k>" for a primitive, else the instance's name
  Placement placement;               // its origin on the table top (world frame) and its yaw
};

// None when the scenario has no distractors. Throws std::runtime_error naming `scenario_path`
// and the key when the table round the placement has no room for one of them.
std::vector<Distractor> distractorsOf(const Scenario& scenario, const objects::ObjectInstance& target,
                                      const Placement& placement, const sim::TableOptions& table, unsigned trial_seed,
                                      const std::string& scenario_path);

}  // namespace dualpick::eval
