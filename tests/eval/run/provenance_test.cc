#include "run/provenance.h"

#include <gtest/gtest.h>

#include <regex>

namespace dualpick::eval {
namespace {

TEST(Provenance, NamesTheCommandLineTheCommitAndAUtcDate) {
  const char* argv[] = {"/somewhere/build/eval/dualpick", "bench", "sim", "--json", "out dir/x.json", "it's"};
  recordCommandLine(6, argv);
  const Provenance p = provenance();
  EXPECT_EQ(p.command, "dualpick bench sim --json 'out dir/x.json' 'it'\\''s'");
  EXPECT_FALSE(p.commit.empty());
  EXPECT_EQ(p.commit, buildCommit());
  EXPECT_TRUE(std::regex_match(p.date, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << p.date;
}

TEST(Provenance, StampedAddsItAndRoundTrips) {
  const nlohmann::json s = stamped({{"value", 3}});
  EXPECT_EQ(s["value"], 3);
  const Provenance p = provenanceFromJson(s["provenance"], "x.json");
  EXPECT_EQ(p.commit, buildCommit());
  EXPECT_THROW(stamped(nlohmann::json::array()), std::logic_error);
}

TEST(Provenance, AMissingFieldIsNamed) {
  try {
    provenanceFromJson({{"command", "dualpick run"}, {"date", "2026-12-24T00:00:00Z"}}, "results/x.json");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("results/x.json: provenance.commit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::eval
