// Labelled RGB-D frames on disk (synthetic training and test scenes): one PNG each for colour,
// depth (16-bit mm) and labels, plus a JSON file with intrinsics, camera pose and the truth.
// Free functions on caller-owned values; thread-safe for distinct paths.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "dualpick/core/perception/labels.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::perception {

// What was placed in a synthetic scene.
struct SceneTruth {
  std::string category;  // of the target object (a class name)
  std::string instance;  // e.g. "drill_train_03"
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();  // canonical object frame
  int distractors = 0;
  unsigned long long seed = 0;
};

struct LabelledFrame {
  robot::RgbdFrame frame;
  LabelImage labels;  // same size as the frame
  SceneTruth truth;
};

// Writes DIR/NNNNNN_{rgb,depth,label}.png and DIR/NNNNNN.json. Throws std::runtime_error naming
// the file that cannot be written, std::invalid_argument for inconsistent sizes.
void saveLabelledFrame(const LabelledFrame& sample, const std::string& dir, int index);
// Throws std::runtime_error naming the file that is missing or malformed.
LabelledFrame loadLabelledFrame(const std::string& dir, int index);
// Indices of the frames in DIR (sorted); throws std::runtime_error when DIR is not a directory.
std::vector<int> listLabelledFrames(const std::string& dir);

}  // namespace dualpick::perception
