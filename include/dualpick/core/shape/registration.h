// Latent shape-space registration of one observed view (RA-L 2018 §III-E, Eq. 12) and grasp
// transfer (§III-F): find the latent x and a rigid correction theta of the initial pose so the
// deformed canonical shape C + G W(x) explains the observed points, then warp the regressed
// control poses by the field at x and move them by theta and the pose into the base frame.
//
// Solver: EM as in CPD with the shape space as the only deformation: the E-step's soft
// correspondences between observed points and model points (Gaussian kernel sigma^2, outlier
// weight w), then Gauss-Newton steps on the M-step objective over (theta, x) with analytic
// Jacobians (the deformed shape is linear in x: C + G W_mean + sum_k x_k G B_k, precomputed),
// plus a Gaussian prior on x from the training latents' variances; sigma^2 re-estimated as in
// CPD. Several starts about the initial yaw, each run for a few iterations; the one with the
// lowest energy at a common sigma goes on to convergence, so a local minimum of one start does
// not decide the result.
//
// Directions: observation_weight times CPD's Eq. 1 with the observation as data (every observed
// point explained by the model's points; unobserved parts of a partial view cost nothing, but
// neither does a model larger than the view) plus model_weight times Eq. 12 as printed (every
// model point explained by the observed points: pins the extent on full views, but pulls the
// shape towards the seen side of a partial one). (1, 0) is CPD's, (0, 1) Eq. 12's.
//
// Free space (optional, FreeSpacePull): the depth image also says where the object is not. A
// model point the camera saw through (its pixel measured a surface beyond it) is pulled, in the
// M-step, towards the nearest place the sensor did not show empty. A part outside the view (a
// can's top handle nearer than the Kinect's 0.5 m) then stays inside the object's silhouette
// instead of wherever the field's smooth extrapolation puts it.
//
// Unseen surface (optional, UnseenRays): the object's pixels without depth say where it is
// although the sensor gave no point there: somewhere on each such pixel's sight line. The model point nearest each sight line is pulled onto it in the
// M-step, so the part the depth image misses (the same top handle) goes where the colour image
// shows it.
// Ownership and threads: pure function of its arguments; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "dualpick/core/shape/bar_refinement.h"
#include "dualpick/core/shape/shape_space.h"

namespace dualpick::shape {

struct RegistrationOptions {
  double observation_weight = 1.0;
  double model_weight = 0.0;
  double sigma2_init = 0.01;   // normalised units (times the model's scale^2), RA-L's sigma^2
  double sigma2_min = 1e-6;    // normalised; keeps the E-step defined on exact fits
  double outlier_weight = 0.05;  // w of CPD's uniform component
  int max_iterations = 40;     // EM iterations of the winning start
  int screen_iterations = 10;  // every start runs this many; only the lowest-energy one goes on
  int gauss_newton_steps = 2;  // per M-step
  double tolerance = 1e-5;     // relative change of sigma^2 between iterations
  // Gaussian prior 1/2 w sum x_k^2 / var_k with w = latent_prior times the posterior mass (so it
  // weighs like that many observed points at any sigma).
  double latent_prior = 0.05;
  double max_latent_sigmas = 3.0;  // |x_k| clamped to this many training standard deviations
  // Rotation: yaw about the initial pose's z (the table normal) only, or all three axes.
  bool yaw_only = true;
  std::vector<double> yaw_starts = {-0.35, 0.0, 0.35};  // rad, added to the initial yaw
  int max_observed_points = 400;  // evenly subsampled (deterministic) when the view has more
  double selection_sigma = 0.01;  // m, the common sigma of the energy that picks the best start
  double axis_length = 0.01;      // m, of DeformationField::warpPose
  // After the transfer, each hand's grasp and pre-grasp moved across its bar onto the bar the
  // view shows there, and along it to the model's bar_fraction where the view shows both of the
  // bar's ends (bar_refinement.h; every observed point, not the subsample).
  BarRefinementOptions bars;
  // Per hand (left, right): bars.wide_search_radius and wide_max_shift for that hand's bar (a
  // category's, objects::Category::bar_wide_search; {0, 0}: bars' own).
  std::array<std::array<double, 2>, 2> wide_bar_search = {{{0.0, 0.0}, {0.0, 0.0}}};
  // Per hand (left, right): bars.min_radius and max_radius for that hand's bar (a category's,
  // objects::Category::bar_radius; 0: bars' own).
  std::array<std::array<double, 2>, 2> bar_radius = {{{0.0, 0.0}, {0.0, 0.0}}};
  // Per hand (left, right): bars.end_anchor and this (a category's, objects::Category::bar_end_anchor).
  std::array<bool, 2> bar_end_anchor = {true, true};
  // The free-space pull on each seen-through model point, in units of the mean model point's
  // posterior mass (so it weighs the same for any number of observed points); 0: off. Acts only
  // where registerView is given a FreeSpacePull. Off by default: 1 lifted the training cans over
  // the table region (52 -> 57 of 72 picks) but lowered the test cans' picks
  // (docs/experiments/placements.md).
  double free_space_weight = 0.0;
  // The pull of each unseen sight line on its nearest model point, in units of the mean observed
  // point's posterior mass (a sight line weighs like a point seen there); 0: off. Acts only where
  // registerView is given UnseenRays. A model point farther than unseen_max_pull from the
  // sight line is left alone.
  double unseen_weight = 0.0;
  double unseen_max_pull = 0.10;  // m
};

// For model points placed in the base frame (M x 3), sets row m of `targets` (base frame) and
// seen_through[m] for each point the camera saw through; leaves the others. Built from a depth
// frame by perception::freeSpacePull.
struct FreeSpacePull {
  std::function<void(const Eigen::MatrixXd& points_base, Eigen::MatrixXd& targets_base, std::vector<char>& seen_through)>
      targets;
  explicit operator bool() const { return static_cast<bool>(targets); }
};

// Sight lines (base frame) on which the object has a surface the camera measured no depth for:
// each the segment from the camera to the point of its pixel's ray at the camera's maximum
// depth. Built from a frame and the object's region by perception::unseenRays.
struct UnseenRays {
  Eigen::Vector3d origin_base = Eigen::Vector3d::Zero();
  Eigen::MatrixXd ends_base = Eigen::MatrixXd(0, 3);  // R x 3
  bool empty() const { return ends_base.rows() == 0; }
};

// What the depth frame says beyond the observed points; either part may be empty.
struct ViewEvidence {
  FreeSpacePull free_space;
  UnseenRays unseen;
};

enum class RegistrationStatus { kConverged, kMaxIterations, kInvalidInput };
const char* toString(RegistrationStatus status);

struct RegistrationResult {
  RegistrationStatus status = RegistrationStatus::kInvalidInput;
  std::string reason;  // empty unless kInvalidInput
  bool ok() const { return status != RegistrationStatus::kInvalidInput; }
  Eigen::VectorXd latent;                                      // x
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();  // the initial pose refined by theta
  Eigen::MatrixXd shape_base;  // M x 3, the reconstructed full shape in the base frame
  ControlPoses grasp_base;     // per arm pre-grasp and grasp, base frame (refined on the bars)
  BarRefinement left_bar, right_bar;  // what the refinement did per hand
  // Per hand (left, right): the point of the palm on the part it holds, in its grasp frame (the
  // regression's anchor_in_hand).
  std::array<Eigen::Vector3d, 2> palm_contact = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::string grasp_variant;   // the variant whose regression gave grasp_base (ShapeSpaceModel::graspVariant)
  double energy = 0.0;         // at selection_sigma, the winning start's
  double sigma2 = 0.0;         // final, m^2
  int iterations = 0;          // of the winning start
  int best_start = 0;          // index into yaw_starts
  int seen_through = 0;        // model points the free-space pull acted on at the last iteration
  int unseen_pulled = 0;       // sight lines that pulled a model point at the last iteration
  double seconds = 0.0;
};

// observed_base: N x 3 points of the object in the base frame; T_base_object_initial: the pose
// estimate (object frame as in the category's canonical frame); evidence: the view's free space
// and unseen sight lines (see above), each acting where its weight is > 0.
RegistrationResult registerView(const ShapeSpaceModel& model, const Eigen::MatrixXd& observed_base,
                                const Eigen::Isometry3d& T_base_object_initial, const RegistrationOptions& options = {},
                                const ViewEvidence& evidence = {});

}  // namespace dualpick::shape
