// Tests of report.md: the Table 2 and Table 3 layouts, failures per stage, and the plots it links.
#include "run/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "run/summary.h"
#include "synthetic_trials.h"

namespace dualpick::eval {
namespace {

namespace fs = std::filesystem;

TEST(ReportTest, MarkdownHasBothTablesAndFailures) {
  const auto records = test::syntheticTrials({0.75, 1.0, 0.0}, 3, 4);
  const auto summary = summarise("watering_can_sim", records);
  const std::string md = reportMarkdown("watering_can_sim", records, summary);
  EXPECT_NE(md.find("| instance | yaw +0.25 | yaw +0.00 | yaw -0.25 | success rate of attempts |"), std::string::npos);
  EXPECT_NE(md.find("| watering_can_test_01 | 1 | 1 | 1 | 100 % (3/3) | 3/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| watering_can_test_02 | - (3) | - (3) | - (3) | 0 % (0/9) | 0/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| component | time (s), mean ± std | n | success rate |"), std::string::npos);
  EXPECT_NE(md.find("| pipeline | "), std::string::npos);
  EXPECT_NE(md.find("## Failures per stage"), std::string::npos);
  EXPECT_NE(md.find("synthetic failure at"), std::string::npos);
  EXPECT_NE(md.find("](success_per_instance.png)"), std::string::npos);
  EXPECT_NE(md.find("](runtime_per_component.png)"), std::string::npos);
}

// Planning batches (task plan) get the seed's Table I per problem instead of Table 2.
TEST(ReportTest, PlanningBatchHasTableI) {
  std::vector<TrialRecord> records;
  const double times[] = {1.0, 3.0, 2.0, 2.0};
  for (int k = 0; k < 4; ++k) {
    TrialRecord r;
    r.trial = k;
    r.scenario = "closure_table1";
    r.category = "plan:table1";
    r.instance = k % 2 == 0 ? "closure" : "free";
    r.success = k != 2;  // one closure run fails
    r.failed_stage = r.success ? "" : "trajectory";
    r.reason = r.success ? "" : "trajectory: timeout";
    r.stages["trajectory"] = StageResult{r.success, times[k]};
    r.times_s = {{"trajectory", times[k]}, {"pipeline", times[k]}};
    r.extra["max_closure_translation_m"] = 0.001 * (k + 1);
    records.push_back(r);
  }
  const std::string md = reportMarkdown("closure_table1", records, summarise("closure_table1", records));
  EXPECT_NE(md.find("(Table I)"), std::string::npos) << md;
  EXPECT_EQ(md.find("(Table 2)"), std::string::npos) << md;
  // closure: trials 0 (1 s, ok) and 2 (2 s, failed); free: trials 1 and 3 (3 s and 2 s, both ok).
  EXPECT_NE(md.find("| closure | 1/2 (50 %) | 1.500 ± 0.500 | 1.500 | 1.0e-03 / 0.0e+00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| free | 2/2 (100 %) | 2.500 ± 0.500 | 2.500 | 4.0e-03 / 0.0e+00 |"), std::string::npos) << md;
}

TEST(ReportTest, WritesTheMarkdownAndBothPlots) {
  const fs::path dir = fs::temp_directory_path() / ("dualpick_report_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto records = test::syntheticTrials({0.5, 0.9}, 4, 8);
  writeReport(dir.string(), "watering_can_sim", records, summarise("watering_can_sim", records));
  for (const char* f : {"report.md", "success_per_instance.png", "runtime_per_component.png"})
    EXPECT_GT(fs::file_size(dir / f), 100u) << f;
  fs::remove_all(dir);
}

// Trials at several places on the table get a success map: a square per trial at its place,
// green for a functional success, red for a failure; trials at one place get none.
TEST(ReportTest, SuccessMapShowsEachPlacement) {
  auto records = test::syntheticTrials({1.0, 0.0}, 1, 2);
  ASSERT_EQ(records.size(), 6u);  // two instances (always / never successful) at three yaws
  EXPECT_FALSE(hasPlacementMap(records));
  for (auto& r : records) r.extra["placement"] = {{"x", 0.9}, {"y", 0.0}, {"yaw", 0.0}};
  EXPECT_FALSE(hasPlacementMap(records)) << "one place is no map";
  for (std::size_t k = 0; k < records.size(); ++k)
    records[k].extra["placement"] = {{"x", 0.9 + 0.02 * k}, {"y", 0.2 - 0.05 * k}, {"yaw", 1.0}};
  ASSERT_TRUE(hasPlacementMap(records));
  const Canvas map = successMap(records, "test");
  const auto count = [&](Rgb colour) {
    int n = 0;
    for (int y = 0; y < map.height(); ++y)
      for (int x = 0; x < map.width(); ++x) n += map.at(x, y) == colour;
    return n;
  };
  const Rgb green{40, 160, 60}, light{150, 210, 120}, red{210, 50, 50};
  int ok = 0, failed = 0;
  for (const auto& r : records) (r.success ? ok : failed) += 1;
  EXPECT_EQ(count(green) + count(light) > 0, ok > 0);
  EXPECT_EQ(count(red) > 0, failed > 0);
  const std::string md = reportMarkdown("watering_can_sim", records, summarise("watering_can_sim", records));
  EXPECT_NE(md.find("](success_map.png)"), std::string::npos);
}

}  // namespace
}  // namespace dualpick::eval
