#include "dualpick/core/planning/checker_distance.h"

namespace dualpick::planning {

void CheckerDistance::linkDistances(const std::vector<Eigen::Isometry3d>& T_root_links, std::vector<double>& per_link) {
  checker_.setLinkPoses(T_root_links);
  checker_.linkDistances(per_link);
}

}  // namespace dualpick::planning
