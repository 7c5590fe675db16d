// The dual-arm trajectory-optimisation protocols of the seed, shared by `bench trajopt` and the
// scenarios of task "plan" (dualpick run): table1 (lift of both hands with and without the
// closure constraint, the seed's Fig. 5 and Table I), reach (from below the table, Fig. 7) and bar
// (a bar on both wrists lifted with closure and palms kept down, Fig. 6); and problems whose
// straight line is invalid: reach_cloud (reach round a watering can's points, as the pick's
// planner sees the object), turn (a held object turned about the vertical) and shelf (lifted into
// a shelf's opening), the last two with closure, all with the table. The registry below is the
// only list of their names.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/robot_model.h"
#include "dualpick/core/planning/problem.h"

namespace dualpick::eval {

struct NamedProblem {
  std::string name;  // e.g. "closure" / "free" (the rows of the seed's Table I)
  planning::DualArmProblem problem;
};

// The problems of a protocol; they point at `obstacles` (kept alive with them).
struct ProtocolSetup {
  std::vector<NamedProblem> problems;
  std::shared_ptr<planning::ObstacleDistance> obstacles;
};

struct TrajoptProtocol {
  const char* name;
  const char* description;
  ProtocolSetup (*setup)(const kinematics::RobotModel& model);
};

const std::vector<TrajoptProtocol>& trajoptProtocols();
// Throws std::invalid_argument naming `name` and listing the protocols.
const TrajoptProtocol& trajoptProtocol(const std::string& name);

}  // namespace dualpick::eval
