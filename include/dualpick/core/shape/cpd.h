// Coherent Point Drift (Myronenko & Song, TPAMI 2010), the registration under RA-L 2018's shape
// space (Rodriguez & Behnke, Sec. III-B): a GMM whose centroids are the template points Y (M x 3)
// is fitted by EM to the target points X (N x 3).
//  - nonRigidCpd: T(Y) = Y + G W (Eq. 2, 4, 8), E-step posteriors with an outlier weight w
//    (Eq. 6), M-step (G + lambda sigma^2 d(P1)^-1) W = d(P1)^-1 P X - Y (Eq. 7), the sigma^2
//    update of the CPD paper; optionally with the CPD paper's low-rank kernel G ~ Q Lambda Q^T.
//  - rigidCpd: T(Y) = s R Y + t (the CPD paper's rigid case), for pose refinement.
//
// Normalisation (options.normalise, default on): both clouds are shifted by the template's
// mean and divided by the template's RMS radius s = sqrt(sum |y_i - mean|^2 / M) -- the
// template's normalisation for both, not each cloud its own. beta, lambda and sigma2_init are
// then "in normalised units" as in RA-L. Using one shared similarity keeps the displacement
// field a pure kernel field in metric units: Y + s G_beta(Yn, Yn) Wn = Y + G_{beta s}(Y, Y) (s Wn),
// so results carry beta_metric = beta * s and W_metric = s * Wn, and v(z) = G(z, Y) W holds in
// metres for any z (per-cloud normalisations would add an affine term outside G W). It also
// gives all W of one template the same units, which the shape space's PCA needs. The target's
// placement is not normalised away: the caller pre-aligns it (RA-L: canonical pose).
//
// Speed: the E-step is O(MN), evaluated in column blocks of the target that stay in cache. The
// exact M-step is a Cholesky factorisation per iteration, O(M^3) (about 0.08 s at M = 1500 on
// one core of the 2-core EPYC: 50 iterations of 1500 x 1500 take about 4 s); with low_rank = K > 0
// the kernel's K largest eigenpairs are found once (randomised subspace iteration with one power
// step, seeded) and every M-step is O(M K^2) by Woodbury (1500 x 1500, K = 100, 50 iterations:
// about 0.6 s). With beta = 1 (normalised) the kernel needs K ~ 100 at M = 1500 to match
// the exact result to 1e-6 m; eigenpairs below 1e-10 of the largest are dropped.
//
// Errors: bad input (empty clouds, non-finite values, column counts, nonsense options) is not
// thrown; it comes back as CpdStatus::kInvalidInput with a reason naming it.
// Ownership and threads: pure functions of their arguments; thread-safe; results by value.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "dualpick/core/shape/deformation_field.h"

namespace dualpick::shape {

enum class CpdStatus {
  kConverged,      // relative change of the objective below tolerance, or sigma^2 at its floor
  kMaxIterations,  // max_iterations M-steps done (the result is the last iterate)
  kTimeLimit,      // max_seconds reached (the result is the last iterate)
  kInvalidInput,   // nothing computed
  kDegenerate,     // the posteriors vanished (no target point explained by the template)
};
const char* toString(CpdStatus status);

// Shift and scale applied to both clouds: normalised = (metric - mean) / scale.
struct CpdNormalisation {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

struct NonRigidCpdOptions {
  double beta = 1.0;          // kernel width (normalised units), RA-L
  double lambda = 3.0;        // regularisation weight, RA-L
  double sigma2_init = 0.01;  // initial sigma^2 (normalised units), RA-L; 0 -> estimated from the data
                              // as in the CPD paper: sum_mn |x_n - y_m|^2 / (D M N)
  double w = 0.0;             // outlier weight, [0, 1); 0.0-0.1 is the useful range
  int max_iterations = 150;
  double tolerance = 1e-5;  // on |L_k - L_{k-1}| / |L_{k-1}| of the objective (CPD paper); 0 -> run all
  double max_seconds = 0.0;  // wall-clock cap, 0 -> none
  bool normalise = true;     // see the header comment; off: the metric clouds as they are, and then
                             // beta is in m, sigma2_init in m^2 and lambda in 1/m^2 (lambda sigma^2
                             // is dimensionless in Eq. 7)
  int low_rank = 0;          // K > 0: K largest kernel eigenpairs (K >= M: exact); 0: exact kernel
  unsigned seed = 1;         // of the low-rank eigensolver's random start
};

struct NonRigidCpdResult {
  CpdStatus status = CpdStatus::kInvalidInput;
  std::string reason;  // empty when converged
  int iterations = 0;  // M-steps done
  double sigma2 = 0.0;             // final sigma^2 in metric units (m^2)
  double sigma2_normalised = 0.0;  // the same in normalised units (= sigma2 / scale^2)
  CpdNormalisation normalisation;
  // M x 3 kernel weights in metric units: v(z) = G_{field.beta()}(z, Y) W. Exact kernel: the
  // solution of Eq. 7, whose entries oscillate and grow as sigma^2 shrinks (metres for centimetre
  // displacements; the field itself stays smooth). Low rank: the minimum-norm W = Q Q^T W in the
  // span of the K eigenvectors, which gives the same G W on the template and much smaller entries.
  Eigen::MatrixXd W;
  Eigen::MatrixXd moved;  // M x 3, Y + G W = field.warpedTemplate()
  DeformationField field;  // Y, beta_metric, W
  int low_rank_used = 0;   // eigenpairs kept (0: exact kernel)
  double seconds = 0.0;    // wall-clock time of the call
  // A field is available (converged or stopped by a cap).
  bool ok() const {
    return status == CpdStatus::kConverged || status == CpdStatus::kMaxIterations || status == CpdStatus::kTimeLimit;
  }
};

// Registers template Y (M x 3) onto target X (N x 3). Measured behaviour (tests/core/shape):
// with RA-L's defaults a 0.35 m object deformed by up to 13 mm is recovered to 0.3 mm rms per
// point; displacements beyond the initial sigma (8 mm there) need sigma2_init = 0; on a half
// view the observed half fits but beta = 1 drags the unobserved half by centimetres (a stiffer
// beta = 2 keeps it within millimetres), CPD's known weakness that RA-L's latent registration
// addresses.
NonRigidCpdResult nonRigidCpd(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const NonRigidCpdOptions& options = {});

struct RigidCpdOptions {
  double sigma2_init = 0.0;  // normalised units; 0 -> estimated from the data (CPD paper)
  double w = 0.0;            // outlier weight, [0, 1)
  int max_iterations = 100;
  double tolerance = 1e-8;   // on the relative change of the objective; 0 -> run all
  double max_seconds = 0.0;  // 0 -> none
  bool normalise = true;     // the template's normalisation for both clouds (as non-rigid)
  bool estimate_scale = false;  // similarity (s free) instead of a rigid motion (s = 1)
};

struct RigidCpdResult {
  CpdStatus status = CpdStatus::kInvalidInput;
  std::string reason;
  int iterations = 0;
  // x ~ scale * R * y + t in metric units (T_target_template when scale = 1).
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;
  double sigma2 = 0.0;             // m^2
  double sigma2_normalised = 0.0;
  CpdNormalisation normalisation;
  Eigen::MatrixXd moved;  // M x 3, scale * R * y + t
  double seconds = 0.0;
  bool ok() const {
    return status == CpdStatus::kConverged || status == CpdStatus::kMaxIterations || status == CpdStatus::kTimeLimit;
  }
  // scale * R and t as one transform (an isometry when scale = 1).
  Eigen::Affine3d transform() const;
};

// Registers template Y (M x 3) onto target X (N x 3), starting from the identity.
RigidCpdResult rigidCpd(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const RigidCpdOptions& options = {});

}  // namespace dualpick::shape
