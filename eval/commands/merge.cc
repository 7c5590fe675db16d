// dualpick merge DIR... --out DIR: joins the shards of a batch (`run --shard I/N`) into one
// trials.jsonl, summary.json and report.md, as if the batch had run in one go.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "commands/commands.h"
#include "run/batch.h"

namespace dualpick::eval {

Runner setupMerge(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  app.add_option("dirs", *dirs, "Shard directories, each with a trials.jsonl")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", *out, "Output directory (trials.jsonl, summary.json, report.md, plots)")->required();
  app.footer(
      "Refuses a trial index found in two shards (naming both directories) and shards of different scenarios. "
      "The merged summary is the one a single run over all the trials writes.");
  return [=]() {
    namespace fs = std::filesystem;
    std::error_code ec;
    for (const auto& d : *dirs)
      if (fs::exists(*out, ec) && fs::equivalent(d, *out, ec))
        throw std::invalid_argument("merge: --out '" + *out + "' is one of the shards; choose a new directory");
    const Batch batch = mergeBatches(*dirs);
    writeBatchResults(*out, batch, true);
    spdlog::info("merged {} trials of '{}' from {} directories into {}", batch.records.size(), batch.scenario,
                 dirs->size(), *out);
    return 0;
  };
}

}  // namespace dualpick::eval
