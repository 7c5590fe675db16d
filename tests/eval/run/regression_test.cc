// Tests of the success-rate regression: the one-sided Fisher test's values, verdicts on clear
// and small-sample drops, and bad summaries named by file and field.
#include "run/regression.h"

#include <gtest/gtest.h>

#include <functional>

#include "run/summary.h"
#include "synthetic_trials.h"

namespace dualpick::eval {
namespace {

using nlohmann::json;
constexpr double kTol = 1e-9;
constexpr double kConfidence = 0.95;

json counts(int k, int n, const std::string& instance = "can_1") {
  json s = {{"scenario", "watering_can_sim"}, {"trials", n}, {"successes", k}, {"functional_successes", k}};
  s["per_instance"][instance] = {{"trials", n}, {"successes", k}, {"functional_successes", k}};
  return s;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(RegressionTest, FisherLowerTailMatchesHandComputedValues) {
  EXPECT_NEAR(fisherOneSidedLower(2, 2, 1, 2), 0.5, kTol);          // C(3,1)C(1,1)/C(4,2)
  EXPECT_NEAR(fisherOneSidedLower(1, 1, 0, 1), 0.5, kTol);
  EXPECT_NEAR(fisherOneSidedLower(3, 3, 0, 3), 1.0 / 20.0, kTol);   // 1/C(6,3)
  EXPECT_NEAR(fisherOneSidedLower(5, 10, 10, 10), 1.0, kTol);       // an improvement
  EXPECT_NEAR(fisherOneSidedLower(0, 0, 0, 5), 1.0, kTol);
  EXPECT_LT(fisherOneSidedLower(48, 50, 30, 50), 1e-4);
}

TEST(RegressionTest, VerdictsOnClearSmallAndNoDrops) {
  const auto clear = compareSummaries(counts(48, 50), "base", counts(30, 50), "new", kConfidence);
  EXPECT_TRUE(clear.drop());
  EXPECT_EQ(clear.rows.size(), 4u);  // overall and can_1, success and functional
  EXPECT_FALSE(compareSummaries(counts(40, 50), "base", counts(40, 50), "new", kConfidence).drop());
  EXPECT_FALSE(compareSummaries(counts(2, 2), "base", counts(1, 2), "new", kConfidence).drop());
  EXPECT_FALSE(compareSummaries(counts(30, 50), "base", counts(48, 50), "new", kConfidence).drop());
  const std::string table = formatRegression(clear);
  EXPECT_NE(table.find("48/50"), std::string::npos) << table;
  EXPECT_NE(table.find("DROP"), std::string::npos) << table;
}

TEST(RegressionTest, InstancesInOneFileOnlyAreNotedNotCompared) {
  const auto r = compareSummaries(counts(5, 5, "a"), "base", counts(5, 5, "b"), "new", kConfidence);
  EXPECT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.notes.size(), 2u);
}

TEST(RegressionTest, WorksOnRealSummariesAndRateOnlyFiles) {
  const auto records = test::syntheticTrials({0.8, 0.9}, 3, 5);
  const json s = summarise("watering_can_sim", records);
  EXPECT_FALSE(compareSummaries(s, "a", s, "b", kConfidence).drop());
  json rates = {{"scenario", "watering_can_sim"}, {"trials", 4}, {"success_rate", 0.75},
                {"functional_success_rate", 0.25}, {"per_instance", json::object()}};
  const auto r = compareSummaries(rates, "a", rates, "b", kConfidence);
  EXPECT_EQ(r.rows[0].base_k, 3);
  EXPECT_EQ(r.rows[1].base_k, 1);
}

TEST(RegressionTest, BadInputNamesFileAndField) {
  json bad = counts(5, 5);
  bad["per_instance"]["can_1"].erase("trials");
  std::string m = messageOf([&] { compareSummaries(counts(5, 5), "base.json", bad, "new.json", kConfidence); });
  EXPECT_NE(m.find("new.json: field 'per_instance.can_1.trials'"), std::string::npos) << m;
  bad = counts(5, 5);
  bad["successes"] = 7;
  m = messageOf([&] { compareSummaries(bad, "base.json", counts(5, 5), "new.json", kConfidence); });
  EXPECT_NE(m.find("base.json: field 'successes'"), std::string::npos) << m;
  bad = counts(5, 5);
  bad["scenario"] = "other";
  m = messageOf([&] { compareSummaries(counts(5, 5), "base.json", bad, "new.json", kConfidence); });
  EXPECT_NE(m.find("new.json: field 'scenario'"), std::string::npos) << m;
  EXPECT_THROW(compareSummaries(counts(5, 5), "a", counts(5, 5), "b", 1.5), std::invalid_argument);
  m = messageOf([] { loadSummary("/nonexistent/summary.json"); });
  EXPECT_NE(m.find("/nonexistent/summary.json"), std::string::npos);
}

}  // namespace
}  // namespace dualpick::eval
