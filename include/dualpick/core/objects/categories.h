// The object categories: one registry entry per category (names come from the entries). The
// generated families are built in; a category trained from a user's meshes or clouds (`train
// shape-space --meshes`) is an entry found from its model file, without code.
// Generators are pure functions of their options: same options, same instances, same bytes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dualpick/core/objects/object_instance.h"

namespace dualpick::objects {

struct GenerateOptions {
  unsigned long long seed = 2018;  // the family's seed; instance i of a split derives its own
  int train_count = 12;
  int test_count = 6;
  double mesh_cell = 0.004;        // m, marching-tetrahedra grid of the surface
};

// What the category's canonical frame looks like from its lowest points, for the initial pose
// from a partial cloud (perception::estimatePose).
struct PosePrior {
  double slice_height = 0.04;  // m: points this far above the bottom give the horizontal centre
  // The camera sees only the near side of that slice: its centre is moved this far (m) away from
  // the camera, horizontally (measured on training scenes with bench perception).
  double view_offset = 0.04;
  // > 0: +x points from the centre to the mean of this fraction of the points farthest from it
  // horizontally (a can's spout tip reaches farthest); 0: the principal axis of all points, its
  // sign towards the longer side (a drill's chuck).
  double farthest_fraction = 0.0;
  // The principal axis from the points in this top fraction of the height range only (a drill's
  // motor body and chuck: the battery's big vertical faces would otherwise dominate), its sign
  // towards where the top part lies ahead of the bottom slice; 1: all points, the sign towards
  // the longer side.
  double axis_top_fraction = 1.0;
};

struct Category {
  std::string name;
  std::string description;
  // Instance `index` of `split`; test instances come from a wider parameter range than train.
  // nullptr: a category trained from files, whose instances are given as meshes.
  ObjectInstance (*generate)(const GenerateOptions& options, Split split, int index) = nullptr;
  // Training instances of the category's shape space (the first N of the training split; the
  // other stages use GenerateOptions::train_count). Drills: 24, so that each grasp variant's
  // regression has enough instances for its latent dimensions; watering cans: 12, where more did
  // not help (docs/experiments/shape-space.md).
  int shape_space_instances = 12;
  // How its shape space picks the canonical instance (shape::canonicalChoiceFromString names):
  // drills "coverage", as the symmetric medoid of a cross-validation fold could be a pistol drill
  // without the side handle the other variant's hands hold, which then transfers their grasps far
  // off; watering cans "symmetric_chamfer", which transfers their grasps better than coverage
  // (docs/experiments/shape-space.md).
  std::string shape_space_canonical = "symmetric_chamfer";
  // m, per hand (left, right): the bar refinement's wider search (shape::BarRefinementOptions::
  // wide_search_radius and wide_max_shift) where the usual one finds no bar near the shape
  // space's prediction; {0, 0}: none. Every category none. Watering cans' top handle had
  // {0.08, 0.065}; over the table region (training cans, 70 views) it moved the left hand 5-6 cm
  // onto another part more often than it found the handle: within 3 cm 42/70 with it, 57/70
  // without, the D6.4 protocol 36/36 either way. Their rear handles: beside the body the wider
  // search moves the SVH grasp onto the wrong place. Drills: their grip is hidden under the body
  // in most views, and 5-6 cm from it the wider search takes the battery's or the body's rounded
  // edges for it.
  std::array<std::array<double, 2>, 2> bar_wide_search = {{{0.0, 0.0}, {0.0, 0.0}}};
  // m, per hand (left, right): the range of bar radii the refinement fits, {min, max}
  // (shape::BarRefinementOptions::min_radius, max_radius); 0: the refinement's own (6 / 21 mm).
  // Watering cans' handles are 10-14 mm thick: on a partial view a fit up to 21 mm takes the
  // visible arc for a thicker bar and moves the palm back by the difference, so theirs stop at
  // 16 mm. Drills: left {0, 34 mm}, as a pistol drill's left hand holds its body (25-32 mm,
  // beyond the refinement's own range); right {15 mm, 0}, as their grips are 16-20 mm and a fit
  // to the grip's visible front arc can come out at 9-13 mm, putting the palm off across the grip
  // by twice the radius error.
  std::array<std::array<double, 2>, 2> bar_radius = {{{0.0, 0.0}, {0.0, 0.0}}};
  // Per hand (left, right): whether a bar that shows one end only places the hand from it
  // (shape::BarRefinementOptions::end_anchor). Drills' left hand not: a side handle's seen end
  // is its free end, whose length the reconstruction gets wrong on the test drills (drill_test_01's
  // side-handle grasp moves the wrong way and both hands close on nothing); their grips' lower end
  // is the battery's junction, which places the hand better along the grip (bench grasp-transfer).
  std::array<bool, 2> bar_end_anchor = {true, true};
  // Watering cans: the spout tip reaches farthest; drills: the axis of the motor body and chuck.
  // A category trained from files: the defaults (the principal axis; registration then turns
  // the whole shape about the vertical, pipeline::PickOptions::template_yaw).
  PosePrior pose_prior;
  // The folder laid out as models/ that holds the category's model files (shape_spaces/NAME.json,
  // grasps/NAME.yaml); empty: the models directory (dualpick/core/model_paths.h).
  std::string models_directory;

  bool generated() const { return generate != nullptr; }
  std::string shapeSpaceFile() const;  // models_directory/shape_spaces/NAME.json
  std::string graspFile() const;       // models_directory/grasps/NAME.yaml
};

// The built-in families, then the categories trained from files found in categoryDirectories()
// (found once, at the first call; a name in several folders: the first folder's).
const std::vector<Category>& categories();
// The categories trained from files in `directories`: one per DIR/shape_spaces/NAME.json whose
// NAME is not a built-in family's nor an earlier folder's. Missing folders are skipped.
std::vector<Category> categoriesFromFiles(const std::vector<std::string>& directories);
// Throws std::invalid_argument listing the known names when `name` is not one.
const Category& category(const std::string& name);
// Instance `index` of `split`; throws std::invalid_argument naming the category when it has no
// generator (trained from files: its instances are meshes a scenario names).
ObjectInstance generateInstance(const Category& category, const GenerateOptions& options, Split split, int index);
// All instances of a split (generateInstance's error for a category without a generator).
std::vector<ObjectInstance> generateSplit(const Category& category, const GenerateOptions& options, Split split);

}  // namespace dualpick::objects
