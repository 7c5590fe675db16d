// Internal to core/objects: the pieces the category generators share: seeded parameter
// sampling with wider test ranges, a part list that becomes both the closed surface (as a
// smooth union of fields) and the convex collision parts, and hand grasps around bars.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/sdf.h"

namespace dualpick::objects::detail {

// Draws named parameters. Train draws from [lo, hi]; test from the range widened by
// `kTestWidening` of its width on each side, redrawn until at least one parameter lies
// outside its training range, so every test instance is novel.
class ParameterSampler {
 public:
  ParameterSampler(const std::string& category, unsigned long long seed, Split split, int index);
  double uniform(const std::string& name, double lo, double hi);
  int choice(const std::string& name, int count);  // categorical: same set for both splits
  bool bernoulli(const std::string& name, double p);
  // For test instances: true once some drawn parameter left its training range.
  bool novel() const { return novel_; }
  void restart();  // new draw of every parameter (same stream continues)
  const std::map<std::string, double>& values() const { return values_; }
  Split split() const { return split_; }

 private:
  std::mt19937_64 rng_;
  Split split_;
  bool novel_ = false;
  std::map<std::string, double> values_;
};

// A part list: fields for the surface, convex point sets for collision.
class PartBuilder {
 public:
  explicit PartBuilder(double blend) : blend_(blend) {}
  // Capsule a-b of radius r: surface field and one convex part.
  void capsule(const std::string& name, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r);
  // A tube through `points`: one capsule part per segment.
  void tube(const std::string& name, const std::vector<Eigen::Vector3d>& points, double r);
  void sphere(const std::string& name, const Eigen::Vector3d& c, double r);
  void box(const std::string& name, const Eigen::Isometry3d& T, const Eigen::Vector3d& half, double rounding);
  // Elliptic, tapered, rounded solid about the z axis of T from z0 to z1 (convex).
  void taperedBody(const std::string& name, double z0, double z1, const Eigen::Vector2d& bottom,
                   const Eigen::Vector2d& top, double rounding,
                   const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity());
  // Adds a field to the surface only (details too small to matter for collision).
  void detail(const sdf::Field& field);

  const sdf::Field& field() const { return field_; }
  const std::vector<ConvexPart>& parts() const { return parts_; }

 private:
  void add(const sdf::Field& f);
  double blend_;
  sdf::Field field_;
  std::vector<ConvexPart> parts_;
};

// An instance of `category` with its identity filled in: name "<category>_<split>_<NN>", split,
// the family's seed and the sampled parameters.
ObjectInstance newInstance(const std::string& category, const GenerateOptions& options, Split split, int index,
                           const ParameterSampler& sampler);

// Meshes the builder's surface, sets mass properties from the density (a hollow shell of
// `wall` thickness when wall > 0). Generators build with the resting plane at z = 0; this
// checks it (std::logic_error otherwise: a generator bug, not user input).
void finishInstance(ObjectInstance& instance, const PartBuilder& parts, double density, double wall, double cell);

// A power grasp of the bar through `centre` along unit `axis`, the palm normal along unit
// `approach` (perpendicular to axis); the pre-grasp backs off `retreat` along the normal (SVH,
// right hand) or along the fingers (HERI, left hand: the bar goes between fingers and thumb).
HandGrasp barGrasp(const std::string& region, bool right_hand, const Eigen::Vector3d& centre,
                   const Eigen::Vector3d& axis, const Eigen::Vector3d& approach, double bar_radius,
                   BarSeat seat = BarSeat::kFingers, double retreat = 0.10);

}  // namespace dualpick::objects::detail
