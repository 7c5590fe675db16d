// Segmentation classes and the label image the segmenter produces. Plain values; copy freely.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace dualpick::perception {

// The one list of class names; a label is an index into it (0 = background).
inline const std::vector<std::string>& classNames() {
  static const std::vector<std::string> names = {"background", "watering_can", "drill", "distractor"};
  return names;
}
inline constexpr std::uint8_t kBackgroundLabel = 0;
inline constexpr std::uint8_t kDistractorLabel = 3;
inline int classCount() { return static_cast<int>(classNames().size()); }
// Label of a class name; throws std::invalid_argument listing the names when unknown.
inline std::uint8_t labelOf(const std::string& class_name) {
  const auto& names = classNames();
  std::string known;
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == class_name) return static_cast<std::uint8_t>(i);
    known += (i ? ", " : "") + names[i];
  }
  throw std::invalid_argument("unknown class '" + class_name + "' (known: " + known + ")");
}

struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> labels;  // row-major, one per pixel, row 0 at the top

  std::uint8_t at(int u, int v) const { return labels[static_cast<size_t>(v) * static_cast<size_t>(width) + u]; }
};

// Intersection over union of one class between a prediction and the truth (same size, else
// std::invalid_argument). Returns 1 when the class is absent from both.
double classIou(const LabelImage& predicted, const LabelImage& truth, std::uint8_t label);

}  // namespace dualpick::perception
