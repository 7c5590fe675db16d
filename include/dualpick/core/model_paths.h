// Where model files are found: the models directory (robot, segmentation weights, shape spaces,
// grasp files) and the folders user categories are trained into.
#pragma once

#include <string>
#include <vector>

namespace dualpick {

// The models directory used for relative paths: $DUALPICK_MODELS or the source tree's models/.
std::string modelsDirectory();
// `path` when absolute, else under modelsDirectory().
std::string resolveModelPath(const std::string& path);
// The folders searched for categories trained from files, in order: each entry of
// $DUALPICK_CATEGORIES (':'-separated; each laid out as models/ is: shape_spaces/NAME.json,
// grasps/NAME.yaml), then modelsDirectory().
std::vector<std::string> categoryDirectories();

}  // namespace dualpick
