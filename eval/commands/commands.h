// The subcommands of the dualpick program. Each registers its options on a CLI11 app and
// returns the function that runs it (exit code).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace dualpick::eval {

using Runner = std::function<int()>;

struct Command {
  const char* name;
  const char* help;
  // Adds the command's options to `app`; the returned runner uses them.
  Runner (*setup)(CLI::App& app);
};

Runner setupDemo(CLI::App& app);
Runner setupBench(CLI::App& app);
Runner setupModel(CLI::App& app);
Runner setupObjects(CLI::App& app);
Runner setupTrain(CLI::App& app);
Runner setupRun(CLI::App& app);
Runner setupVideo(CLI::App& app);
Runner setupMerge(CLI::App& app);
Runner setupRegress(CLI::App& app);
Runner setupPerception(CLI::App& app);
Runner setupReport(CLI::App& app);
Runner setupRegister(CLI::App& app);

// The registry: names come from here, nowhere else.
inline const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"run", "Run a scenario's pick trials (scenarios/*.yaml); write DIR/trials.jsonl", &setupRun},
      {"video", "Film one trial of a scenario (the trial of dualpick run's numbering) to an mp4", &setupVideo},
      {"demo", "Load the robot, render a Kinect frame, run a dual-arm motion; write PNGs, an mp4 and JSON",
       &setupDemo},
      {"bench", "Benchmarks (sim)", &setupBench},
      {"model", "Model tools: write the generated MJCF", &setupModel},
      {"objects", "Object categories: generate families, import real meshes, list", &setupObjects},
      {"train", "Training: category shape spaces (CPD, PCA-EM, grasp knowledge)", &setupTrain},
      {"merge", "Merge the shard directories of a batch (run --shard I/N) into one result directory", &setupMerge},
      {"regress", "Compare two summary.json: one-sided test for a success-rate drop (exit 1 on a drop)",
       &setupRegress},
      {"register", "Register one point cloud of an object: its latent shape, pose, reconstruction and control poses",
       &setupRegister},
      {"perception", "Perception data: synthetic labelled scenes for the segmentation network", &setupPerception},
      {"report", "The READMEs' results tables, made from the committed result files (results/)", &setupReport},
  };
  return list;
}

}  // namespace dualpick::eval
