#include "dualpick/core/planning/checker_distance.h"

namespace dualpick::planning {

double CheckerDistance::minDistance(const std::vector<Eigen::Isometry3d>& T_root_links) {
  checker_.setLinkPoses(T_root_links);
  return checker_.minDistance().distance;
}

}  // namespace dualpick::planning
