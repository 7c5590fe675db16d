// One training instance's sampled grasp learning (RA-L §III-D), shared by `train grasps` and
// `bench ral-table1`: the canonical motion moved to the instance by the model's field, K
// motions sampled about it and run in the floating hand, the kept one recorded as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/core/shape/grasp_file.h"
#include "dualpick/core/shape/shape_space.h"
#include "dualpick/sim/grasp_learning.h"

namespace dualpick::eval {

struct LearnOptions {
  sim::GraspSamplingOptions sampling;
  int jobs = 2;
  unsigned long long seed = 2018;  // instance i, hand h: seed + 2 i + h
  std::string select = "nearest";  // nearest | score (sim::nearestFunctional, sim::bestFunctional)
  bool left = true, right = true;  // the hands learned; the others keep the transferred motion
  std::string pictures;            // folder for <instance>_<hand>.png (the kept motion at its hold); empty: none
};

// The function the families' design gives a hand's grasp on `o`: the SVH (right) on an object with
// a trigger pulls it; a hand on a functional region closes round it; otherwise it holds.
shape::GraspFunction designedFunction(const objects::ObjectInstance& o, const objects::HandGrasp& grasp, bool right);
// Sets `motion` to check `function` (a region's name for GraspFunction::kRegion).
void setFunction(sim::GraspMotion& motion, shape::GraspFunction function, const std::string& region);

// `i`: the instance's row in `model` (its latent and grasp variant). The record: per hand the
// outcome counts, whether a functional motion was kept, its pre-grasp and grasp ("pregrasp",
// "grasp": the kept or else the transferred motion; "transferred_pregrasp", "transferred_grasp")
// and its anchor in the palm. Throws std::runtime_error naming a variant the file lacks.
nlohmann::json learnInstance(const shape::ShapeSpaceModel& model, std::size_t i, const objects::ObjectInstance& instance,
                             const shape::CanonicalGrasps& grasps, const LearnOptions& options);

// Sets the instance's HandGrasps from a record: the kept motions (`learned`) or the transferred
// ones. `source` names the record in errors.
void applyRecord(const nlohmann::json& record, objects::ObjectInstance& instance, bool learned, const std::string& source);

}  // namespace dualpick::eval
