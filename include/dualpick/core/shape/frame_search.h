// The canonical frame of an object given in some other frame (a mesh file's axes and units, a
// sensor's cloud): which of its axes is up, which forward (towards a can's spout, a drill's
// chuck), and how many metres a unit is, found by registering the points against the category's
// shape space. Every axis-aligned rotation (24) at a few scales about the size the shape space
// expects is registered briefly; the best few go on at a finer scale. The refinement turns the
// object about its up axis only: an object standing on a table has its up along the table's
// normal, which a fit to a shape the family does not quite hold would tilt. The fit is judged by the same distance in every hypothesis (the registration's own
// energy depends on the sigma it ends at): the mean of each reconstructed model point's distance
// to the nearest given point and each given point's distance to the tangent plane of its
// nearest model point (the model's points lie about 1 cm apart).
//
// Confidence: 1 - best / alternative, where the alternative is the best-fitting hypothesis whose
// rotation differs from the best one's by more than `distinct_angle` (an up or forward axis
// confused). A mesh unlike the category or symmetric enough to fit two ways comes back as
// kNotConfident with the numbers that decided it.
// Ownership and threads: pure function of its arguments; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "dualpick/core/shape/registration.h"
#include "dualpick/core/shape/shape_space.h"

namespace dualpick::shape {

// Registration for points of the whole object: both directions of the energy, so the model's
// extent is pinned by the points (registration.h).
RegistrationOptions wholeObjectRegistration();

struct FrameSearchOptions {
  // Metres per unit of the points: the candidates lie in [min, max]; min == max fixes the scale.
  std::array<double, 2> scale_range = {1.0, 1.0};
  // The coarse scales: the shape space's mean size over the points' (root-mean-square radius
  // about the centroid, which no rotation changes) times these, clamped into scale_range.
  std::vector<double> scale_factors = {0.85, 1.0, 1.18};
  // Within the family's size spread a larger scale and a smaller latent fit alike: a common unit
  // (metres, centimetres, millimetres, inches) within unit_snap_ratio of the refined scale is
  // taken when its fit is at most unit_fit_tolerance (relative) worse.
  std::vector<double> unit_scales = {1.0, 0.01, 0.001, 0.0254};
  double unit_snap_ratio = 1.25;
  double unit_fit_tolerance = 0.05;
  // Files are mostly drawn along their axes: a refined rotation within this angle (rad) of the
  // axis-aligned one it started from is taken as that one.
  double axis_snap_angle = 0.1;
  int threads = 0;  // 0: the hardware's
  int refine_candidates = 3;   // distinct rotations refined after the coarse pass
  int scale_refine_steps = 6;  // golden-section steps on log(scale) per refined candidate
  int max_points = 400;        // registered: evenly subsampled (deterministic) to at most this
  int max_fit_points = 4000;   // the fit's points, subsampled the same way
  double distinct_angle = 0.785;  // rad: hypotheses this far apart count as another frame
  double min_confidence = 0.15;
  double max_fit_error = 0.012;   // m, of the best hypothesis
  int coarse_iterations = 12;     // EM iterations of each coarse registration
  RegistrationOptions registration = wholeObjectRegistration();
};

// One frame: canonical = rotation * (scale * p) - offset (p in the points' frame).
struct FrameHypothesis {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  // m, canonical: the registered frame's (a starting translation once the rotation is snapped)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  // The axis-aligned rotation it started from, as the points' axes ("x", "-y", ...) that become
  // canonical +z (up) and +x (forward).
  std::string up, forward;
  double fit_error = 0.0;  // m, after registration (see above)
  double off_axis_angle = 0.0;  // rad, of the refined rotation from its axis-aligned start
  bool axis_aligned = true;     // rotation is the axis-aligned start (snapped or never refined)
  Eigen::VectorXd latent;
};

enum class FrameSearchStatus { kFound, kNotConfident, kInvalidInput };
const char* toString(FrameSearchStatus status);

struct FrameSearchResult {
  FrameSearchStatus status = FrameSearchStatus::kInvalidInput;
  std::string reason;  // why it is not kFound
  bool ok() const { return status == FrameSearchStatus::kFound; }
  FrameHypothesis best;  // also set when kNotConfident
  double confidence = 0.0;
  double alternative_fit_error = 0.0;  // m, the best distinct hypothesis's
  std::vector<FrameHypothesis> coarse;  // every coarse hypothesis, best fit first
  double seconds = 0.0;
};

// points: N x 3 on the object's whole surface (a mesh's samples, a merged multi-view cloud), in
// their own frame and units. Bad input (too few or non-finite points, a bad scale range or
// option) comes back as kInvalidInput naming it.
FrameSearchResult findFrame(const ShapeSpaceModel& model, const Eigen::MatrixXd& points,
                            const FrameSearchOptions& options = {});

// The 24 rotations that take coordinate axes to coordinate axes, each with the names of the
// axes that become +z and +x (objects::canonicalRotation's convention).
struct AxisRotation {
  Eigen::Matrix3d rotation;
  std::string up, forward;
};
std::vector<AxisRotation> axisAlignedRotations();

}  // namespace dualpick::shape
