// Tests of summarise(): counts, the attempts protocol (Table 2), components (Table 3), and
// determinism over the order of the records.
#include "run/summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "synthetic_trials.h"

namespace dualpick::eval {
namespace {

using nlohmann::json;
constexpr double kTol = 1e-12;
constexpr unsigned kSeed = 21;

TrialRecord trial(int index, const std::string& instance, int orientation, int attempt, bool success) {
  TrialRecord r;
  r.trial = index;
  r.scenario = "s";
  r.instance = instance;
  r.category = "c";
  r.orientation = orientation;
  r.yaw = orientation == 0 ? 0.25 : orientation == 1 ? 0.0 : -0.25;
  r.attempt = attempt;
  r.success = success;
  r.failed_stage = success ? "" : "grasp";
  r.stages["segmentation"] = {true, 0.1, json::object()};
  r.stages["cloud"] = {true, 0.1, json::object()};
  r.stages["pose"] = {true, 0.1, json::object()};
  r.stages["grasp"] = {success, 0.1, json::object()};
  if (success) r.stages["ik"] = {true, 0.1, json::object()};
  r.times_s["segmentation"] = 0.5 + 0.1 * index;
  return r;
}

TEST(SummaryTest, CountsAttemptsAndComponents) {
  // can A: yaw 0 fails twice then succeeds, yaw 1 succeeds at once; can B: yaw 0 fails once.
  const std::vector<TrialRecord> records = {trial(0, "A", 0, 1, false), trial(1, "A", 0, 2, false),
                                            trial(2, "A", 0, 3, true),  trial(3, "A", 1, 1, true),
                                            trial(4, "B", 0, 1, false)};
  const json s = summarise("s", records);
  EXPECT_EQ(s["trials"], 5);
  EXPECT_EQ(s["successes"], 2);
  EXPECT_NEAR(s["success_rate"].get<double>(), 0.4, kTol);
  EXPECT_NEAR(s["first_attempt_success_rate"].get<double>(), 1.0 / 3.0, kTol);
  EXPECT_EQ(s["failures"]["grasp"], 3);
  const json& a = s["per_instance"]["A"];
  EXPECT_EQ(a["trials"], 4);
  EXPECT_NEAR(a["success_rate"].get<double>(), 0.5, kTol);
  EXPECT_EQ(a["orientations"]["+0.25"]["attempts_until_success"], 3);
  EXPECT_EQ(a["orientations"]["+0.25"]["first_attempt_success"], false);
  EXPECT_EQ(a["orientations"]["+0.00"]["attempts_until_success"], 1);
  EXPECT_EQ(a["orientations"]["+0.00"]["first_attempt_success"], true);
  EXPECT_TRUE(s["per_instance"]["B"]["orientations"]["+0.25"]["attempts_until_success"].is_null());

  const json& seg = s["components"]["segmentation"];
  EXPECT_NEAR(seg["mean_s"].get<double>(), 0.7, kTol);
  EXPECT_NEAR(seg["std_s"].get<double>(), std::sqrt(0.025), kTol);  // sample std of 0.5 .. 0.9
  EXPECT_NEAR(seg["success_rate"].get<double>(), 1.0, kTol);
  EXPECT_EQ(s["components"]["grasp"]["reached"], 5);
  EXPECT_EQ(s["components"]["grasp"]["passed"], 2);
  EXPECT_EQ(s["components"]["trajectory"]["reached"], 0);
  EXPECT_NEAR(s["components"]["trajectory"]["success_rate"].get<double>(), 0.0, kTol);
  EXPECT_TRUE(s["components"]["trajectory"]["mean_s"].is_null());
  EXPECT_NEAR(s["components"]["pipeline"]["success_rate"].get<double>(), 0.4, kTol);
}

TEST(SummaryTest, IdenticalForAnyOrderOfTheSameRecords) {
  auto records = test::syntheticTrials({0.75, 1.0, 0.6}, 5, kSeed);
  const std::string reference = summarise("watering_can_sim", records).dump();
  std::mt19937 rng(kSeed);
  for (int k = 0; k < 5; ++k) {
    std::shuffle(records.begin(), records.end(), rng);
    EXPECT_EQ(summarise("watering_can_sim", records).dump(), reference);
  }
}

TEST(SummaryTest, RefusesDuplicatesAndOtherScenarios) {
  auto records = test::syntheticTrials({0.5}, 3, kSeed);
  EXPECT_THROW(summarise("other", records), std::invalid_argument);
  records.push_back(records.front());
  EXPECT_THROW(summarise("watering_can_sim", records), std::invalid_argument);
}

TEST(SummaryTest, EmptyBatchHasNullRates) {
  const json s = summarise("s", {});
  EXPECT_EQ(s["trials"], 0);
  EXPECT_TRUE(s["success_rate"].is_null());
  EXPECT_TRUE(s["components"]["pipeline"]["mean_s"].is_null());
}

TEST(SummaryTest, AnOrientationIsGroupedByIndexEvenWithNoisyYaws) {
  std::vector<TrialRecord> records = {trial(0, "A", 0, 1, false), trial(1, "A", 0, 2, true)};
  records[0].yaw = 0.27;
  records[1].yaw = 0.22;
  const json o = summarise("s", records)["per_instance"]["A"]["orientations"];
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o["+0.27"]["attempts"], 2);
  EXPECT_EQ(o["+0.27"]["attempts_until_success"], 2);
}

TEST(SummaryTest, SpeedIsSimulatedOverWallTimeOverTheTrialsThatSimulated) {
  std::vector<TrialRecord> rs;
  const double sim[] = {10.0, 20.0, 30.0, 0.0};  // the last one never simulated (a robot's trial)
  const double wall[] = {1.0, 4.0, 2.0, 5.0};
  for (int i = 0; i < 4; ++i) {
    rs.push_back(trial(i, "a", 0, i + 1, true));
    rs.back().sim_time_s = sim[i];
    rs.back().wall_s = wall[i];
    rs.back().times_s["pipeline"] = 0.1 * (i + 1);
  }
  const json speed = summarise("s", rs)["speed"];
  EXPECT_NEAR(speed["sim_s"].get<double>(), 60.0, kTol);
  EXPECT_NEAR(speed["wall_s"].get<double>(), 7.0, kTol);
  EXPECT_NEAR(speed["realtime_factor"].get<double>(), 60.0 / 7.0, kTol);
  EXPECT_NEAR(speed["realtime_factor_median"].get<double>(), 10.0, kTol);  // of 10, 5, 15
  EXPECT_NEAR(speed["pipeline_s_median"].get<double>(), 0.25, kTol);      // of all four
  const json none = summarise("s", {})["speed"];
  EXPECT_TRUE(none["realtime_factor"].is_null());
  EXPECT_TRUE(none["pipeline_s_median"].is_null());
}

TEST(SummaryTest, YawKeysHaveNoNegativeZero) {
  EXPECT_EQ(yawKey(-0.0), "+0.00");
  EXPECT_EQ(yawKey(-0.25), "-0.25");
  EXPECT_EQ(yawKey(0.25), "+0.25");
}

}  // namespace
}  // namespace dualpick::eval
