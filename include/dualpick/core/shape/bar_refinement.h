// Refinement of a transferred bar grasp on the observed points. The shape space's field is
// smooth (its kernel is ~0.1 m wide), so a handle's place relative to the body comes out 1-3 cm
// off even when the whole shape fits to 6 mm (bench grasp-transfer, watering cans).
// Across the bar: its section is fitted, a circle in the plane across the grasp's bar axis (the
// palm frame's y) through the palm's contact point, found by RANSAC among the points of a slab
// around that point and refined by Gauss-Newton on the inliers, and kept only when it has room
// around it for the fingers; the hand then moves across the bar so that its palm touches the
// fitted circle where it touched the predicted one.
// The bar's direction: a cylinder fitted to the points of the bar seen about the contact (at
// least min_axis_length of it) turns the hand about its palm normal through the contact until
// the palm's y lies along the bar's axis projected onto the palm's plane.
// Along the bar: from the fitted section the straight cylinder is followed both ways in thin
// slices until the points leave it (a bend, a post, the body the handle joins); where both ends
// are seen, the hand moves along the bar to the place the category's training put it, as a
// fraction of that straight length (ShapeSpaceModel's GraspRegression::bar_fraction). Where the
// view shows one end only (the other runs into slices without points: a drill's grip under its
// body), the same bar is measured on the registration's reconstructed shape and the hand keeps
// the reconstruction's distance from the end that is seen (bars up to max_end_radius); with no
// reconstruction, or neither end seen, the hand stays where the field put it.
// Ownership and threads: pure function of its arguments; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>

namespace dualpick::shape {

struct BarRefinementOptions {
  bool enabled = true;
  double half_length = 0.015;    // m: the slab of points along the bar about the contact point
  double search_radius = 0.05;   // m: points this far from the predicted bar axis count
  // m each way along the bar: where the slab at the prediction shows no bar, slabs half_length
  // apart up to this far along it are tried, nearest first (0: the prediction's slab only).
  double slab_search = 0.03;
  // m: where no slab of half_length shows a bar, slabs this half wide are tried the same way
  // (0: none); a grip shorter than the wide slab shows its arms in every one of them.
  double fallback_half_length = 0.01;
  double min_radius = 0.006;     // m: the fitted bar's radius range (the categories' bars are
  double max_radius = 0.021;     //    1-2 cm; a can body's 7-10 cm is not a bar)
  double inlier_distance = 0.003;  // m from the circle (the Kinect noise at 1 m is ~2 mm)
  int min_inliers = 15;
  double min_arc = 1.2;          // rad: the inliers must cover this much of the circle
  int ransac_iterations = 300;
  double max_shift = 0.03;       // m: a circle farther from the prediction is another part
  // m: where no slab shows a bar within search_radius and max_shift, the slabs are searched again
  // this far out (0: not). A category sets them (objects::Category::bar_wide_search): what lies
  // that far from a bar differs.
  double wide_search_radius = 0.0;
  double wide_max_shift = 0.0;
  // A bar has room around it for the fingers: at most this fraction of the inliers may lie
  // within `clearance` outside the circle (a patch of a body fitted by a small circle has its
  // surface going on there).
  double clearance = 0.012;      // m
  double max_clutter = 0.15;
  double clutter_penalty = 1.0;  // RANSAC scores a circle by inliers - this x its clutter (0: inliers only)
  unsigned seed = 1;
  // Along the bar (the straight extent).
  bool along = true;
  double slice = 0.005;             // m, the slices' width along the axis
  double max_extent = 0.15;         // m each way from the contact
  double along_tolerance = 0.004;   // m: a point this far off the fitted cylinder belongs to another part
  double along_search = 0.02;       // m beyond the radius: points this far from the axis are looked at
  int slice_min_points = 4;         // fewer: the slice is empty (out of view)
  double slice_min_share = 0.85;    // of a slice's points on the cylinder, for the bar to go on
  int max_gap_slices = 1;           // empty slices the bar may cross (the view's holes)
  double min_length = 0.015;        // m: a shorter straight piece is not a bar to slide along
  double max_along_shift = 0.05;    // m: a larger correction means another bar or a wrong end
  // One end seen: the hand moved to the reconstruction's distance from it, by at most
  // max_end_shift (the field's error along a bar is 1-2 cm; more means the end seen is another
  // part's), on bars up to max_end_radius thick: on the drills' partial views it places the grips
  // and side handles better along them, while a pistol drill's body (25-32 mm) ends in tapers its
  // reconstruction places worse (bench grasp-transfer; docs/experiments/grasp-transfer.md).
  bool end_anchor = true;
  double max_end_shift = 0.025;     // m
  double max_end_radius = 0.021;    // m
  // The bar's direction: a cylinder fitted over the straight part seen about the contact turns
  // the hand about its palm normal so that the palm's y lies along the bar (in the palm's plane).
  bool tilt = true;
  double min_axis_length = 0.04;    // m of bar seen, for the direction to be trusted
  double max_tilt = 0.3;            // rad: a larger turn is refused
};

enum class BarRefinementStatus { kRefined, kDisabled, kTooFewPoints, kNoBar };
const char* toString(BarRefinementStatus status);
// kFound: both ends seen; kOneEnd: one end seen and the hand placed from it by the reconstruction;
// kOpen: an end runs into slices without points (and the other is not used); kTooShort / kTooFar:
// the extent is shorter than min_length, or the hand would move more than max_along_shift
// (max_end_shift from one end); kNotRun: the section was not refined, or `along` is off.
enum class BarExtentStatus { kNotRun, kFound, kOneEnd, kOpen, kTooShort, kTooFar };
const char* toString(BarExtentStatus status);

struct BarRefinement {
  BarRefinementStatus status = BarRefinementStatus::kDisabled;
  std::string reason;  // why not refined; empty when refined
  bool refined() const { return status == BarRefinementStatus::kRefined; }
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // base frame, across the bar; add to the hand's poses
  double radius = 0.0;                              // m, fitted
  int points = 0;                                   // in the slab
  int inliers = 0;
  // Along the bar.
  BarExtentStatus extent = BarExtentStatus::kNotRun;
  std::string extent_reason;  // empty when kFound
  double extent_low = 0.0, extent_high = 0.0;  // m along the palm's y from the predicted contact (kFound)
  double along_shift = 0.0;                    // m along the palm's y, part of `shift`
  double tilt = 0.0;                           // rad the hand was turned onto the bar's direction
  // The whole correction, base frame: refined hand pose = correction * predicted hand pose (the
  // contact moved by `shift`, the hand turned by `tilt` about it). Apply it to the pre-grasp too.
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  bool movedAlong() const { return along_shift != 0.0; }
  // Where the predicted contact lies on the straight extent: 0 at extent_low, 1 at extent_high;
  // NaN unless kFound.
  double contactFraction() const;
};

// grasp_base: the hand's grasp pose (palm frame: x palm normal, y along the bar, z fingers);
// palm_contact: the point of the palm on the bar, in that frame (AnchoredGrasp::anchor_in_hand);
// bar_fraction: where along the straight extent the contact belongs (0..1); NaN: the extent is
// measured (to learn the fraction in training) but the hand is not moved along;
// reconstruction_base: the registered full shape (base frame), whose bar places the hand from the
// one end a view shows; nullptr: none.
BarRefinement refineBarGrasp(const Eigen::MatrixXd& observed_base, const Eigen::Isometry3d& grasp_base,
                             const Eigen::Vector3d& palm_contact, const BarRefinementOptions& options = {},
                             double bar_fraction = std::numeric_limits<double>::quiet_NaN(),
                             const Eigen::MatrixXd* reconstruction_base = nullptr);

}  // namespace dualpick::shape
