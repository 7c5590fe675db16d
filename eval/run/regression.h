// Success-rate regression between two summary.json files (`dualpick regress`): a one-sided
// Fisher exact test per scenario and instance, for success and functional success. Pure functions.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dualpick::eval {

// One-sided Fisher exact test of "the new rate is lower than the baseline's": the probability,
// given both margins, of the new batch having k_new or fewer of the k_base + k_new successes
// (hypergeometric lower tail). Exact at the small counts of a CI run, where the normal
// approximation of a z-test is poor; conservative. 1 when either batch is empty.
double fisherOneSidedLower(int k_base, int n_base, int k_new, int n_new);

enum class Verdict { kOk, kDrop, kNoData };

struct RegressionRow {
  std::string scope;   // "overall" or the instance name
  std::string metric;  // "success" or "functional"
  int base_k = 0, base_n = 0, new_k = 0, new_n = 0;
  double p_value = 1.0;
  Verdict verdict = Verdict::kNoData;
};

struct RegressionResult {
  std::string scenario;
  double confidence = 0.95;
  std::vector<RegressionRow> rows;
  std::vector<std::string> notes;  // instances in only one of the files
  bool drop() const;
};

// Reads a summary.json; throws std::invalid_argument naming the path when it is missing or not JSON.
nlohmann::json loadSummary(const std::string& path);

// Compares overall and every instance present in both. Counts come from "successes" /
// "functional_successes" (or rate x trials when only the rates are there). A row is a drop when
// p < 1 - confidence. Throws std::invalid_argument naming the file and field on bad input
// (missing or mistyped fields, other scenarios, confidence outside (0, 1)).
RegressionResult compareSummaries(const nlohmann::json& baseline, const std::string& baseline_name,
                                  const nlohmann::json& candidate, const std::string& candidate_name,
                                  double confidence);

// The table people read: scope, metric, baseline k/n, new k/n, p-value, verdict.
std::string formatRegression(const RegressionResult& result);

}  // namespace dualpick::eval
