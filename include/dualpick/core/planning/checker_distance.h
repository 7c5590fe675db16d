// CheckerDistance: the obstacle cost's ObstacleDistance backed by a collision::CollisionChecker
// (self-collision and environment). Owns its checker; not thread-safe: one per thread.
#pragma once

#include "dualpick/core/collision/collision_checker.h"
#include "dualpick/core/planning/problem.h"

namespace dualpick::planning {

class CheckerDistance : public ObstacleDistance {
 public:
  explicit CheckerDistance(collision::CollisionChecker checker) : checker_(std::move(checker)) {}
  double minDistance(const std::vector<Eigen::Isometry3d>& T_root_links) override;
  collision::CollisionChecker& checker() { return checker_; }

 private:
  collision::CollisionChecker checker_;
};

}  // namespace dualpick::planning
