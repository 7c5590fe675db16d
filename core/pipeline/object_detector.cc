// The detector registry (object_detector.h): names come from these entries.
#include "dualpick/core/pipeline/object_detector.h"

#include <stdexcept>

namespace dualpick::pipeline {

const std::vector<DetectorEntry>& detectors() {
  static const std::vector<DetectorEntry> list = {
      {"tabletop", "points above the table, largest cluster, footprint principal axis (no learning)",
       false, &makeTabletopDetector},
      {"network", "RefineNet-style segmentation (libtorch), dominant object, filtered cloud, PCA pose",
       true, &makeNetworkDetector},
  };
  return list;
}

const DetectorEntry& detector(const std::string& name) {
  std::string known;
  for (const auto& d : detectors()) {
    if (name == d.name) return d;
    known += std::string(known.empty() ? "" : ", ") + d.name;
  }
  throw std::invalid_argument("unknown detector '" + name + "' (known: " + known + ")");
}

}  // namespace dualpick::pipeline
