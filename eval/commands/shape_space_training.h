// Training a category's shape space on given instances (their full clouds, their HandGrasps as
// the control poses): what `train shape-space` and `train grasps` share.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/shape/shape_space.h"

namespace dualpick::eval {

struct TrainedShapeSpace {
  std::vector<shape::TrainingInstance> data;
  shape::TrainResult result;
  double data_seconds = 0.0;  // s making the full clouds
};

// Logs each instance's CPD as training reports it ("[i/count] name: CPD s"), for
// ShapeSpaceOptions::progress.
std::function<void(int, const std::string&, double)> cpdProgressLog(std::size_t count);
// `grasp` (canonical space) moved onto training instance `i` of `model` by that instance's field.
shape::AnchoredGrasp onTrainingInstance(const shape::ShapeSpaceModel& model, std::size_t i, const shape::AnchoredGrasp& grasp);

// `variant`: every instance's grasp variant (a category from files has one); empty: each
// instance's, from its hands' regions. Throws std::runtime_error with the training's reason when
// it fails.
TrainedShapeSpace trainShapeSpaceOn(const objects::Category& category, const std::vector<objects::ObjectInstance>& instances,
                                    shape::ShapeSpaceOptions options, const std::string& variant = "");

}  // namespace dualpick::eval
