// The dominant object of a category in a label image: OpenCV contours of the category's pixels,
// the largest region by pixel count, its mask eroded at depth edges. Pure function; thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dualpick/core/perception/labels.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::perception {

struct DominantObjectOptions {
  int min_pixels = 150;          // a region smaller than this is no object
  double depth_edge_step = 0.03;  // m: a neighbour this much farther/nearer marks a depth edge
  int edge_erosion_px = 2;       // mask pixels within this of a depth edge (or invalid depth) dropped
};

enum class ObjectMaskStatus { kOk, kEmptyLabels, kNoObject, kBadInput };
const char* toString(ObjectMaskStatus status);

struct ObjectMask {
  ObjectMaskStatus status = ObjectMaskStatus::kOk;
  std::string reason;
  int width = 0, height = 0;
  std::vector<std::uint8_t> mask;  // 1 = object pixel (after erosion), row-major
  std::vector<std::uint8_t> region;  // 1 = pixel of the dominant region (before erosion), row-major
  int region_pixels = 0;           // of the dominant region before erosion
  int pixels = 0;                  // after erosion
  int regions = 0;                 // regions of the category found
  std::vector<std::vector<std::array<int, 2>>> contour;  // outer contour(s) of the region, (u, v)
  bool ok() const { return status == ObjectMaskStatus::kOk; }
};

// kEmptyLabels: the label image is empty; kNoObject: no region of `category` has min_pixels;
// kBadInput: label image and frame differ in size. Throws std::invalid_argument for an unknown
// category (naming the known ones).
ObjectMask findDominantObject(const LabelImage& labels, const robot::RgbdFrame& frame, const std::string& category,
                              const DominantObjectOptions& options = {});

}  // namespace dualpick::perception
