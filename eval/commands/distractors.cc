#include "commands/distractors.h"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <stdexcept>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/primitives.h"

namespace dualpick::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDensity = 400.0;  // kg/m^3: a filled carton, a wooden block
constexpr int kTries = 200;         // placements tried per distractor

// A footprint placed on the table: its circle's centre in the world.
struct Circle {
  Eigen::Vector2d centre;
  double r;
};
Eigen::Vector2d worldCentre(const objects::Footprint& f, const Placement& p) {
  return Eigen::Vector2d(p.x, p.y) + Eigen::Rotation2Dd(p.yaw) * f.centre;
}

}  // namespace

std::vector<Distractor> distractorsOf(const Scenario& s, const objects::ObjectInstance& target, const Placement& place,
                                      const sim::TableOptions& table, unsigned trial_seed, const std::string& path) {
  std::vector<Distractor> out;
  if (!s.distractors) return out;
  const DistractorOptions& o = *s.distractors;
  // Its own stream of the trial's seed, as the placement's.
  std::seed_seq seq{trial_seed, 0x434c5554u};
  std::mt19937 rng(seq);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const int n = std::uniform_int_distribution<int>(o.count[0], o.count[1])(rng);
  const objects::Footprint target_foot = objects::footprintOf(target);
  std::vector<Circle> taken = {{worldCentre(target_foot, place), target_foot.radius}};
  for (int k = 0; k < n; ++k) {
    Distractor d;
    d.kind = o.kinds[std::uniform_int_distribution<std::size_t>(0, o.kinds.size() - 1)(rng)];
    const std::string name = "distractor_" + std::to_string(k);
    if (d.kind == "box") {
      d.instance = objects::primitiveObject(name, objects::PrimitiveShape::kBox,
                                            Eigen::Vector3d(uniform(0.04, 0.12), uniform(0.04, 0.12), uniform(0.06, 0.20)), kDensity);
    } else if (d.kind == "cylinder") {
      d.instance = objects::primitiveObject(name, objects::PrimitiveShape::kCylinder,
                                            Eigen::Vector3d(uniform(0.05, 0.10), 0.0, uniform(0.08, 0.22)), kDensity);
    } else {
      const objects::Category& c = objects::category(d.kind);
      const objects::GenerateOptions g;
      d.instance = c.generate(g, objects::Split::kTest, std::uniform_int_distribution<int>(0, g.test_count - 1)(rng));
    }
    // Footprints about their middles: a drill's origin (under its battery) is not.
    const objects::Footprint foot = objects::footprintOf(d.instance);
    const double r = foot.radius;
    bool placed = false;
    for (int t = 0; t < kTries && !placed; ++t) {
      const double angle = uniform(-kPi, kPi), yaw = uniform(-kPi, kPi);
      const double gap = uniform(o.clearance, o.max_gap);
      const Eigen::Vector2d c = taken.front().centre + (taken.front().r + r + gap) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      if (c.x() - r < table.front_x || c.x() + r > table.front_x + table.depth || std::abs(c.y()) + r > 0.5 * table.width) continue;
      bool clear = true;
      for (const Circle& f : taken) clear = clear && (c - f.centre).norm() >= f.r + r + o.clearance;
      if (!clear) continue;
      const Eigen::Vector2d origin = c - Eigen::Rotation2Dd(yaw) * foot.centre;
      d.placement = {origin.x(), origin.y(), yaw};
      taken.push_back({c, r});
      placed = true;
    }
    if (!placed)
      throw std::runtime_error("scenario '" + path + "': 'distractors': no room on the table for " + d.kind + " " +
                               std::to_string(k + 1) + " of " + std::to_string(n) + " within max_gap " +
                               std::to_string(o.max_gap) + " m of the object at (" + std::to_string(place.x) + ", " +
                               std::to_string(place.y) + ") and clearance " + std::to_string(o.clearance) +
                               " m of the others, in " + std::to_string(kTries) + " tries");
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace dualpick::eval
