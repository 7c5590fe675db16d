#include "dualpick/core/perception/labels.h"

#include <stdexcept>

namespace dualpick::perception {

double classIou(const LabelImage& predicted, const LabelImage& truth, std::uint8_t label) {
  if (predicted.width != truth.width || predicted.height != truth.height ||
      predicted.labels.size() != truth.labels.size())
    throw std::invalid_argument("classIou: label images differ in size (" + std::to_string(predicted.width) + "x" +
                                std::to_string(predicted.height) + " vs " + std::to_string(truth.width) + "x" +
                                std::to_string(truth.height) + ")");
  long long inter = 0, uni = 0;
  for (size_t i = 0; i < truth.labels.size(); ++i) {
    const bool p = predicted.labels[i] == label, t = truth.labels[i] == label;
    inter += p && t;
    uni += p || t;
  }
  return uni == 0 ? 1.0 : static_cast<double>(inter) / static_cast<double>(uni);
}

}  // namespace dualpick::perception
