// A trained category shape space (RA-L 2018 §III): the canonical cloud C, the latent space of
// the CPD deformation fields C -> T_i (PCA-EM of the flattened W matrices) and the grasp
// knowledge (each training instance's control poses moved into canonical space by its inverse
// field, Eq. 11, and regressed linearly on the latent). Training, the versioned file format and
// evaluation of a latent vector live here; registration of an observed view is registration.h.
//
// Units and frames: metres, the category's canonical object frame (objects/object_instance.h:
// z up, x towards the spout or chuck, origin on the resting plane). The CPD runs in one
// normalisation for every field (the canonical cloud's centroid and RMS radius), so all W_i
// share the kernel G(C, C) as Eq. 8 requires; `beta` is stored in metres.
// Ownership and threads: ShapeSpaceModel is a value; const members are thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "dualpick/core/shape/bar_refinement.h"
#include "dualpick/core/shape/cpd.h"
#include "dualpick/core/shape/deformation_field.h"
#include "dualpick/core/shape/pca_em.h"

namespace dualpick::shape {

// Where both hands go on one object (the robot's palm frames; objects::HandGrasp), object frame.
struct ControlPoses {
  Eigen::Isometry3d left_pregrasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d left_grasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d right_pregrasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d right_grasp = Eigen::Isometry3d::Identity();
};

// The control poses anchored on the object: each pose as the pose of its anchor (the point of
// the object its hand holds, with the hand's rotation) plus that point's position in the hand
// frame, so hand = anchor * translation(-anchor_in_hand). Why: a CPD field is fitted to the
// surface; palm frames lie 4-10 cm off it and pre-grasps 10 cm further, where the field only
// extrapolates (folds, turns by radians). The field moves and turns the anchor, on the surface;
// the hand keeps its offset to what it holds (hands do not deform with the object).
struct AnchoredGrasp {
  ControlPoses anchors;  // translation: the anchor point; rotation: the hand's
  // Anchor in the hand frame, ControlPoses order (left_pregrasp, left_grasp, right_pregrasp, right_grasp).
  std::array<Eigen::Vector3d, 4> anchor_in_hand = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};
// Anchors the hands' poses at the given points (object frame): left ones at left_anchor, right
// ones at right_anchor.
AnchoredGrasp anchorGrasp(const ControlPoses& hands, const Eigen::Vector3d& left_anchor,
                          const Eigen::Vector3d& right_anchor);
ControlPoses handPoses(const AnchoredGrasp& grasp);
// The anchors warped by the field, the offsets kept. Each anchor's point goes to warp(p); its
// rotation is turned by the field's localRotation about p with `rotation_radius` (> 0), or by
// the polar factor of the Jacobian (DeformationField::warpPose with axis_length) when it is 0.
AnchoredGrasp warpGrasp(const DeformationField& field, const AnchoredGrasp& grasp, double rotation_radius,
                        double axis_length = 0.01);

// The grasp descriptor the regression works on: per anchor its translation and its x and z axes
// (36 values), then the four anchor_in_hand vectors (12); fromDescriptor re-orthonormalises
// (nearest rotation, SVD).
constexpr int kGraspDescriptorSize = 48;
Eigen::VectorXd toDescriptor(const AnchoredGrasp& grasp);
AnchoredGrasp fromDescriptor(const Eigen::VectorXd& descriptor);

struct TrainingInstance {
  std::string name;
  Eigen::MatrixXd cloud;  // K x 3, the full surface cloud in the object frame
  ControlPoses grasp;     // ground truth, object frame
  // The points of the object each hand holds (object frame, on or near the surface; e.g.
  // objects::graspAnchor).
  Eigen::Vector3d left_anchor = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_anchor = Eigen::Vector3d::Zero();
  // Which way the hands take this instance (e.g. "side_handle+grip" vs "body+grip" on drills):
  // instances of one variant share a regression; the grasp of another variant is a different
  // mode (hands on other parts, turned by up to 90 degrees) that no linear map blends with it.
  std::string grasp_variant;
};

// How training picks the canonical instance when ShapeSpaceOptions::canonical names none.
enum class CanonicalChoice {
  // The medoid under the summed symmetric chamfer distance to all other instances.
  kSymmetricChamfer,
  // The instance that covers the others best: least summed mean distance from every other
  // instance's points to its surface. Why: the canonical is deformed into each instance by a
  // smooth field, which cannot grow a part the canonical lacks; the symmetric medoid of a
  // category with optional parts (a drill's side handle) may be an instance without them.
  kCoverage,
};
const char* toString(CanonicalChoice choice);
// Throws std::invalid_argument naming the value and the known names.
CanonicalChoice canonicalChoiceFromString(const std::string& name);

struct ShapeSpaceOptions {
  NonRigidCpdOptions cpd;            // beta, lambda, sigma2 in the normalised units (RA-L: 1, 3, 0.01)
  int canonical_points = 800;        // the canonical cloud is voxel-downsampled to about this many points
  double variance_fraction = 0.95;   // latent dimension: the fewest components holding this share
  std::string canonical;             // instance name; empty: chosen by canonical_choice
  CanonicalChoice canonical_choice = CanonicalChoice::kSymmetricChamfer;
  PcaEmOptions pca;                  // standardise must stay false: the model stores W = mean + basis x in metres
  double pose_axis_length = 0.01;    // m, h of DeformationField::warpPose
  // m, radius of the field's local rotation that turns the grasp anchors (warpGrasp); 0: the
  // Jacobian at the anchor. Stored in the model. Default: about the size of a handle.
  double rotation_radius = 0.05;
  // Moving the control poses into canonical space (Eq. 11 and its exact solution). Eq. 11 is a
  // kernel average of the template's displacements: |warp(z) - o| reaches decimetres on the
  // trained categories (docs/experiments/shape-space.md), and its fixed-point refinement
  // (InverseFieldOptions) diverges where |dv/dz| > 1, which the CPD fields reach at the
  // pre-grasps 10 cm off the surface. So Eq. 11 (with `inverse`, default as printed) only
  // starts a Levenberg-Marquardt solve of warp(z) = o (analytic Jacobian), restarted from the
  // nearest warped template point's preimage, from o, and by continuation from the zero field
  // when it does not converge; the first converged start wins (folded fields have several
  // preimages; Eq. 11's is the one the paper means).
  // 0 iterations: DeformationField::inverseWarpPose with `inverse` as it is.
  InverseFieldOptions inverse;
  int inverse_newton_iterations = 100;
  // The rotation: the polar factor of J(z)^-1 R_T (the exact inverse of warpPose's for h -> 0),
  // then fixed-point steps R_c <- R_c warpPose(c)^T R_T so that the transfer (warpPose with the
  // same h) maps the stored canonical grasp back onto T to rounding where the steps converge.
  int pose_refine_iterations = 5;
  // Ridge on the regression slopes (not the offset): lambda = regression_ridge * trace(X^T X) / q.
  // With n training instances and q close to n - 1 the least squares interpolates the descriptors
  // exactly; the light ridge damps only latent directions with little training spread (their
  // slopes would fit noise), and moves the well-supported ones by about this fraction.
  double regression_ridge = 1e-3;
  // The hands' places along their bars (GraspRegression::bar_fraction), measured on each training
  // cloud about its true grasp with these options (registration should use the same).
  BarRefinementOptions bars;
  double max_bar_fraction_spread = 0.1;  // largest standard deviation over a variant's instances
  // A mean fraction outside this range is not kept: a hand next to one end of the straight part
  // (a drill's grip under its trigger) is placed by that end, and a view that misses the part
  // ending it there would move the hand by the whole grip.
  double min_bar_fraction = 0.2, max_bar_fraction = 0.8;
  // Called after each instance's CPD (index into the instances, name, seconds; 0 for the
  // canonical), for progress output; empty: nothing is called.
  std::function<void(int index, const std::string& name, double cpd_seconds)> progress;
};

// One grasp variant's knowledge: canonical-space descriptor = offset + matrix * x, fitted on the
// training instances of that variant only.
struct GraspRegression {
  std::string variant;
  Eigen::VectorXd offset;  // kGraspDescriptorSize
  Eigen::MatrixXd matrix;  // kGraspDescriptorSize x q
  // Per hand (left, right): where along its bar's straight extent the palm contact lies, 0 at the
  // palm y's low end, 1 at its high end (BarRefinement::contactFraction), the mean over the
  // variant's training instances; NaN where the training clouds show no such bar, the instances
  // disagree by more than ShapeSpaceOptions::max_bar_fraction_spread or the hand sits near an
  // end (outside [min_bar_fraction, max_bar_fraction]), and then
  // registration does not move that hand along its bar.
  std::array<double, 2> bar_fraction = {std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::quiet_NaN()};
};

struct ShapeSpaceModel {
  // 2: anchored grasp knowledge; 3: per grasp variant; 4: the hands' places along their bars
  static constexpr int kFormatVersion = 4;
  std::string category;
  std::string canonical_instance;
  std::vector<std::string> training_instances;
  Eigen::MatrixXd canonical;  // M x 3, C (m, object frame)
  double beta = 0.0;          // m, kernel width of every field
  double rotation_radius = 0.0;  // m, warpGrasp's (ShapeSpaceOptions::rotation_radius)
  CpdNormalisation normalisation;  // the one the CPD ran in (metric -> normalised)
  // Latent space over the flattened metric W (3M, row-major x y z per point): W = mean + basis x.
  Eigen::VectorXd w_mean;
  Eigen::MatrixXd w_basis;          // 3M x q, orthonormal columns (PCA-EM's principal axes)
  Eigen::VectorXd latent_variances; // q, the training latents' variances (the prior of registration)
  Eigen::VectorXd explained_ratio;  // q
  Eigen::MatrixXd training_latents; // n x q
  std::vector<AnchoredGrasp> canonical_grasps;  // per training instance, canonical space (Eq. 11)
  std::vector<std::string> grasp_variants;      // per training instance (TrainingInstance::grasp_variant)
  // Grasp knowledge, one regression per distinct variant (in order of first appearance).
  std::vector<GraspRegression> grasp_regressions;

  int latentDimension() const { return static_cast<int>(w_basis.cols()); }
  Eigen::MatrixXd weights(const Eigen::VectorXd& x) const;  // W(x), M x 3
  DeformationField field(const Eigen::VectorXd& x) const;   // C, W(x), beta
  Eigen::MatrixXd shape(const Eigen::VectorXd& x) const;    // C + G W(x), M x 3
  // The grasp variant for latent x (index into grasp_regressions): the variant of the nearest
  // training latent (Euclidean in x, i.e. in metres of W: the large shape modes decide, which is
  // where parts like a side handle show).
  int graspVariant(const Eigen::VectorXd& x) const;
  // The regression of `variant` at x (canonical space); variant < 0: graspVariant(x).
  AnchoredGrasp canonicalGrasp(const Eigen::VectorXd& x, int variant = -1) const;
  // The control poses for latent x in the object's own frame: the regressed canonical anchors
  // warped by the field (Eq. 2, 4), re-orthonormalised, the hands at their offsets.
  ControlPoses transferGrasp(const Eigen::VectorXd& x, double axis_length = 0.01, int variant = -1) const;
};

enum class TrainStatus { kTrained, kInvalidInput, kFailed };
struct TrainResult {
  TrainStatus status = TrainStatus::kInvalidInput;
  std::string reason;
  ShapeSpaceModel model;
  std::vector<double> cpd_seconds;  // per training instance (0 for the canonical)
  std::vector<int> cpd_iterations;  // per training instance (0 for the canonical)
  // The canonical choice's criterion per instance (m): its summed symmetric chamfer distance to
  // all others, or (CanonicalChoice::kCoverage) the summed mean distance of the others' points to
  // it; empty when options.canonical named the canonical.
  std::vector<double> chamfer_sums;
  // Accuracy of moving the control poses into canonical space: per instance, the largest
  // translation (m) and rotation (rad) error of the warped canonical anchors against the
  // instance's over its four control poses (ShapeSpaceOptions::inverse_newton_iterations).
  std::vector<double> inverse_error_m;
  std::vector<double> inverse_error_rad;
  // Per instance and hand (left, right): BarRefinement::contactFraction of its true grasp on its
  // cloud (NaN where no bar's both ends were found).
  std::vector<std::array<double, 2>> bar_fractions;
  double seconds = 0.0;
  bool ok() const { return status == TrainStatus::kTrained; }
};
// Needs >= 3 instances with finite, non-empty clouds; bad input comes back as kInvalidInput
// naming the instance.
TrainResult trainShapeSpace(const std::string& category, const std::vector<TrainingInstance>& instances,
                            const ShapeSpaceOptions& options = {});

// Versioned JSON ("format": "dualpick-shape-space", "version"). Throws std::runtime_error naming
// the file and the field on a missing, corrupt or wrong-version file; save writes atomically.
void saveShapeSpace(const ShapeSpaceModel& model, const std::string& path);
ShapeSpaceModel loadShapeSpace(const std::string& path);

}  // namespace dualpick::shape
