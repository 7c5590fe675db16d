// A category's canonical grasping motions (models/grasps/<category>.yaml): per grasp variant,
// where each hand goes on the canonical instance (its frame = the shape space's canonical
// space) and what the grasp is for. Designed once per category and hand; every instance's
// grasp is learned from them (dualpick train grasps). Plain values; pure functions.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/core/shape/shape_space.h"

namespace dualpick::shape {

// What a hand's grasp must achieve to count as functional.
enum class GraspFunction {
  kTrigger,  // the index finger pulls the object's trigger (drills, spray bottles)
  kRegion,   // the fingers close round the named functional region (a can's handle)
  kHold,     // held only (a second hand steadying the object)
};
const char* toString(GraspFunction f);

struct CanonicalHandMotion {
  std::string region;   // the part the hand takes (objects::HandGrasp::region)
  std::string posture = "power";
  GraspFunction function = GraspFunction::kHold;
  Eigen::Isometry3d T_canonical_pregrasp = Eigen::Isometry3d::Identity();  // palm frames
  Eigen::Isometry3d T_canonical_grasp = Eigen::Isometry3d::Identity();
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // the point the hand holds (canonical frame)
};

struct CanonicalVariant {
  std::string name;          // shape::TrainingInstance::grasp_variant, e.g. "top_handle+rear_handle"
  std::string designed_on;   // the training instance the motion was designed on (documentation)
  CanonicalHandMotion left, right;
  // The hands as the shape space's anchored grasp (shape::anchorGrasp of the palm poses).
  AnchoredGrasp anchored() const;
};

struct CanonicalGrasps {
  static constexpr int kFormatVersion = 1;
  std::string category;
  std::string canonical_instance;  // must be the shape space's
  std::vector<CanonicalVariant> variants;
  // The variant named `name`; throws std::invalid_argument listing the known ones.
  const CanonicalVariant& variant(const std::string& name) const;
};

// Throws std::runtime_error naming the file and the field: unknown or missing fields, a hand
// missing, a quaternion that is not unit, an unknown function, a variant whose hands have no
// functional constraint (trigger or region), two variants of one name.
CanonicalGrasps loadCanonicalGrasps(const std::string& path);
// YAML text of `grasps` (loadCanonicalGrasps reads it back to rounding of 1e-9).
std::string canonicalGraspsYaml(const CanonicalGrasps& grasps, const std::string& header_comment = "");
// Throws std::runtime_error naming `source`, the variant and the hand whose anchor lies outside
// `instance`'s bounding box grown by `margin`, or whose region the instance lacks (kRegion).
void checkAgainst(const CanonicalGrasps& grasps, const objects::ObjectInstance& instance, const std::string& source,
                  double margin = 0.02);
// The bounding-box part of checkAgainst, for an instance given as points (a mesh's vertices or a
// cloud; a category trained from files has no functional regions to check).
void checkAnchors(const CanonicalGrasps& grasps, const std::vector<Eigen::Vector3d>& points, const std::string& instance,
                  const std::string& source, double margin = 0.02);

}  // namespace dualpick::shape
