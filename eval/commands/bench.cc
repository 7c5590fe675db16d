// dualpick bench: the benchmarks, one registry entry each (names come from the entries).
#include <map>

#include "commands/commands.h"

namespace dualpick::eval {

Runner setupBenchSim(CLI::App& app);
Runner setupBenchIk(CLI::App& app);
Runner setupBenchTrajopt(CLI::App& app);
Runner setupBenchGraspTransfer(CLI::App& app);
Runner setupBenchPerception(CLI::App& app);
Runner setupBenchGraspExecution(CLI::App& app);
Runner setupBenchCollision(CLI::App& app);
Runner setupBenchGraspSampling(CLI::App& app);
Runner setupBenchRalTable1(CLI::App& app);
Runner setupBenchReach(CLI::App& app);
Runner setupBenchAutoFrame(CLI::App& app);

namespace {

struct Benchmark {
  const char* name;
  const char* help;
  Runner (*setup)(CLI::App& app);
};

const std::vector<Benchmark>& benchmarks() {
  static const std::vector<Benchmark> list = {
      {"sim", "Physics steps/s, real-time factor, Kinect frame time, contacts/step (vs the auto-converted 2018 URDF)",
       &setupBenchSim},
      {"ik", "IK success rate and time per solve on random reachable poses, ours vs KDL ChainIkSolverPos_NR_JL",
       &setupBenchIk},
      {"trajopt", "Dual-arm trajectory optimisation protocols (table1, reach, bar), every planner: validity and runtime",
       &setupBenchTrajopt},
      {"grasp-transfer", "Shape-space registration and grasp transfer (RA-L protocol) vs a CPD-only baseline",
       &setupBenchGraspTransfer},
      {"perception", "Segmentation IoU, detection rate, pose error and times on held-out scenes (test split)",
       &setupBenchPerception},
      {"grasp-execution", "Approach, closing, closure lift and hold from the pre-grasps: true vs transferred control poses",
       &setupBenchGraspExecution},
      {"collision", "The planner's distance query (CollisionChecker) vs FCL's broad phase on reach configurations",
       &setupBenchCollision},
      {"grasp-sampling", "Motions sampled around each instance's grasp (RA-L III-D) run in the floating hand: "
                         "collided / held / functional",
       &setupBenchGraspSampling},
      {"ral-table1", "RA-L 2018 Table I: leave-two-out, full and partial views, floating SVH; learned grasps vs the "
                     "canonical motion moved without learning",
       &setupBenchRalTable1},
      {"reach", "Where on the table the robot can work: collision-free IK of the true grasps over a grid of placements "
                "(x, y, yaw), with and without turns about the bars; optionally executed",
       &setupBenchReach},
      {"auto-frame", "A mesh's up and forward axes (and unit) found against the shape space, on each instance turned to a "
                     "seeded axis-aligned frame; vs the same search with the rigid mean shape",
       &setupBenchAutoFrame},
  };
  return list;
}

}  // namespace

Runner setupBench(CLI::App& app) {
  app.require_subcommand(1);
  auto runners = std::make_shared<std::map<CLI::App*, Runner>>();
  for (const auto& b : benchmarks()) {
    CLI::App* sub = app.add_subcommand(b.name, b.help);
    (*runners)[sub] = b.setup(*sub);
  }
  return [runners]() {
    for (const auto& [sub, run] : *runners)
      if (sub->parsed()) return run();
    return 1;
  };
}

}  // namespace dualpick::eval
