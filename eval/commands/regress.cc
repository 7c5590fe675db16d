// dualpick regress BASELINE NEW: did the success rates drop? A one-sided Fisher exact test per
// scenario and instance (success and functional success); exit 0 no drop, 1 drop, 2 bad input.
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>

#include "commands/commands.h"
#include "run/regression.h"

namespace dualpick::eval {

Runner setupRegress(CLI::App& app) {
  auto baseline = std::make_shared<std::string>();
  auto candidate = std::make_shared<std::string>();
  auto confidence = std::make_shared<double>(0.95);
  app.add_option("baseline", *baseline, "Baseline summary.json (e.g. results/<scenario>/summary.json)")->required();
  app.add_option("new", *candidate, "New summary.json")->required();
  app.add_option("--confidence", *confidence, "Confidence of the one-sided test: a drop is flagged when p < 1 - this")
      ->capture_default_str();
  app.footer(
      "Test: one-sided Fisher exact test (hypergeometric lower tail) that NEW's rate is below BASELINE's, for the "
      "overall rate and each instance in both files, for success and functional success. Exact rather than a "
      "z-test because CI batches are small, where the normal approximation is poor; a few trials are never "
      "enough to flag a drop (2/2 -> 1/2 gives p = 0.5).\n"
      "Exit: 0 no significant drop, 1 a significant drop, 2 bad input (the message names the file and field).");
  return [=]() {
    try {
      const RegressionResult r =
          compareSummaries(loadSummary(*baseline), *baseline, loadSummary(*candidate), *candidate, *confidence);
      std::cout << formatRegression(r);
      return r.drop() ? 1 : 0;
    } catch (const std::invalid_argument& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  };
}

}  // namespace dualpick::eval
