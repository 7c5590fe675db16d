#include "commands/trajopt_protocols.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "dualpick/core/planning/costs.h"
#include "dualpick/core/planning/planner.h"
#include "dualpick/core/planning/stomp_new.h"
#include "dualpick_test_paths.h"

namespace dualpick::eval {
namespace {

constexpr int kSeeds = 5;
constexpr int kMinSolved = 4;

const kinematics::RobotModel& robot() {
  static const auto model = kinematics::RobotModel::fromUrdfFile(test::kRobotUrdf);
  return model;
}

TEST(TrajoptProtocols, EveryProblemIsWellPosedWithValidEnds) {
  for (const auto& protocol : trajoptProtocols()) {
    const ProtocolSetup setup = protocol.setup(robot());
    ASSERT_FALSE(setup.problems.empty()) << protocol.name;
    for (const auto& [name, problem] : setup.problems) {
      ASSERT_TRUE(planning::validateProblem(problem).ok()) << protocol.name << "/" << name;
      planning::DualArmCosts costs(problem);
      EXPECT_EQ(costs.configuration(problem.start).violations, planning::kViolationNone) << protocol.name << "/" << name;
      EXPECT_EQ(costs.configuration(problem.goal).violations, planning::kViolationNone) << protocol.name << "/" << name;
    }
  }
}

TEST(TrajoptProtocols, TheNewProtocolsStraightLinesAreInvalid) {
  const planning::PlanningOptions o;
  for (const char* name : {"reach_cloud", "turn", "shelf"}) {
    const ProtocolSetup setup = trajoptProtocol(name).setup(robot());
    const planning::DualArmProblem& p = setup.problems.front().problem;
    planning::DualArmCosts costs(p);
    EXPECT_FALSE(planning::checkPath(costs, {p.start, p.goal}, o).valid) << name;
  }
}

TEST(TrajoptProtocols, ReachAroundTheCanIsSolvedFromMostSeeds) {
  const ProtocolSetup setup = trajoptProtocol("reach_cloud").setup(robot());
  const planning::DualArmProblem& p = setup.problems.front().problem;
  planning::DualArmCosts costs(p);
  int solved = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    planning::PlanningOptions common;
    common.seed = static_cast<unsigned>(seed);
    const planning::PlanResult r = planning::solveStompNew(p, common, {}, {});
    if (!r.valid()) continue;
    ++solved;
    EXPECT_TRUE(planning::checkPath(costs, r.keyframes, common).valid) << seed;
  }
  EXPECT_GE(solved, kMinSolved);
}

TEST(TrajoptProtocols, UnknownNamesAreRefusedWithTheKnownOnes) {
  try {
    trajoptProtocol("carry");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reach_cloud"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::eval
