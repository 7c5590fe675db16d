// Tests of the trial record (JSON both ways, errors naming file, line and field), reading
// trials.jsonl (truncated last line) and the append-only TrialLog with --resume.
#include "run/trial_record.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "synthetic_trials.h"

namespace dualpick::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class TrialRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dualpick_trial_record_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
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

TrialRecord sample() { return test::syntheticTrials({0.5}, 3, 7).front(); }

TEST_F(TrialRecordTest, JsonRoundTripKeepsEveryFieldAndUnknownOnes) {
  TrialRecord r = sample();
  r.extra["added_later"] = 42;
  r.stages.begin()->second.extra["iterations"] = 12;
  const json j = toJson(r);
  const TrialRecord back = trialFromJson(j, "here");
  EXPECT_EQ(toJson(back), j);
  EXPECT_EQ(back.instance, r.instance);
  EXPECT_EQ(back.extra["added_later"], 42);
}

TEST_F(TrialRecordTest, NanIsWrittenAsNullAndReadBack) {
  TrialRecord r = sample();
  r.lift_height_m = std::nan("");
  const json j = json::parse(toJson(r).dump());
  EXPECT_TRUE(j["lift_height_m"].is_null());
  EXPECT_TRUE(std::isnan(trialFromJson(j, "here").lift_height_m));
}

TEST_F(TrialRecordTest, BadFieldsAreNamedWithWhere) {
  json j = toJson(sample());
  j.erase("yaw");
  EXPECT_NE(messageOf([&] { trialFromJson(j, "f.jsonl:3"); }).find("f.jsonl:3: field 'yaw': missing"), std::string::npos);
  j = toJson(sample());
  j["attempt"] = "one";
  EXPECT_NE(messageOf([&] { trialFromJson(j, "w"); }).find("field 'attempt'"), std::string::npos);
  j = toJson(sample());
  j["stages"]["telepathy"] = {{"ok", true}, {"time_s", 0.1}};
  EXPECT_NE(messageOf([&] { trialFromJson(j, "w"); }).find("stages.telepathy"), std::string::npos);
  j = toJson(sample());
  j["stages"]["segmentation"].erase("ok");
  EXPECT_NE(messageOf([&] { trialFromJson(j, "w"); }).find("stages.segmentation.ok"), std::string::npos);
  j = toJson(sample());
  j["success"] = true;
  j["failed_stage"] = "lift";
  EXPECT_NE(messageOf([&] { trialFromJson(j, "w"); }).find("field 'failed_stage'"), std::string::npos);
}

TEST_F(TrialRecordTest, TruncatedLastLineIsIgnoredAndAnyOtherBadLineNamed) {
  const auto records = test::syntheticTrials({0.5, 0.5}, 2, 3);
  ASSERT_GE(records.size(), 3u);
  const std::string l0 = toJson(records[0]).dump(), l1 = toJson(records[1]).dump();
  write("cut.jsonl", l0 + "\n" + l1 + "\n" + l1.substr(0, l1.size() / 2));
  const TrialFile f = readTrials(path("cut.jsonl"));
  EXPECT_TRUE(f.truncated_tail);
  EXPECT_EQ(f.records.size(), 2u);
  EXPECT_EQ(f.valid_bytes, l0.size() + l1.size() + 2);

  write("middle.jsonl", l0 + "\n" + l1.substr(0, 10) + "\n" + l1 + "\n");
  EXPECT_NE(messageOf([&] { readTrials(path("middle.jsonl")); }).find(path("middle.jsonl") + ":2"), std::string::npos);
  write("blank.jsonl", l0 + "\n\n" + l1 + "\n");
  EXPECT_NE(messageOf([&] { readTrials(path("blank.jsonl")); }).find(path("blank.jsonl") + ":2"), std::string::npos);
  // A complete last line with a bad field is damage, not a crash: an error.
  write("field.jsonl", l0 + "\n{\"trial\": 1}");
  EXPECT_NE(messageOf([&] { readTrials(path("field.jsonl")); }).find(":2: field 'seed'"), std::string::npos);
  EXPECT_NE(messageOf([&] { readTrials(path("absent.jsonl")); }).find(path("absent.jsonl")), std::string::npos);
}

TEST_F(TrialRecordTest, LogAppendsResumesAndCutsATruncatedTail) {
  const auto records = test::syntheticTrials({0.3, 0.6}, 3, 11);
  ASSERT_GE(records.size(), 5u);
  const std::string p = path("trials.jsonl");
  {
    TrialLog log;
    log.open(p, false);
    for (int i = 0; i < 3; ++i) log.append(records[i]);
  }
  EXPECT_THROW(TrialLog().open(p, false), std::runtime_error);  // never overwrite a batch
  std::ofstream(p, std::ios::app) << toJson(records[3]).dump().substr(0, 25);  // a crash mid-write
  {
    TrialLog log;
    log.open(p, true);
    EXPECT_EQ(log.done(), (std::set<int>{0, 1, 2}));
    log.append(records[3]);
    log.append(records[4]);
  }
  const TrialFile f = readTrials(p);
  EXPECT_FALSE(f.truncated_tail);
  ASSERT_EQ(f.records.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(toJson(f.records[i]), toJson(records[i]));
}

TEST_F(TrialRecordTest, ConcurrentAppendsGiveWholeLines) {  // run --jobs J
  constexpr int kThreads = 4, kEach = 50;
  const TrialRecord base = sample();
  TrialLog log;
  log.open(path("trials.jsonl"), false);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        TrialRecord r = base;
        r.trial = t * kEach + i;
        log.append(r);
      }
    });
  for (auto& th : threads) th.join();
  log.close();
  const TrialFile f = readTrials(path("trials.jsonl"));
  EXPECT_EQ(doneTrials(f.records).size(), static_cast<std::size_t>(kThreads * kEach));
}

TEST_F(TrialRecordTest, ResumeAfterALineCutJustBeforeItsNewline) {
  const auto records = test::syntheticTrials({0.3}, 3, 5);
  const std::string p = path("trials.jsonl");
  write("trials.jsonl", toJson(records[0]).dump());
  TrialLog log;
  log.open(p, true);
  log.append(records[1]);
  log.close();
  EXPECT_EQ(readTrials(p).records.size(), 2u);
}

}  // namespace
}  // namespace dualpick::eval
