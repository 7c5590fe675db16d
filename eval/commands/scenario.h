// A pick scenario (scenarios/*.yaml): robot backend and world, objects and their poses, noise,
// stage options, protocol, trials and seed. Plain structs with in-class defaults; loadScenario
// fills them from YAML, unknown keys and bad values are errors naming the file and the key.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dualpick/core/pipeline/pick_pipeline.h"

namespace dualpick::eval {

// Task "plan": one problem of a trajopt protocol per trial, solved by a registered planner.
struct PlanTaskOptions {
  std::string protocol = "table1";   // commands/trajopt_protocols.h
  std::string planner = "stomp_new"; // core/planning/planners.h
  double time_limit_s = 10.0;        // the seed's limit per run
  // Protocol bar only: the planned lift executed in the simulation with a bar on the wrists
  // (commands/bar_lift.h); success then also needs the bar carried.
  bool execute = false;
};

// A real mesh to pick (objects import's settings): its up and forward axes become +z and +x
// of the category's canonical frame (z up, x to the spout or chuck).
struct ScenarioMesh {
  std::string file;         // relative to the scenario's folder (loadScenario resolves it)
  std::string name;         // default: the file's stem
  double scale = 1.0;       // file units -> metres
  std::string up = "z", forward = "x";
  // Find up and forward (and, with scale_range, the scale) by registering the mesh against the
  // category's shape space (shape::findFrame) instead of `up` and `forward`.
  bool auto_frame = false;
  std::array<double, 2> scale_range = {0.0, 0.0};  // m per unit; {0, 0}: `scale` as given
  // Without auto_frame: refuse `up` and `forward` when the shape space is sure of another frame.
  bool frame_check = true;
  double mass = 0.0;        // kg, > 0 (meshes say nothing about their material)
};

// Placements drawn per trial, uniformly within these bounds: the object's origin at (x, y) on
// the table top of the world, turned by yaw about the vertical (world frame, rad).
struct PlacementRegion {
  std::array<double, 2> x = {0.85, 0.85}, y = {0.0, 0.0}, yaw = {0.0, 0.0};
};

// Where one trial puts the object: the world's (x, y) on the table and its yaw.
struct Placement {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// Other objects on the table round the one to pick, drawn per trial (the draw is seeded by the
// trial's seed): `count` of them, each of a kind drawn from `kinds`, standing at a random yaw.
struct DistractorOptions {
  std::array<int, 2> count = {1, 3};  // uniform in [min, max]
  // "box" (4-12 cm wide, 6-20 cm tall), "cylinder" (5-10 cm across, 8-22 cm tall), or a
  // category's name: one of its test instances.
  std::vector<std::string> kinds = {"box", "cylinder"};
  // Gaps between footprints (the circles round the objects on the table, edge to edge).
  double clearance = 0.06;  // m at least between any two objects
  double max_gap = 0.25;    // m at most between the object to pick and each distractor
};

struct Scenario {
  std::string name;                  // default: the file's stem
  // What a trial does: "pick" the pick loop on an object in the simulation; "plan" one problem
  // of `plan.protocol` (cells: its problems, e.g. table1's "free" and "closure") without a
  // simulation: the seed's Table I as a batch (scenarios/closure_table1.yaml).
  std::string task = "pick";
  PlanTaskOptions plan;
  std::string category = "watering_can";
  std::string split = "test";        // instances: the category's generated split ...
  std::vector<std::string> instances;  // ... or these names of it (empty: all of the split)
  // ... or real meshes instead of the generated split (no ground-truth grasps: the loop's
  // transferred grasps only; no functional regions, so functional success equals success).
  std::vector<ScenarioMesh> meshes;
  // Files, relative to the scenario file's folder (loadScenario resolves them).
  std::string shape_space;           // model file; default models/shape_spaces/<category>.json
  std::string sim_options;           // SimOptions YAML (defaults when empty)
  // Object placement: its origin on the table top at (x, y) of the world, yawed by
  // yaw_offset + each of `yaws` (the D6.4 protocol: +0.25, 0, -0.25 rad).
  double x = 0.85, y = 0.0;
  double yaw_offset = 0.0;
  std::vector<double> yaws = {0.25, 0.0, -0.25};
  // ... or, instead of x, y, yaw_offset and yaws, a placement drawn per trial from this region
  // (protocol "trials"; the draw is seeded by the trial's seed).
  std::optional<PlacementRegion> placement;
  std::optional<DistractorOptions> distractors;  // clutter round the object (none when unset)
  // Uniform noise (rad) on the yaw of the pose given to registration; < 0: registration starts
  // from the detector's pose instead (no ground truth enters the loop).
  double yaw_noise = 0.2;
  double settle_time = 0.3;          // s of physics before the frame
  // Ablation: the loop grasps at the instance's ground-truth control poses instead of the
  // transferred ones (registration still runs and is timed).
  bool oracle_grasps = false;
  // "attempts": each instance and yaw repeated until it succeeds, at most max_attempts times
  // (the seed's Table 2); "trials": `trials` trials cycling through instances and yaws.
  std::string protocol = "attempts";
  int max_attempts = 4;
  int trials = 0;
  unsigned seed = 1;
  pipeline::PickOptions pick;
};

// Throws std::runtime_error "scenario 'PATH': ..." naming the key.
Scenario loadScenario(const std::string& path);

// The placement of a trial of cell `orientation` (an index into yaws) whose seed is
// `trial_seed`: the scenario's fixed (x, y, yaw_offset + yaws[orientation]), or a draw from its
// region. The same arguments give the same placement.
Placement placementOf(const Scenario& scenario, int orientation, unsigned trial_seed);

}  // namespace dualpick::eval
