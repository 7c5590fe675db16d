#include "results/results_tables.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>
#include <nlohmann/json.hpp>

namespace dualpick::eval {
namespace {

namespace fs = std::filesystem;

// A results folder holding one pick batch's summary, in a fresh temporary directory.
class ResultsTablesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("results_tables_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "picks" / "cans");
    writeSummary(23, 24);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void writeSummary(int successes, int trials, bool with_provenance = true) {
    nlohmann::json s = {{"trials", trials},
                        {"success_rate", double(successes) / trials},
                        {"functional_success_rate", double(successes) / trials},
                        {"first_attempt_success_rate", 1.0},
                        {"speed", {{"realtime_factor_median", 11.5}, {"pipeline_s_median", 0.31}}}};
    if (with_provenance)
      s["provenance"] = {{"command", "dualpick run scenarios/cans.yaml"}, {"commit", "abc123"}, {"date", "2026-12-24T10:00:00Z"}};
    std::ofstream(dir_ / "picks" / "cans" / "summary.json") << s.dump();
  }
  std::string results() const { return dir_.string(); }

  fs::path dir_;
};

const std::string kText =
    "# Title\n\nBefore.\n<!-- results:picks -->\nstale table\n<!-- /results:picks -->\nAfter.\n";

TEST_F(ResultsTablesTest, FillsABlockFromTheResultsAndKeepsTheRest) {
  const std::string filled = fillResultsBlocks(kText, "README.md", results());
  EXPECT_EQ(filled.find("stale table"), std::string::npos);
  EXPECT_EQ(filled.rfind("# Title\n\nBefore.\n<!-- results:picks -->\n", 0), 0u);
  EXPECT_NE(filled.find("| `cans` | 23/24 (96 %) |"), std::string::npos) << filled;
  EXPECT_NE(filled.find("11.5x"), std::string::npos);
  EXPECT_NE(filled.find("- `results/picks/cans/summary.json`: `dualpick run scenarios/cans.yaml` (commit abc123, 2026-12-24)"),
            std::string::npos)
      << filled;
  EXPECT_NE(filled.find("<!-- /results:picks -->\nAfter.\n"), std::string::npos);
  // Filling again changes nothing: what the README check relies on.
  EXPECT_EQ(fillResultsBlocks(filled, "README.md", results()), filled);
}

TEST_F(ResultsTablesTest, ANewResultChangesTheTable) {
  const std::string before = fillResultsBlocks(kText, "README.md", results());
  writeSummary(12, 24);
  const std::string after = fillResultsBlocks(before, "README.md", results());
  EXPECT_NE(after, before);
  EXPECT_NE(after.find("12/24 (50 %)"), std::string::npos);
}

TEST_F(ResultsTablesTest, AResultWithoutProvenanceIsRefusedNamingTheFile) {
  writeSummary(23, 24, false);
  try {
    fillResultsBlocks(kText, "README.md", results());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("results/picks/cans/summary.json: field 'provenance' is missing"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ResultsTablesTest, AMissingResultFileIsNamed) {
  const std::string text = "<!-- results:trajopt -->\n<!-- /results:trajopt -->\n";
  try {
    fillResultsBlocks(text, "README.md", results());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("results/trajopt/table1.json: cannot read"), std::string::npos) << e.what();
  }
}

void expectRefused(const std::string& text, const std::string& needle) {
  try {
    resultsBlocks(text, "doc.md");
    ADD_FAILURE() << "no throw for: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ResultsBlocks, MalformedBlocksAreRefusedNamingFileAndLine) {
  expectRefused("a\n<!-- results:nosuch -->\n<!-- /results:nosuch -->\n", "doc.md:2: unknown results table 'nosuch'");
  expectRefused("<!-- results:picks -->\nx\n", "doc.md:1: results block 'picks' is never closed");
  expectRefused("x\n<!-- /results:picks -->\n", "doc.md:2:");
  expectRefused("<!-- results:picks -->\n<!-- results:trajopt -->\n", "doc.md:2: results block 'trajopt' opened inside");
  expectRefused("<!-- results:picks -->\n<!-- /results:trajopt -->\n", "doc.md:2:");
}

TEST(ResultsBlocks, ListsTheBlocksInOrderAndEveryTableHasAUniqueName) {
  EXPECT_EQ(resultsBlocks("<!-- results:trajopt -->\n<!-- /results:trajopt -->\ntext\n<!-- results:picks -->\n"
                          "<!-- /results:picks -->\n",
                          "doc.md"),
            (std::vector<std::string>{"trajopt", "picks"}));
  EXPECT_TRUE(resultsBlocks("no blocks\n", "doc.md").empty());
  std::set<std::string> names;
  for (const auto& t : resultsTables()) EXPECT_TRUE(names.insert(t.name).second) << t.name;
}

}  // namespace
}  // namespace dualpick::eval
