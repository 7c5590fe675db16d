// Tests of --shard I/N parsing and the round-robin split.
#include "run/shard.h"

#include <gtest/gtest.h>

namespace dualpick::eval {
namespace {

TEST(ShardTest, ParsesZeroBasedIndices) {
  const Shard s = parseShard("7/8");
  EXPECT_EQ(s.index, 7);
  EXPECT_EQ(s.count, 8);
  EXPECT_EQ(parseShard("0/1").count, 1);
}

TEST(ShardTest, MalformedValuesAreNamed) {
  for (const char* bad : {"8/8", "-1/8", "a/b", "3", "1/0", " 1/2", "1/2/3", "", "/4", "0/"}) {
    try {
      parseShard(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(ShardTest, EveryTrialIsInExactlyOneShardAndShardsAreBalanced) {
  constexpr int kTrials = 103, kShards = 8;
  std::vector<int> per(kShards, 0);
  for (int t = 0; t < kTrials; ++t) {
    int owners = 0;
    for (int s = 0; s < kShards; ++s)
      if (inShard(t, s, kShards)) ++owners, ++per[s];
    EXPECT_EQ(owners, 1) << "trial " << t;
  }
  for (const int n : per) EXPECT_LE(std::abs(n - kTrials / kShards), 1);
  EXPECT_THROW(inShard(0, 8, 8), std::invalid_argument);
}

}  // namespace
}  // namespace dualpick::eval
