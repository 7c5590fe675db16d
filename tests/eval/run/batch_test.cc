// Tests of batch directories: merged shards give the summary of one run over all trials;
// overlapping shards and mixed scenarios are refused naming the directories.
#include "run/batch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "run/shard.h"
#include "run/summary.h"
#include "synthetic_trials.h"

namespace dualpick::eval {
namespace {

namespace fs = std::filesystem;
constexpr int kShards = 3;

class BatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dualpick_batch_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Writes records to DIR/trials.jsonl through the log `run` uses.
  std::string shard(const std::string& name, const std::vector<TrialRecord>& records) const {
    const fs::path d = dir_ / name;
    fs::create_directories(d);
    TrialLog log;
    log.open((d / "trials.jsonl").string(), false);
    for (const auto& r : records) log.append(r);
    return d.string();
  }
  fs::path dir_;
};

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST_F(BatchTest, MergedShardsGiveTheSummaryOfOneRun) {
  const auto all = test::syntheticTrials({0.75, 1.0, 0.6}, 4, 17);
  std::vector<std::string> dirs;
  for (int s = kShards - 1; s >= 0; --s) {  // any order of shards
    std::vector<TrialRecord> part;
    for (const auto& r : all)
      if (inShard(r.trial, s, kShards)) part.push_back(r);
    dirs.push_back(shard("shard_" + std::to_string(s), part));
  }
  const Batch merged = mergeBatches(dirs);
  EXPECT_EQ(merged.records.size(), all.size());
  const std::string out = (dir_ / "merged").string();
  writeBatchResults(out, merged, true);
  const std::string single = shard("single", all);
  writeBatchResults(single, readBatch(single), false);
  std::ifstream a(out + "/summary.json"), b(single + "/summary.json");
  // The same summary apart from the provenance, which names each write's date.
  nlohmann::json sa = nlohmann::json::parse(a), sb = nlohmann::json::parse(b);
  ASSERT_TRUE(sa.contains("provenance"));
  ASSERT_TRUE(sb.contains("provenance"));
  sa.erase("provenance");
  sb.erase("provenance");
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(sa, summarise("watering_can_sim", all));
  // The merged trials.jsonl is the whole batch, in trial order.
  const auto back = readTrials(out + "/trials.jsonl").records;
  ASSERT_EQ(back.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(toJson(back[i]), toJson(all[i]));
  EXPECT_TRUE(fs::exists(out + "/report.md"));
}

TEST_F(BatchTest, OverlappingShardsAreNamed) {
  const auto all = test::syntheticTrials({0.5, 0.5}, 3, 2);
  const std::string a = shard("a", {all[0], all[1]}), b = shard("b", {all[1], all[2]});
  const std::string m = messageOf([&] { mergeBatches({a, b}); });
  EXPECT_NE(m.find("trial 1"), std::string::npos) << m;
  EXPECT_NE(m.find(a), std::string::npos) << m;
  EXPECT_NE(m.find(b), std::string::npos) << m;
}

TEST_F(BatchTest, OtherScenariosAndEmptyShardsAreRefused) {
  const std::string a = shard("a", test::syntheticTrials({0.5}, 1, 2, "one"));
  auto other = test::syntheticTrials({0.5}, 1, 2, "two");
  for (auto& r : other) r.trial += 100;
  const std::string b = shard("b", other);
  const std::string m = messageOf([&] { mergeBatches({a, b}); });
  EXPECT_NE(m.find(a), std::string::npos) << m;
  EXPECT_NE(m.find("'two'"), std::string::npos) << m;
  const std::string e = shard("empty", {});
  EXPECT_NE(messageOf([&] { readBatch(e); }).find("no trials"), std::string::npos);
}

}  // namespace
}  // namespace dualpick::eval
