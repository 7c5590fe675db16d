#include "commands/distractors.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <set>
#include <stdexcept>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/primitives.h"

namespace dualpick::eval {
namespace {

constexpr int kSeeds = 40;
constexpr double kGap = 1e-9;  // m: rounding only

// A footprint's centre on the table when its object stands at `p`.
Eigen::Vector2d centre(const objects::Footprint& f, const Placement& p) {
  return Eigen::Vector2d(p.x, p.y) + Eigen::Rotation2Dd(p.yaw) * f.centre;
}

class DistractorsTest : public ::testing::Test {
 protected:
  DistractorsTest() : target_(objects::category("watering_can").generate({}, objects::Split::kTest, 0)) {
    scenario_.category = "watering_can";
    scenario_.distractors = DistractorOptions{};
    scenario_.distractors->kinds = {"box", "cylinder", "drill"};
  }
  std::vector<Distractor> draw(unsigned seed) const {
    return distractorsOf(scenario_, target_, place_, table_, seed, "clutter.yaml");
  }
  Scenario scenario_;
  objects::ObjectInstance target_;
  Placement place_{0.85, 0.05, 1.5};
  sim::TableOptions table_;
};

TEST_F(DistractorsTest, NoneWithoutTheKey) {
  scenario_.distractors.reset();
  EXPECT_TRUE(draw(1).empty());
}

TEST_F(DistractorsTest, EveryDistractorStandsOnTheTableClearOfTheOthers) {
  const DistractorOptions& o = *scenario_.distractors;
  std::set<std::string> kinds;
  std::set<std::size_t> counts;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const std::vector<Distractor> ds = draw(seed);
    counts.insert(ds.size());
    ASSERT_GE(static_cast<int>(ds.size()), o.count[0]);
    ASSERT_LE(static_cast<int>(ds.size()), o.count[1]);
    const objects::Footprint target = objects::footprintOf(target_);
    const Eigen::Vector2d target_centre = centre(target, place_);
    for (std::size_t i = 0; i < ds.size(); ++i) {
      const objects::Footprint f = objects::footprintOf(ds[i].instance);
      const Eigen::Vector2d c = centre(f, ds[i].placement);
      const double r = f.radius;
      kinds.insert(ds[i].kind);
      EXPECT_GE(c.x() - r, table_.front_x - kGap) << "seed " << seed;
      EXPECT_LE(c.x() + r, table_.front_x + table_.depth + kGap) << "seed " << seed;
      EXPECT_LE(std::abs(c.y()) + r, 0.5 * table_.width + kGap) << "seed " << seed;
      const double to_target = (c - target_centre).norm();
      EXPECT_LE(to_target, target.radius + r + o.max_gap + kGap) << "seed " << seed;
      EXPECT_GE(to_target, target.radius + r + o.clearance - kGap) << "seed " << seed;
      for (std::size_t j = 0; j < i; ++j) {
        const objects::Footprint g = objects::footprintOf(ds[j].instance);
        EXPECT_GE((c - centre(g, ds[j].placement)).norm(), r + g.radius + o.clearance - kGap) << "seed " << seed;
      }
    }
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"box", "cylinder", "drill"}));
  EXPECT_EQ(counts, (std::set<std::size_t>{1, 2, 3}));
}

TEST_F(DistractorsTest, TheSameSeedGivesTheSameClutter) {
  const std::vector<Distractor> a = draw(7), b = draw(7), c = draw(8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].instance.name, b[i].instance.name);
    EXPECT_EQ(a[i].placement.x, b[i].placement.x);
    EXPECT_EQ(a[i].placement.yaw, b[i].placement.yaw);
    EXPECT_EQ(a[i].instance.mass, b[i].instance.mass);
  }
  EXPECT_TRUE(a.size() != c.size() || a[0].placement.x != c[0].placement.x);
}

TEST_F(DistractorsTest, NoRoomIsAnErrorNamingTheKey) {
  // Right up to the can, every one at once, on a table hardly wider than it.
  scenario_.distractors->count = {6, 6};
  scenario_.distractors->clearance = scenario_.distractors->max_gap = 0.01;
  table_.width = 0.4;
  try {
    draw(1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'distractors'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("clutter.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::eval
