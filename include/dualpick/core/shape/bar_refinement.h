// Refinement of a transferred bar grasp on the observed points. The shape space's field is
// smooth (its kernel is ~0.1 m wide), so a handle's place relative to the body comes out 1-3 cm
// off even when the whole shape fits to 6 mm (bench grasp-transfer, watering cans: the error is
// across the bar, not along it). Where the view shows the bar, its section is fitted here: a
// circle in the plane across the grasp's bar axis (the palm frame's y) through the palm's
// contact point, found by RANSAC among the points of a slab around that point and refined by
// Gauss-Newton on the inliers, and kept only when it has room around it for the fingers; the hand then moves across the bar so that its palm touches the
// fitted circle where it touched the predicted one. Along the bar nothing changes.
// Ownership and threads: pure function of its arguments; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace dualpick::shape {

struct BarRefinementOptions {
  bool enabled = true;
  double half_length = 0.025;    // m: the slab of points along the bar about the contact point
  double search_radius = 0.05;   // m: points this far from the predicted bar axis count
  double min_radius = 0.006;     // m: the fitted bar's radius range (the categories' bars are
  double max_radius = 0.021;     //    1-2 cm; a can body's 7-10 cm is not a bar)
  double inlier_distance = 0.003;  // m from the circle (the Kinect noise at 1 m is ~2 mm)
  int min_inliers = 15;
  double min_arc = 1.2;          // rad: the inliers must cover this much of the circle
  int ransac_iterations = 300;
  double max_shift = 0.03;       // m: a circle farther from the prediction is another part
  // A bar has room around it for the fingers: at most this fraction of the inliers may lie
  // within `clearance` outside the circle (a patch of a body fitted by a small circle has its
  // surface going on there).
  double clearance = 0.012;      // m
  double max_clutter = 0.15;
  unsigned seed = 1;
};

enum class BarRefinementStatus { kRefined, kDisabled, kTooFewPoints, kNoBar };
const char* toString(BarRefinementStatus status);

struct BarRefinement {
  BarRefinementStatus status = BarRefinementStatus::kDisabled;
  std::string reason;  // why not refined; empty when refined
  bool refined() const { return status == BarRefinementStatus::kRefined; }
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // base frame, across the bar; add to the hand's poses
  double radius = 0.0;                              // m, fitted
  int points = 0;                                   // in the slab
  int inliers = 0;
};

// grasp_base: the hand's grasp pose (palm frame: x palm normal, y along the bar, z fingers);
// palm_contact: the point of the palm on the bar, in that frame (AnchoredGrasp::anchor_in_hand).
BarRefinement refineBarGrasp(const Eigen::MatrixXd& observed_base, const Eigen::Isometry3d& grasp_base,
                             const Eigen::Vector3d& palm_contact, const BarRefinementOptions& options = {});

}  // namespace dualpick::shape
