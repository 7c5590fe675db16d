// Training of a category shape space (RA-L 2018 §III-A..D, Algorithm 1): canonical choice and
// down-sampling, one CPD per training instance in the canonical's normalisation, PCA-EM of the
// flattened metric W, and the grasp knowledge (Eq. 11 inverse field, linear regression).
//
// Choices (see also shape_space.h):
//  - Canonical: options.canonical by name, else the medoid under the summed symmetric chamfer
//    distance (mean nearest-neighbour distance A -> B plus B -> A, Euclidean, in metres) of
//    every instance to all others, the clouds compared as they are in the object frame (the
//    categories share their canonical frame, so no alignment). Ties: the first in input order.
//  - Down-sampling: objects::voxelDownsample (PCL's VoxelGrid, deterministic) with the leaf that
//    brings the count closest to options.canonical_points, found by bisection of the leaf on a
//    log scale (the count falls as the leaf grows). A cloud already at or below the target is
//    kept as it is.
//  - CPD: targets and template both normalised by the canonical cloud's centroid and RMS radius,
//    nonRigidCpd with normalise = false, then W_metric = scale W_norm, beta_metric = scale beta,
//    so v(z) = G_{beta_metric}(z, C) W_metric in metres (every W_i shares G(C, C), Eq. 8). The
//    canonical contributes W = 0.
//  - Latent space: PCA-EM of the n x 3M matrix with q = n - 1 (the rank of centred data), then
//    the fewest components holding options.variance_fraction of the variance are kept.
//  - Grasp knowledge: control poses anchored at the points their hands hold (AnchoredGrasp), the
//    anchors into canonical space with each instance's own CPD field: Eq. 11 (options.inverse) as the start of a Levenberg-Marquardt solve of warp(z) = o, the
//    rotation refined so that warpPose gives back the instance's pose (shape_space.h,
//    ShapeSpaceOptions); then descriptor = offset + A x by ridge least squares.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/shape/gaussian_kernel.h"
#include "dualpick/core/shape/shape_space.h"

namespace dualpick::shape {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

TrainResult invalid(const std::string& reason) {
  TrainResult r;
  r.status = TrainStatus::kInvalidInput;
  r.reason = reason;
  return r;
}

TrainResult failed(TrainResult r, const std::string& reason) {
  r.status = TrainStatus::kFailed;
  r.reason = reason;
  r.model = ShapeSpaceModel{};
  return r;
}

bool finitePose(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

bool finitePoses(const ControlPoses& p) {
  return finitePose(p.left_pregrasp) && finitePose(p.left_grasp) && finitePose(p.right_pregrasp) &&
         finitePose(p.right_grasp);
}

// Nearest-neighbour distances from each row of A to the rows of B through a uniform grid on B
// (cells of about one point spacing): exact, and O(K) per query instead of O(|B|) brute force.
class NearestGrid {
 public:
  explicit NearestGrid(const Eigen::MatrixXd& B) : B_(B) {
    lo_ = B.colwise().minCoeff().transpose();
    const Eigen::Vector3d extent = B.colwise().maxCoeff().transpose() - lo_;
    // About one point per cell for a cloud filling its box, a few for a surface cloud.
    const double n = static_cast<double>(B.rows());
    cell_ = std::max(extent.maxCoeff() / std::cbrt(n), 1e-9);
    for (int k = 0; k < 3; ++k) dims_[k] = static_cast<int>(std::floor(extent[k] / cell_)) + 1;
    const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    start_.assign(cells + 1, 0);
    std::vector<std::size_t> cell_of(static_cast<std::size_t>(B.rows()));
    for (Eigen::Index i = 0; i < B.rows(); ++i) {
      cell_of[static_cast<std::size_t>(i)] = flat(cellOf(B(i, 0), 0), cellOf(B(i, 1), 1), cellOf(B(i, 2), 2));
      ++start_[cell_of[static_cast<std::size_t>(i)] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    order_.resize(static_cast<std::size_t>(B.rows()));
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (Eigen::Index i = 0; i < B.rows(); ++i) order_[fill[cell_of[static_cast<std::size_t>(i)]]++] = i;
  }

  double distance(const Eigen::Vector3d& q) const {
    using I = long long;
    I c[3];
    for (int k = 0; k < 3; ++k) {
      // Unclamped cell index of q (may lie off the grid); the clamp only guards the conversion.
      c[k] = static_cast<I>(std::clamp(std::floor((q[k] - lo_[k]) / cell_), -1e15, 1e15));
    }
    // Shells (Chebyshev index distance r from c) below r0 hold no grid cell; beyond r_max none.
    I r0 = 0, r_max = 0;
    for (int k = 0; k < 3; ++k) {
      const I last = dims_[k] - 1;
      r0 = std::max({r0, -c[k], c[k] - last});
      r_max = std::max({r_max, std::abs(c[k]), std::abs(last - c[k])});
    }
    double best2 = std::numeric_limits<double>::infinity();
    for (I r = r0; r <= r_max; ++r) {
      I a[3], b[3];
      for (int k = 0; k < 3; ++k) {
        a[k] = std::max<I>(c[k] - r, 0);
        b[k] = std::min<I>(c[k] + r, dims_[k] - 1);
      }
      for (I x = a[0]; x <= b[0]; ++x)
        for (I y = a[1]; y <= b[1]; ++y)
          for (I z = a[2]; z <= b[2]; ++z) {
            // Only the shell itself (the cells inside it were searched before).
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
            const std::size_t f = flat(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z));
            for (std::size_t j = start_[f]; j < start_[f + 1]; ++j)
              best2 = std::min(best2, (B_.row(order_[j]).transpose() - q).squaredNorm());
          }
      // Every unsearched cell (index distance >= r + 1) is at least r * cell_ away from q.
      const double bound = static_cast<double>(r) * cell_;
      if (best2 <= bound * bound) break;
    }
    return std::sqrt(best2);
  }

 private:
  int cellOf(double v, int k) const {
    return std::clamp(static_cast<int>(std::floor((v - lo_[k]) / cell_)), 0, dims_[k] - 1);
  }
  std::size_t flat(int x, int y, int z) const {
    return (static_cast<std::size_t>(x) * dims_[1] + static_cast<std::size_t>(y)) * dims_[2] + static_cast<std::size_t>(z);
  }

  const Eigen::MatrixXd& B_;
  Eigen::Vector3d lo_;
  double cell_ = 1.0;
  int dims_[3] = {1, 1, 1};
  std::vector<std::size_t> start_;
  std::vector<Eigen::Index> order_;
};

double meanNearest(const Eigen::MatrixXd& A, const NearestGrid& grid_b) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) sum += grid_b.distance(A.row(i).transpose());
  return sum / static_cast<double>(A.rows());
}

// Summed symmetric chamfer distance of each cloud to all others.
std::vector<double> chamferSums(const std::vector<TrainingInstance>& instances, CanonicalChoice choice) {
  const std::size_t n = instances.size();
  std::vector<NearestGrid> grids;
  grids.reserve(n);
  for (const auto& t : instances) grids.emplace_back(t.cloud);
  std::vector<double> sums(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double j_to_i = meanNearest(instances[j].cloud, grids[i]);  // how well i covers j
      const double i_to_j = meanNearest(instances[i].cloud, grids[j]);
      if (choice == CanonicalChoice::kCoverage) {
        sums[i] += j_to_i;
        sums[j] += i_to_j;
      } else {
        sums[i] += i_to_j + j_to_i;
        sums[j] += i_to_j + j_to_i;
      }
    }
  return sums;
}

std::vector<Eigen::Vector3d> toPoints(const Eigen::MatrixXd& P) {
  std::vector<Eigen::Vector3d> v(static_cast<std::size_t>(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) v[static_cast<std::size_t>(i)] = P.row(i).transpose();
  return v;
}

Eigen::MatrixXd toMatrix(const std::vector<Eigen::Vector3d>& v) {
  Eigen::MatrixXd P(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return P;
}

// Voxel grid with the leaf whose count is closest to `target` (bisection on log(leaf)).
Eigen::MatrixXd downsampleTo(const Eigen::MatrixXd& cloud, int target) {
  if (cloud.rows() <= target) return cloud;
  const std::vector<Eigen::Vector3d> points = toPoints(cloud);
  const double diagonal = (cloud.colwise().maxCoeff() - cloud.colwise().minCoeff()).norm();
  if (!(diagonal > 0.0)) return cloud.topRows(1);  // all points coincide
  // hi: one voxel holds (nearly) everything; lo: small enough for about one point per voxel.
  double lo = std::log(diagonal * 1e-4), hi = std::log(diagonal);
  std::vector<Eigen::Vector3d> best;
  auto consider = [&](double log_leaf) {
    std::vector<Eigen::Vector3d> d;
    try {
      d = objects::voxelDownsample(points, std::exp(log_leaf));
    } catch (const std::invalid_argument&) {
      return static_cast<int>(points.size());  // more voxels than PCL can index: as fine as it gets
    }
    const auto gap = [&](std::size_t k) { return std::abs(static_cast<double>(k) - target); };
    if (best.empty() || gap(d.size()) < gap(best.size())) best = d;
    return static_cast<int>(d.size());
  };
  for (int step = 0; step < 24; ++step) {
    const double mid = 0.5 * (lo + hi);
    const int count = consider(mid);
    if (count == target) break;
    (count > target ? lo : hi) = mid;
  }
  return toMatrix(best);
}

Eigen::VectorXd flatten(const Eigen::MatrixXd& W) {
  Eigen::VectorXd w(3 * W.rows());
  for (Eigen::Index m = 0; m < W.rows(); ++m) w.segment<3>(3 * m) = W.row(m).transpose();
  return w;
}

double rotationError(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(A.linear().transpose() * B.linear())).angle();
}

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& A) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0.0) U.col(2) *= -1.0;
  return U * svd.matrixV().transpose();
}

// dv/dz = sum_m w_m g_m (c_m - z)^T / beta^2 (Eq. 4 and 5).
Eigen::Matrix3d displacementJacobian(const DeformationField& f, const Eigen::Vector3d& z) {
  const double b2 = f.beta() * f.beta();
  const Eigen::MatrixXd D = f.points().rowwise() - z.transpose();  // c_m - z
  const Eigen::VectorXd g = (-D.rowwise().squaredNorm().array() / (2.0 * b2)).exp().matrix();
  return f.weights().transpose() * g.asDiagonal() * D / b2;
}

constexpr double kInverseTolerance = 1e-10;  // m, |warp(z) - o| of a converged preimage

// Levenberg-Marquardt on r(z) = z + t v(z) - o from z (t = 1: the field; t < 1: continuation).
Eigen::Vector3d solveWarp(const DeformationField& f, const Eigen::Vector3d& o, Eigen::Vector3d z, int iterations,
                          double t = 1.0) {
  auto residual = [&](const Eigen::Vector3d& y) -> Eigen::Vector3d { return y + t * f.displacement(y) - o; };
  Eigen::Vector3d r = residual(z);
  double mu = 1e-6;
  for (int k = 0; k < iterations && r.norm() > kInverseTolerance; ++k) {
    const Eigen::Matrix3d J = Eigen::Matrix3d::Identity() + t * displacementJacobian(f, z);
    Eigen::Matrix3d A = J.transpose() * J;
    A.diagonal().array() += mu * (1.0 + A.diagonal().array());
    const Eigen::Vector3d candidate = z - A.ldlt().solve(J.transpose() * r);
    const Eigen::Vector3d rc = residual(candidate);
    if (rc.norm() < r.norm()) {
      z = candidate;
      r = rc;
      mu = std::max(mu / 5.0, 1e-12);
    } else {
      mu *= 10.0;
      if (mu > 1e12) break;
    }
  }
  return z;
}

// The preimage reached by growing the field from 0 to v (z(0) = o), tracked in kSteps solves.
Eigen::Vector3d continuationPreimage(const DeformationField& f, const Eigen::Vector3d& o, int iterations) {
  constexpr int kSteps = 20;
  Eigen::Vector3d z = o;
  for (int s = 1; s <= kSteps; ++s) z = solveWarp(f, o, z, iterations, static_cast<double>(s) / kSteps);
  return z;
}

// The canonical-space pose of T (object frame of the instance whose field is f): see
// ShapeSpaceOptions::inverse, inverse_newton_iterations, pose_refine_iterations.
Eigen::Isometry3d canonicalPose(const DeformationField& f, const Eigen::Isometry3d& T, const ShapeSpaceOptions& o) {
  const double h = o.pose_axis_length;
  Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
  if (o.inverse_newton_iterations == 0) {
    c = f.inverseWarpPose(T, h, o.inverse);
  } else {
    const Eigen::Vector3d p = T.translation();
    Eigen::Index nearest = 0;
    (f.warpedTemplate().rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
    // Starts in order: Eq. 11; the preimage of the nearest warped template point's position;
    // o itself; continuation from the zero field (always reaches a preimage where the others
    // end in a local minimum of |r|, but often a farther one, so it comes last).
    const Eigen::Vector3d starts[3] = {f.inverseWarp(p, o.inverse),
                                       p - f.templateDisplacements().row(nearest).transpose(), p};
    Eigen::Vector3d best = starts[0];
    double best_residual = std::numeric_limits<double>::infinity();
    for (int s = 0; s < 4; ++s) {
      const Eigen::Vector3d z = s < 3 ? solveWarp(f, p, starts[s], o.inverse_newton_iterations)
                                      : continuationPreimage(f, p, o.inverse_newton_iterations);
      const double residual = (f.warp(z) - p).norm();
      if (residual < best_residual) {
        best = z;
        best_residual = residual;
      }
      if (residual <= kInverseTolerance) break;
    }
    c.translation() = best;
    const Eigen::Matrix3d J = Eigen::Matrix3d::Identity() + displacementJacobian(f, best);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    c.linear() = lu.isInvertible() ? nearestRotation(lu.solve(T.linear())) : T.linear();
  }
  for (int step = 0; step < o.pose_refine_iterations; ++step) {
    const Eigen::Isometry3d back = f.warpPose(c, h);
    c.linear() = nearestRotation(c.linear() * back.linear().transpose() * T.linear());
  }
  return c;
}

// descriptor_i = offset + A x_i: centred ridge least squares (the slopes only). With one
// instance (or latents that do not spread) the slopes are zero and the offset is its descriptor.
bool fitGraspRegression(const Eigen::MatrixXd& X, const Eigen::MatrixXd& D, double ridge, GraspRegression& out) {
  const Eigen::Index q = X.cols();
  const Eigen::RowVectorXd x_mean = X.colwise().mean();
  const Eigen::RowVectorXd d_mean = D.colwise().mean();
  const Eigen::MatrixXd Xc = X.rowwise() - x_mean;
  const Eigen::MatrixXd Dc = D.rowwise() - d_mean;
  Eigen::MatrixXd XtX = Xc.transpose() * Xc;
  const double trace = XtX.trace();
  Eigen::MatrixXd At = Eigen::MatrixXd::Zero(q, D.cols());  // q x kGraspDescriptorSize
  if (trace > 0.0) {
    const double lambda = ridge * trace / static_cast<double>(q);
    XtX.diagonal().array() += std::max(lambda, 1e-15 * trace);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(XtX);
    At = ldlt.solve(Xc.transpose() * Dc);
    if (ldlt.info() != Eigen::Success || !At.allFinite()) return false;
  }
  out.matrix = At.transpose();
  out.offset = (d_mean - x_mean * At).transpose();
  return true;
}

}  // namespace

TrainResult trainShapeSpace(const std::string& category, const std::vector<TrainingInstance>& instances,
                            const ShapeSpaceOptions& options) {
  const Clock::time_point start = Clock::now();
  const int n = static_cast<int>(instances.size());
  // Input.
  if (n < 3) return invalid("trainShapeSpace: needs at least 3 training instances, got " + std::to_string(n));
  std::set<std::string> names;
  for (int i = 0; i < n; ++i) {
    const TrainingInstance& t = instances[static_cast<std::size_t>(i)];
    const std::string who = "instance " + std::to_string(i) + " '" + t.name + "'";
    if (t.name.empty()) return invalid("trainShapeSpace: instance " + std::to_string(i) + " has an empty name");
    if (!names.insert(t.name).second) return invalid("trainShapeSpace: " + who + ": duplicate name");
    if (t.cloud.rows() == 0) return invalid("trainShapeSpace: " + who + ": empty cloud");
    if (t.cloud.cols() != 3)
      return invalid("trainShapeSpace: " + who + ": cloud has " + std::to_string(t.cloud.cols()) + " columns, expected 3");
    if (!t.cloud.allFinite()) return invalid("trainShapeSpace: " + who + ": cloud has non-finite values");
    if (!finitePoses(t.grasp)) return invalid("trainShapeSpace: " + who + ": control poses have non-finite values");
    if (!t.left_anchor.allFinite() || !t.right_anchor.allFinite())
      return invalid("trainShapeSpace: " + who + ": grasp anchors have non-finite values");
  }
  if (options.canonical_points < 4)
    return invalid("trainShapeSpace: options.canonical_points must be >= 4, got " + std::to_string(options.canonical_points));
  if (!(options.variance_fraction > 0.0 && options.variance_fraction <= 1.0))
    return invalid("trainShapeSpace: options.variance_fraction must be in (0, 1], got " +
                   std::to_string(options.variance_fraction));
  if (!(options.pose_axis_length > 0.0) || !std::isfinite(options.pose_axis_length))
    return invalid("trainShapeSpace: options.pose_axis_length must be positive, got " +
                   std::to_string(options.pose_axis_length));
  if (!(options.rotation_radius >= 0.0) || !std::isfinite(options.rotation_radius))
    return invalid("trainShapeSpace: options.rotation_radius must be >= 0, got " + std::to_string(options.rotation_radius));
  if (!(options.min_bar_fraction >= 0.0 && options.min_bar_fraction <= options.max_bar_fraction &&
        options.max_bar_fraction <= 1.0))
    return invalid("trainShapeSpace: options.min_bar_fraction / max_bar_fraction must be 0 <= min <= max <= 1, got " +
                   std::to_string(options.min_bar_fraction) + " / " + std::to_string(options.max_bar_fraction));
  if (!(options.max_bar_fraction_spread >= 0.0))
    return invalid("trainShapeSpace: options.max_bar_fraction_spread must be >= 0, got " +
                   std::to_string(options.max_bar_fraction_spread));
  if (!(options.regression_ridge >= 0.0) || !std::isfinite(options.regression_ridge))
    return invalid("trainShapeSpace: options.regression_ridge must be >= 0, got " +
                   std::to_string(options.regression_ridge));
  if (options.pca.standardise)
    return invalid("trainShapeSpace: options.pca.standardise is not supported (the model stores W = mean + basis x "
                   "in metres)");
  if (!(options.inverse.bandwidth >= 0.0) || !std::isfinite(options.inverse.bandwidth) ||
      options.inverse.refine_iterations < 0 || options.inverse_newton_iterations < 0 ||
      options.pose_refine_iterations < 0)
    return invalid("trainShapeSpace: options.inverse out of range");

  TrainResult result;
  result.cpd_seconds.assign(static_cast<std::size_t>(n), 0.0);
  result.cpd_iterations.assign(static_cast<std::size_t>(n), 0);
  result.inverse_error_m.assign(static_cast<std::size_t>(n), 0.0);
  result.inverse_error_rad.assign(static_cast<std::size_t>(n), 0.0);

  // Canonical.
  int canonical = -1;
  if (!options.canonical.empty()) {
    for (int i = 0; i < n; ++i)
      if (instances[static_cast<std::size_t>(i)].name == options.canonical) canonical = i;
    if (canonical < 0)
      return invalid("trainShapeSpace: options.canonical '" + options.canonical + "' is not a training instance");
  } else {
    result.chamfer_sums = chamferSums(instances, options.canonical_choice);
    canonical = static_cast<int>(std::min_element(result.chamfer_sums.begin(), result.chamfer_sums.end()) -
                                 result.chamfer_sums.begin());
  }
  ShapeSpaceModel& model = result.model;
  model.category = category;
  model.canonical_instance = instances[static_cast<std::size_t>(canonical)].name;
  for (const auto& t : instances) model.training_instances.push_back(t.name);
  const Eigen::MatrixXd C = downsampleTo(instances[static_cast<std::size_t>(canonical)].cloud, options.canonical_points);
  model.canonical = C;
  const Eigen::Index M = C.rows();

  // One normalisation for every field: the canonical's centroid and RMS radius.
  CpdNormalisation& norm = model.normalisation;
  norm.mean = C.colwise().mean().transpose();
  norm.scale = std::sqrt((C.rowwise() - norm.mean.transpose()).squaredNorm() / static_cast<double>(M));
  if (!(norm.scale > 0.0))
    return invalid("trainShapeSpace: canonical instance '" + model.canonical_instance + "' has a degenerate cloud");
  model.beta = options.cpd.beta * norm.scale;
  model.rotation_radius = options.rotation_radius;
  auto normalised = [&](const Eigen::MatrixXd& P) -> Eigen::MatrixXd {
    return (P.rowwise() - norm.mean.transpose()) / norm.scale;
  };
  const Eigen::MatrixXd Cn = normalised(C);
  NonRigidCpdOptions cpd = options.cpd;
  cpd.normalise = false;

  // CPD per instance; Y holds the flattened metric W, one row per instance.
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, 3 * M);
  for (int i = 0; i < n; ++i) {
    const TrainingInstance& t = instances[static_cast<std::size_t>(i)];
    if (i != canonical) {
      const NonRigidCpdResult r = nonRigidCpd(normalised(t.cloud), Cn, cpd);
      if (!r.ok())
        return failed(std::move(result), "trainShapeSpace: CPD of instance '" + t.name + "' failed (" +
                                             toString(r.status) + "): " + r.reason);
      Y.row(i) = (norm.scale * flatten(r.W)).transpose();
      result.cpd_seconds[static_cast<std::size_t>(i)] = r.seconds;
      result.cpd_iterations[static_cast<std::size_t>(i)] = r.iterations;
    }
    if (options.progress) options.progress(i, t.name, result.cpd_seconds[static_cast<std::size_t>(i)]);
  }

  // Latent space.
  const PcaEmResult pca = pcaEm(Y, n - 1, options.pca);
  if (!pca.ok())
    return failed(std::move(result), "trainShapeSpace: PCA-EM failed (" + std::string(toString(pca.status)) + "): " +
                                         pca.reason);
  if (!(pca.total_variance > 0.0) || !pca.explained_ratio.allFinite())
    return failed(std::move(result), "trainShapeSpace: the training deformations have no variance (identical shapes?)");
  const int q = chooseComponents(pca.explained_ratio, options.variance_fraction);
  model.w_mean = pca.mean;
  model.w_basis = pca.basis.leftCols(q);
  model.latent_variances = pca.variances.head(q);
  model.explained_ratio = pca.explained_ratio.head(q);
  model.training_latents = (Y.rowwise() - pca.mean.transpose()) * model.w_basis;

  // Grasp knowledge: every instance's anchored control poses in canonical space by its own field.
  Eigen::MatrixXd D(n, kGraspDescriptorSize);
  for (int i = 0; i < n; ++i) {
    const TrainingInstance& t = instances[static_cast<std::size_t>(i)];
    Eigen::MatrixXd W(M, 3);
    for (Eigen::Index m = 0; m < M; ++m) W.row(m) = Y.block<1, 3>(i, 3 * m);
    const DeformationField field(C, W, model.beta);
    const AnchoredGrasp g = anchorGrasp(t.grasp, t.left_anchor, t.right_anchor);
    AnchoredGrasp c = g;
    const Eigen::Isometry3d* in[4] = {&g.anchors.left_pregrasp, &g.anchors.left_grasp, &g.anchors.right_pregrasp,
                                      &g.anchors.right_grasp};
    Eigen::Isometry3d* out[4] = {&c.anchors.left_pregrasp, &c.anchors.left_grasp, &c.anchors.right_pregrasp,
                                 &c.anchors.right_grasp};
    for (int k = 0; k < 4; ++k) {
      *out[k] = canonicalPose(field, *in[k], options);
      if (options.rotation_radius > 0.0)  // the exact inverse of warpGrasp's turn
        out[k]->linear() = field.localRotation(out[k]->translation(), options.rotation_radius).transpose() * in[k]->linear();
    }
    const AnchoredGrasp back_grasp = warpGrasp(field, c, options.rotation_radius, options.pose_axis_length);
    const Eigen::Isometry3d* backs[4] = {&back_grasp.anchors.left_pregrasp, &back_grasp.anchors.left_grasp,
                                         &back_grasp.anchors.right_pregrasp, &back_grasp.anchors.right_grasp};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Isometry3d& back = *backs[k];
      auto& em = result.inverse_error_m[static_cast<std::size_t>(i)];
      auto& er = result.inverse_error_rad[static_cast<std::size_t>(i)];
      em = std::max(em, (back.translation() - in[k]->translation()).norm());
      er = std::max(er, rotationError(back, *in[k]));
    }
    model.canonical_grasps.push_back(c);
    D.row(i) = toDescriptor(c).transpose();
  }
  // Where each hand holds its bar, along the bar: measured on the instance's own cloud.
  for (int i = 0; i < n; ++i) {
    const TrainingInstance& t = instances[static_cast<std::size_t>(i)];
    const AnchoredGrasp g = anchorGrasp(t.grasp, t.left_anchor, t.right_anchor);
    result.bar_fractions.push_back(
        {refineBarGrasp(t.cloud, t.grasp.left_grasp, g.anchor_in_hand[1], options.bars).contactFraction(),
         refineBarGrasp(t.cloud, t.grasp.right_grasp, g.anchor_in_hand[3], options.bars).contactFraction()});
  }
  // One regression per grasp variant, on that variant's instances only.
  for (const TrainingInstance& t : instances) model.grasp_variants.push_back(t.grasp_variant);
  for (const std::string& variant : model.grasp_variants) {
    bool known = false;
    for (const GraspRegression& r : model.grasp_regressions) known = known || r.variant == variant;
    if (known) continue;
    std::vector<Eigen::Index> rows;
    for (int i = 0; i < n; ++i)
      if (model.grasp_variants[static_cast<std::size_t>(i)] == variant) rows.push_back(i);
    GraspRegression r;
    r.variant = variant;
    if (!fitGraspRegression(model.training_latents(rows, Eigen::all), D(rows, Eigen::all), options.regression_ridge, r))
      return failed(std::move(result), "trainShapeSpace: the grasp regression of variant '" + variant + "' is singular");
    // A convention of the variant only when most of its instances show it and agree on it.
    for (std::size_t hand = 0; hand < 2; ++hand) {
      std::vector<double> f;
      for (const Eigen::Index i : rows)
        if (const double v = result.bar_fractions[static_cast<std::size_t>(i)][hand]; !std::isnan(v)) f.push_back(v);
      if (2 * f.size() <= rows.size()) continue;
      double mean = 0.0, var = 0.0;
      for (const double v : f) mean += v / static_cast<double>(f.size());
      for (const double v : f) var += (v - mean) * (v - mean) / static_cast<double>(f.size());
      if (std::sqrt(var) <= options.max_bar_fraction_spread && mean >= options.min_bar_fraction &&
          mean <= options.max_bar_fraction)
        r.bar_fraction[hand] = mean;
    }
    model.grasp_regressions.push_back(std::move(r));
  }

  result.status = TrainStatus::kTrained;
  result.reason.clear();
  result.seconds = secondsSince(start);
  return result;
}

const char* toString(CanonicalChoice choice) {
  switch (choice) {
    case CanonicalChoice::kSymmetricChamfer: return "symmetric_chamfer";
    case CanonicalChoice::kCoverage: return "coverage";
  }
  return "?";
}

CanonicalChoice canonicalChoiceFromString(const std::string& name) {
  for (const CanonicalChoice c : {CanonicalChoice::kSymmetricChamfer, CanonicalChoice::kCoverage})
    if (name == toString(c)) return c;
  throw std::invalid_argument("canonical choice '" + name + "': must be 'symmetric_chamfer' or 'coverage'");
}

}  // namespace dualpick::shape
