// Synthetic labelled scenes for the segmentation network: one target object (a category
// instance) at a random pose on the table among primitive distractors, with random object
// colours, table cloths (MuJoCo textures) and lights, arms jittered about home, captured by the
// simulated Kinect (noise seeded per scene). Labels come from MuJoCo's segmentation rendering
// (mjRND_SEGMENT + mjRND_IDCOLOR) of the same camera: every pixel's geom, hence its body, hence
// its class; the scene is rendered whole (not composited), so occlusion and shadows are exact.
// A SceneGenerator owns copies of its instances; generate() builds its own MuJoCo world and GL
// contexts per call; use one object from one thread at a time.
#pragma once

#include <string>
#include <vector>

#include "dualpick/core/objects/object_instance.h"
#include "dualpick/core/perception/dataset.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::sim {

struct SceneGeneratorOptions {
  SimOptions sim;  // world and Kinect; the noise seed is replaced by each scene's seed
  // Target placement on the table (world frame, m), and its yaw (rad), each uniform.
  double x_min = 0.78, x_max = 1.02;
  double y_min = -0.22, y_max = 0.22;
  double yaw_min = -3.14159265358979323846, yaw_max = 3.14159265358979323846;
  int max_distractors = 4;
  double distractor_clearance = 0.05;  // m between a distractor and the target's bounding circle
  double arm_jitter = 0.15;            // rad, uniform jitter of every arm joint about home
  double cloth_probability = 0.6;      // a random textured cloth on the table
  int extra_lights_max = 2;
  bool random_object_colour = true;
  int min_visible_pixels = 300;        // fewer target pixels: the scene is rejected (kNotVisible)
};

enum class SceneStatus { kOk, kNotVisible, kCaptureFailed };
const char* toString(SceneStatus status);

struct GeneratedScene {
  SceneStatus status = SceneStatus::kOk;
  std::string reason;
  perception::LabelledFrame sample;
  int target_pixels = 0;
  bool ok() const { return status == SceneStatus::kOk; }
};

class SceneGenerator {
 public:
  // `targets`: the instances to place (each scene picks one by its seed); their categories
  // must be class names of perception::classNames(), else std::invalid_argument.
  SceneGenerator(std::vector<objects::ObjectInstance> targets, SceneGeneratorOptions options = {});

  // Deterministic in `seed` (placement, distractors, colours, lights, noise).
  GeneratedScene generate(unsigned long long seed) const;

  const std::vector<objects::ObjectInstance>& targets() const { return targets_; }

 private:
  std::vector<objects::ObjectInstance> targets_;
  SceneGeneratorOptions options_;
};

}  // namespace dualpick::sim
