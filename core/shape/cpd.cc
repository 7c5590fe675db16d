#include "dualpick/core/shape/cpd.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "dualpick/core/shape/gaussian_kernel.h"

namespace dualpick::shape {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDim = 3.0;
constexpr Eigen::Index kBlockElements = 1 << 16;  // E-step: posterior entries per target block (512 KiB)
constexpr double kExpCutoff = 40.0;  // posterior terms below exp(-40) = 4e-18 of a column's largest are 0
constexpr double kSigma2Floor = 1e-8;       // relative to the squared RMS radius of the (normalised) template
constexpr double kMinPosteriorMass = 1e-12;  // 1^T P 1 below this: degenerate
constexpr double kMinP1 = 1e-100;           // floor of d(P1) in the symmetric exact M-step
constexpr int kLowRankOversampling = 10;    // extra columns of the randomised eigensolver
constexpr int kLowRankPowerIterations = 1;  // subspace iterations before Rayleigh-Ritz
constexpr double kLowRankRelativeEigenvalue = 1e-10;  // eigenpairs below this * largest are dropped
constexpr double kCholeskyJitter = 1e-12;   // relative to the largest diagonal, on a failed factorisation

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Empty when fine, else why (naming the cloud).
std::string invalidClouds(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  if (X.rows() == 0) return "target X is empty";
  if (Y.rows() == 0) return "template Y is empty";
  if (X.cols() != 3) return "target X has " + std::to_string(X.cols()) + " columns, expected 3";
  if (Y.cols() != 3) return "template Y has " + std::to_string(Y.cols()) + " columns, expected 3";
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    if (!X.row(i).allFinite()) return "target X has a non-finite value in row " + std::to_string(i);
  for (Eigen::Index i = 0; i < Y.rows(); ++i)
    if (!Y.row(i).allFinite()) return "template Y has a non-finite value in row " + std::to_string(i);
  return {};
}

std::string invalidCommon(double sigma2_init, double w, int max_iterations, double tolerance, double max_seconds) {
  if (!(sigma2_init >= 0.0) || !std::isfinite(sigma2_init))
    return "options.sigma2_init must be >= 0 and finite, got " + num(sigma2_init);
  if (!(w >= 0.0 && w < 1.0)) return "options.w must be in [0, 1), got " + num(w);
  if (max_iterations < 1) return "options.max_iterations must be >= 1, got " + std::to_string(max_iterations);
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    return "options.tolerance must be >= 0 and finite, got " + num(tolerance);
  if (!(max_seconds >= 0.0) || !std::isfinite(max_seconds))
    return "options.max_seconds must be >= 0 and finite, got " + num(max_seconds);
  return {};
}

std::string invalidOptions(const NonRigidCpdOptions& o) {
  if (!(o.beta > 0.0) || !std::isfinite(o.beta)) return "options.beta must be positive and finite, got " + num(o.beta);
  if (!(o.lambda > 0.0) || !std::isfinite(o.lambda))
    return "options.lambda must be positive and finite, got " + num(o.lambda);
  if (o.low_rank < 0) return "options.low_rank must be >= 0, got " + std::to_string(o.low_rank);
  return invalidCommon(o.sigma2_init, o.w, o.max_iterations, o.tolerance, o.max_seconds);
}

std::string invalidOptions(const RigidCpdOptions& o) {
  return invalidCommon(o.sigma2_init, o.w, o.max_iterations, o.tolerance, o.max_seconds);
}

// The template's mean and RMS radius (or the identity when not normalising).
CpdNormalisation normalisationOf(const Eigen::MatrixXd& Y, bool normalise) {
  CpdNormalisation n;
  if (!normalise) return n;
  n.mean = Y.colwise().mean().transpose();
  n.scale = std::sqrt((Y.rowwise() - n.mean.transpose()).squaredNorm() / static_cast<double>(Y.rows()));
  return n;
}

Eigen::MatrixXd normalised(const Eigen::MatrixXd& P, const CpdNormalisation& n) {
  return (P.rowwise() - n.mean.transpose()) / n.scale;
}

// CPD paper: sigma^2 = sum_mn |x_n - y_m|^2 / (D M N).
double estimateSigma2(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  const double m = static_cast<double>(Y.rows());
  const double n = static_cast<double>(X.rows());
  const double sum = m * X.squaredNorm() + n * Y.squaredNorm() - 2.0 * X.colwise().sum().dot(Y.colwise().sum());
  return std::max(sum, 0.0) / (kDim * m * n);
}

double logAddExp(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

struct Posteriors {
  Eigen::VectorXd p1;   // M: P 1
  Eigen::VectorXd pt1;  // N: P^T 1
  Eigen::MatrixXd px;   // M x 3: P X
  double np = 0.0;      // 1^T P 1
  double nll = 0.0;     // -sum_n log(sum_m exp(-|x_n - t_m|^2 / (2 sigma^2)) + c)
};

// The E-step (Eq. 6 with the CPD paper's outlier constant c = (2 pi sigma^2)^(D/2) w/(1-w) M/N;
// RA-L's Eq. 6 prints it without the M). P is never stored: blocks of target columns are
// evaluated, normalised and reduced into P1, P^T 1 and P X while they are in cache. Every column
// is evaluated relative to its nearest centroid, so tiny sigma^2 or distant points give finite
// posteriors (an unexplained point gets a zero column instead of 0/0).
class EStep {
 public:
  explicit EStep(const Eigen::MatrixXd& X) : X_(X), x_norms_(X.rowwise().squaredNorm()) {}

  void run(const Eigen::MatrixXd& T, double sigma2, double w, Posteriors& out) {
    const Eigen::Index m = T.rows();
    const Eigen::Index n = X_.rows();
    const double inv = 0.5 / sigma2;
    const double log_c = w > 0.0 ? 0.5 * kDim * std::log(2.0 * kPi * sigma2) + std::log(w / (1.0 - w)) +
                                       std::log(static_cast<double>(m) / static_cast<double>(n))
                                 : -std::numeric_limits<double>::infinity();
    const Eigen::VectorXd t_norms = T.rowwise().squaredNorm();
    out.p1.setZero(m);
    out.pt1.resize(n);
    out.px.setZero(m, 3);
    out.nll = 0.0;
    const Eigen::Index block = std::clamp<Eigen::Index>(kBlockElements / m, 1, n);
    K_.resize(m, block);
    for (Eigen::Index start = 0; start < n; start += block) {
      const Eigen::Index cols = std::min(block, n - start);
      auto K = K_.leftCols(cols);
      const auto Xb = X_.middleRows(start, cols);
      // |t_m|^2 - 2 t_m.x_n: the squared distance less |x_n|^2, constant per column.
      K.noalias() = -2.0 * T * Xb.transpose();
      K.colwise() += t_norms;
      mins_ = K.colwise().minCoeff();
      // exp(-(d - d_min) / 2 sigma^2), entries below exp(-kExpCutoff) of the column's largest set to
      // 0 without evaluating exp: once sigma is small most of P is negligible, and glibc's scalar
      // exp is as fast as Eigen's SSE2 packet exp here, which moreover slows down on denormals.
      for (Eigen::Index j = 0; j < cols; ++j) {
        double* col = K.col(j).data();
        const double nearest = mins_(j);
        const double cut = nearest + kExpCutoff / inv;
        for (Eigen::Index i = 0; i < m; ++i) {
          const double d = col[i];
          col[i] = d < cut ? std::exp((nearest - d) * inv) : 0.0;
        }
      }
      sums_ = K.colwise().sum();
      factors_.resize(cols);
      for (Eigen::Index j = 0; j < cols; ++j) {
        const double a = std::max(mins_(j) + x_norms_(start + j), 0.0) * inv;  // nearest |x - t|^2 / 2 sigma^2
        const double log_s = std::log(sums_(j));                                 // sums >= 1 (the nearest term)
        const double log_den = logAddExp(log_s, log_c + a);
        factors_(j) = std::exp(-log_den);
        out.pt1(start + j) = std::exp(log_s - log_den);
        out.nll += log_den - a;
      }
      K.array().rowwise() *= factors_.array();
      out.p1.noalias() += K.rowwise().sum();
      out.px.noalias() += K * Xb;
    }
    out.nll = -out.nll;
    out.np = out.pt1.sum();
  }

 private:
  const Eigen::MatrixXd& X_;
  Eigen::VectorXd x_norms_;
  Eigen::MatrixXd K_;
  Eigen::RowVectorXd mins_, sums_, factors_;
};

// sigma^2 = (tr(X^T d(P^T 1) X) - 2 tr((P X)^T T) + tr(T^T d(P1) T)) / (Np D).
double updateSigma2(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T, const Posteriors& p) {
  const double xx = p.pt1.dot(X.rowwise().squaredNorm());
  const double xt = p.px.cwiseProduct(T).sum();
  const double tt = p.p1.dot(T.rowwise().squaredNorm());
  return (xx - 2.0 * xt + tt) / (p.np * kDim);
}

Eigen::MatrixXd orthonormalColumns(const Eigen::MatrixXd& A) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  return qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), A.cols());
}

// The K largest eigenpairs of the symmetric PSD kernel G (randomised subspace iteration with
// Rayleigh-Ritz, Halko et al. 2011): Q (M x K', orthonormal), lambda (K', descending, > 0).
void lowRankEigen(const Eigen::MatrixXd& G, int k, unsigned seed, Eigen::MatrixXd& Q, Eigen::VectorXd& lambda) {
  const Eigen::Index m = G.rows();
  const Eigen::Index l = std::min<Eigen::Index>(m, k + kLowRankOversampling);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd omega(m, l);
  for (Eigen::Index j = 0; j < l; ++j)
    for (Eigen::Index i = 0; i < m; ++i) omega(i, j) = normal(rng);
  Eigen::MatrixXd Yr = G * omega;
  for (int it = 0; it < kLowRankPowerIterations; ++it) Yr.noalias() = G * orthonormalColumns(Yr);
  const Eigen::MatrixXd Qr = orthonormalColumns(Yr);
  Eigen::MatrixXd B = Qr.transpose() * (G * Qr);
  B = 0.5 * (B + B.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B);
  const Eigen::VectorXd& values = eig.eigenvalues();  // ascending
  const double largest = values(l - 1);
  Eigen::Index kept = 0;
  while (kept < k && kept < l && values(l - 1 - kept) > kLowRankRelativeEigenvalue * largest) ++kept;
  Q.resize(m, kept);
  lambda.resize(kept);
  for (Eigen::Index j = 0; j < kept; ++j) {
    lambda(j) = values(l - 1 - j);
    Q.col(j) = Qr * eig.eigenvectors().col(l - 1 - j);
  }
}

// Exact M-step, Eq. 7 in the symmetric form (D^1/2 G D^1/2 + lambda sigma^2 I) U = D^1/2 (D^-1 P X - Y),
// W = D^1/2 U, with D = d(P1): positive definite with eigenvalues >= lambda sigma^2 and no
// division by a vanishing P1. A is the M x M workspace (overwritten by the factor).
bool exactMStep(const Eigen::MatrixXd& G, const Eigen::MatrixXd& Yn, const Posteriors& p, double lambda_sigma2,
                Eigen::MatrixXd& A, Eigen::MatrixXd& W) {
  const Eigen::VectorXd sd = p.p1.cwiseMax(kMinP1).cwiseSqrt();
  Eigen::MatrixXd rhs = p.px;
  rhs.array().colwise() /= sd.array();
  rhs -= sd.asDiagonal() * Yn;
  for (int attempt = 0; attempt < 2; ++attempt) {
    A = G;
    A.array().colwise() *= sd.array();
    A.array().rowwise() *= sd.transpose().array();
    const double jitter = attempt == 0 ? 0.0 : kCholeskyJitter * A.diagonal().maxCoeff();
    A.diagonal().array() += lambda_sigma2 + jitter;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(A);
    if (llt.info() != Eigen::Success) continue;
    W = sd.asDiagonal() * llt.solve(rhs);
    return W.allFinite();
  }
  return false;
}

// Low-rank M-step with G ~ Q Lambda Q^T: (D G + lambda sigma^2 I) W = P X - D Y restricted to the
// kernel's span gives Z = Q^T W = c (I + c Q^T D Q Lambda)^-1 Q^T F with c = 1 / (lambda sigma^2)
// and F = P X - D Y; solved in the symmetric form c Lambda^-1/2 S^-1 Lambda^1/2 Q^T F,
// S = I + c Lambda^1/2 Q^T D Q Lambda^1/2 (K x K). The returned W = Q Z is the minimum-norm
// solution, so that the exact kernel gives G W = Q Lambda Z on the template as well.
bool lowRankMStep(const Eigen::MatrixXd& Q, const Eigen::VectorXd& lambda, const Eigen::MatrixXd& Yn,
                  const Posteriors& p, double lambda_sigma2, Eigen::MatrixXd& Z) {
  const double c = 1.0 / lambda_sigma2;
  const Eigen::VectorXd sl = lambda.cwiseSqrt();
  const Eigen::MatrixXd F = p.px - p.p1.asDiagonal() * Yn;
  const Eigen::MatrixXd f = Q.transpose() * F;  // K x 3
  const Eigen::MatrixXd DQ = p.p1.asDiagonal() * Q;
  Eigen::MatrixXd S = Q.transpose() * DQ;  // K x K
  S = (c * sl.asDiagonal()) * S * sl.asDiagonal();
  S.diagonal().array() += 1.0;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return false;
  Z = c * (sl.cwiseInverse().asDiagonal() * llt.solve(sl.asDiagonal() * f));
  return Z.allFinite();
}

}  // namespace

const char* toString(CpdStatus status) {
  switch (status) {
    case CpdStatus::kConverged: return "converged";
    case CpdStatus::kMaxIterations: return "max_iterations";
    case CpdStatus::kTimeLimit: return "time_limit";
    case CpdStatus::kInvalidInput: return "invalid_input";
    case CpdStatus::kDegenerate: return "degenerate";
  }
  return "unknown";
}

NonRigidCpdResult nonRigidCpd(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const NonRigidCpdOptions& options) {
  const Clock::time_point start = Clock::now();
  NonRigidCpdResult result;
  result.reason = invalidClouds(X, Y);
  if (result.reason.empty()) result.reason = invalidOptions(options);
  if (!result.reason.empty()) return result;
  result.normalisation = normalisationOf(Y, options.normalise);
  const double scale = result.normalisation.scale;
  const double extent = std::sqrt((Y.rowwise() - Y.colwise().mean()).squaredNorm() / static_cast<double>(Y.rows()));
  if (!(extent > 0.0) || !(scale > 0.0)) {
    result.reason = "template Y has zero extent (all points equal)";
    return result;
  }
  const Eigen::MatrixXd Xn = normalised(X, result.normalisation);
  const Eigen::MatrixXd Yn = normalised(Y, result.normalisation);
  const double unit2 = (extent / scale) * (extent / scale);  // squared RMS radius of the working template
  const double sigma2_floor = kSigma2Floor * unit2;
  double sigma2 = options.sigma2_init > 0.0 ? options.sigma2_init : estimateSigma2(Xn, Yn);
  sigma2 = std::max(sigma2, sigma2_floor);

  const Eigen::Index m = Y.rows();
  const Eigen::MatrixXd G = gaussianKernel(Yn, Yn, options.beta);
  const bool low_rank = options.low_rank > 0 && options.low_rank < m;
  Eigen::MatrixXd Q, A, Z;
  Eigen::VectorXd lambda;
  if (low_rank) {
    lowRankEigen(G, options.low_rank, options.seed, Q, lambda);
    result.low_rank_used = static_cast<int>(Q.cols());
    Z = Eigen::MatrixXd::Zero(Q.cols(), 3);
  } else {
    A.resize(m, m);
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(m, 3);
  Eigen::MatrixXd GW = Eigen::MatrixXd::Zero(m, 3);
  Eigen::MatrixXd T = Yn;

  EStep estep(Xn);
  Posteriors post;
  double previous = 0.0;
  result.status = CpdStatus::kMaxIterations;
  for (;;) {
    estep.run(T, sigma2, options.w, post);
    if (!(post.np > kMinPosteriorMass)) {
      result.status = CpdStatus::kDegenerate;
      result.reason = "no target point is explained by the template (posterior mass " + num(post.np) + ")";
      break;
    }
    // sigma^2 relative to the template's squared extent, so that the criterion does not depend on units.
    const double objective = post.nll + 0.5 * kDim * post.np * std::log(sigma2 / unit2) +
                             0.5 * options.lambda * W.cwiseProduct(GW).sum();
    if (result.iterations > 0 && options.tolerance > 0.0 &&
        std::abs(objective - previous) <= options.tolerance * std::abs(previous)) {
      result.status = CpdStatus::kConverged;
      break;
    }
    previous = objective;
    if (result.iterations >= options.max_iterations) {
      result.reason = "max_iterations (" + std::to_string(options.max_iterations) + ") reached";
      break;
    }
    if (options.max_seconds > 0.0 && secondsSince(start) >= options.max_seconds) {
      result.status = CpdStatus::kTimeLimit;
      result.reason = "max_seconds (" + num(options.max_seconds) + " s) reached after " +
                      std::to_string(result.iterations) + " iterations";
      break;
    }
    const double lambda_sigma2 = options.lambda * sigma2;
    const bool solved = low_rank ? lowRankMStep(Q, lambda, Yn, post, lambda_sigma2, Z)
                                 : exactMStep(G, Yn, post, lambda_sigma2, A, W);
    if (!solved) {
      result.status = CpdStatus::kDegenerate;
      result.reason = "the M-step system could not be solved at sigma2 " + num(sigma2);
      break;
    }
    if (low_rank) {
      W.noalias() = Q * Z;
      GW.noalias() = Q * (lambda.asDiagonal() * Z);
    } else {
      GW.noalias() = G * W;
    }
    T = Yn + GW;
    ++result.iterations;
    sigma2 = updateSigma2(Xn, T, post);
    if (!(sigma2 > sigma2_floor)) {
      sigma2 = sigma2_floor;
      result.status = CpdStatus::kConverged;
      result.reason = "sigma2 reached its floor (exact fit)";
      break;
    }
  }

  result.sigma2_normalised = sigma2;
  result.sigma2 = sigma2 * scale * scale;
  result.W = scale * W;
  result.field = DeformationField(Y, result.W, options.beta * scale);
  result.moved = result.field.warpedTemplate();
  result.seconds = secondsSince(start);
  return result;
}

Eigen::Affine3d RigidCpdResult::transform() const {
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.linear() = scale * R;
  T.translation() = t;
  return T;
}

RigidCpdResult rigidCpd(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const RigidCpdOptions& options) {
  const Clock::time_point start = Clock::now();
  RigidCpdResult result;
  result.reason = invalidClouds(X, Y);
  if (result.reason.empty()) result.reason = invalidOptions(options);
  if (!result.reason.empty()) return result;
  result.normalisation = normalisationOf(Y, options.normalise);
  const double scale = result.normalisation.scale;
  const double extent = std::sqrt((Y.rowwise() - Y.colwise().mean()).squaredNorm() / static_cast<double>(Y.rows()));
  if (!(extent > 0.0) || !(scale > 0.0)) {
    result.reason = "template Y has zero extent (all points equal)";
    return result;
  }
  const Eigen::MatrixXd Xn = normalised(X, result.normalisation);
  const Eigen::MatrixXd Yn = normalised(Y, result.normalisation);
  const double unit2 = (extent / scale) * (extent / scale);  // squared RMS radius of the working template
  const double sigma2_floor = kSigma2Floor * unit2;
  double sigma2 = options.sigma2_init > 0.0 ? options.sigma2_init : estimateSigma2(Xn, Yn);
  sigma2 = std::max(sigma2, sigma2_floor);

  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;
  Eigen::MatrixXd T = Yn;
  EStep estep(Xn);
  Posteriors post;
  double previous = 0.0;
  result.status = CpdStatus::kMaxIterations;
  for (;;) {
    estep.run(T, sigma2, options.w, post);
    if (!(post.np > kMinPosteriorMass)) {
      result.status = CpdStatus::kDegenerate;
      result.reason = "no target point is explained by the template (posterior mass " + num(post.np) + ")";
      break;
    }
    const double objective = post.nll + 0.5 * kDim * post.np * std::log(sigma2 / unit2);
    if (result.iterations > 0 && options.tolerance > 0.0 &&
        std::abs(objective - previous) <= options.tolerance * std::abs(previous)) {
      result.status = CpdStatus::kConverged;
      break;
    }
    previous = objective;
    if (result.iterations >= options.max_iterations) {
      result.reason = "max_iterations (" + std::to_string(options.max_iterations) + ") reached";
      break;
    }
    if (options.max_seconds > 0.0 && secondsSince(start) >= options.max_seconds) {
      result.status = CpdStatus::kTimeLimit;
      result.reason = "max_seconds (" + num(options.max_seconds) + " s) reached after " +
                      std::to_string(result.iterations) + " iterations";
      break;
    }
    // M-step (CPD paper, rigid): weighted Procrustes on the posterior-weighted means.
    const Eigen::Vector3d mu_x = Xn.transpose() * post.pt1 / post.np;
    const Eigen::Vector3d mu_y = Yn.transpose() * post.p1 / post.np;
    const Eigen::Matrix3d Acov = post.px.transpose() * Yn - post.np * mu_x * mu_y.transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(Acov, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
    C(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    R = svd.matrixU() * C * svd.matrixV().transpose();
    const double tr_ar = Acov.cwiseProduct(R).sum();
    const double syy = post.p1.dot(Yn.rowwise().squaredNorm()) - post.np * mu_y.squaredNorm();
    const double sxx = post.pt1.dot(Xn.rowwise().squaredNorm()) - post.np * mu_x.squaredNorm();
    s = options.estimate_scale && syy > 0.0 ? tr_ar / syy : 1.0;
    t = mu_x - s * R * mu_y;
    T = (s * Yn * R.transpose()).rowwise() + t.transpose();
    ++result.iterations;
    sigma2 = (sxx - 2.0 * s * tr_ar + s * s * syy) / (post.np * kDim);
    if (!(sigma2 > sigma2_floor)) {
      sigma2 = sigma2_floor;
      result.status = CpdStatus::kConverged;
      result.reason = "sigma2 reached its floor (exact fit)";
      break;
    }
  }

  // x_n = s R y_n + t_n with z_n = (z - mean) / scale  =>  x = s R y + scale t_n + mean - s R mean.
  const Eigen::Vector3d& mean = result.normalisation.mean;
  result.R = R;
  result.scale = s;
  result.t = scale * t + mean - s * R * mean;
  result.sigma2_normalised = sigma2;
  result.sigma2 = sigma2 * scale * scale;
  result.moved = (s * Y * R.transpose()).rowwise() + result.t.transpose();
  result.seconds = secondsSince(start);
  return result;
}

}  // namespace dualpick::shape
