// All options of the perception stage in one struct (scenario YAML fills it). Plain values.
#pragma once

#include <string>

#include "dualpick/core/perception/dominant_object.h"
#include "dualpick/core/perception/object_cloud.h"
#include "dualpick/core/perception/pose_estimation.h"
#include "dualpick/core/perception/template_yaw.h"

namespace dualpick::perception {

struct PerceptionOptions {
  std::string weights = "segmentation/refinenet_small.pt";  // relative to the models directory
  DominantObjectOptions dominant;
  ObjectCloudOptions cloud;
  PoseEstimationOptions pose;
  TemplateYawOptions template_yaw;  // the principal-axes yaw chosen on the category's shape
};

}  // namespace dualpick::perception
