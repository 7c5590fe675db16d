// The `table1` problem of DESIGN.md (both hands 0.40 m apart in front of the chest, palms
// facing, lifted 0.30 m), shared by the planning tests.
#pragma once

#include <Eigen/Core>

#include "dualpick/core/planning/problem.h"

namespace dualpick::test {

inline planning::DualArmProblem table1Problem(const kinematics::RobotModel& model, bool closure) {
  planning::DualArmProblem p;
  p.model = &model;
  p.start.resize(14);
  p.goal.resize(14);
  p.start << -0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485, 0.0841, 0.6598, 0.0445, 1.7198, -0.5771,
      -0.6331, 1.1797;
  p.goal << -0.9931, -1.3829, 0.5018, -1.9095, -0.3108, 1.2286, -1.0901, -0.7034, 1.9506, 0.8905, 1.8602, 0.3885,
      -0.9870, 1.5166;
  p.fixed_q = model.zeroConfiguration();
  p.closure = closure;
  return p;
}

}  // namespace dualpick::test
