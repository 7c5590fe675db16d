#include "dualpick/core/shape/pca_em.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace dualpick::shape {
namespace {

constexpr double kConstantFeatureRelative = 1e-12;  // std below this * largest std: not standardised

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string invalidInput(const Eigen::MatrixXd& Y, int q, const PcaEmOptions& o) {
  if (Y.rows() < 2) return "Y must have at least 2 samples (rows), has " + std::to_string(Y.rows());
  if (Y.cols() < 1) return "Y has no features (columns)";
  for (Eigen::Index i = 0; i < Y.rows(); ++i)
    if (!Y.row(i).allFinite()) return "Y has a non-finite value in row " + std::to_string(i);
  const Eigen::Index q_max = std::min<Eigen::Index>(Y.rows() - 1, Y.cols());
  if (q < 1 || q > q_max)
    return "q must be in [1, " + std::to_string(q_max) + "] (min(n - 1, p)), got " + std::to_string(q);
  if (o.max_iterations < 1) return "options.max_iterations must be >= 1, got " + std::to_string(o.max_iterations);
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance))
    return "options.tolerance must be >= 0 and finite, got " + num(o.tolerance);
  return {};
}

// Orthonormal basis (p x q) of the column space of A (p x q, full column rank assumed; a
// deficient A still gives orthonormal columns).
Eigen::MatrixXd orthonormalColumns(const Eigen::MatrixXd& A) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  return qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), A.cols());
}

// Sine of the largest principal angle between span(Qa) and span(Qb) (orthonormal columns).
double subspaceDistance(const Eigen::MatrixXd& Qa, const Eigen::MatrixXd& Qb) {
  const Eigen::MatrixXd residual = Qb - Qa * (Qa.transpose() * Qb);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(residual.transpose() * residual, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
}

}  // namespace

const char* toString(PcaEmStatus status) {
  switch (status) {
    case PcaEmStatus::kConverged: return "converged";
    case PcaEmStatus::kMaxIterations: return "max_iterations";
    case PcaEmStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

PcaEmResult pcaEm(const Eigen::MatrixXd& Y, int q, const PcaEmOptions& options) {
  PcaEmResult result;
  result.reason = invalidInput(Y, q, options);
  if (!result.reason.empty()) return result;
  const Eigen::Index n = Y.rows();
  const Eigen::Index p = Y.cols();
  const double dof = static_cast<double>(n - 1);

  result.mean = Y.colwise().mean().transpose();
  Eigen::MatrixXd Yc = Y.rowwise() - result.mean.transpose();
  result.scale = Eigen::VectorXd::Ones(p);
  if (options.standardise) {
    const Eigen::VectorXd sd = (Yc.colwise().squaredNorm().transpose() / dof).cwiseSqrt();
    const double largest = sd.maxCoeff();
    for (Eigen::Index j = 0; j < p; ++j)
      if (sd(j) > kConstantFeatureRelative * largest) result.scale(j) = sd(j);
    Yc.array().rowwise() /= result.scale.transpose().array();
  }
  result.total_variance = Yc.squaredNorm() / dof;
  if (!(result.total_variance > 0.0)) {
    result.reason = "Y has no variance (all samples equal)";
    return result;
  }

  // L^T as p x q with orthonormal columns: Q.
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd L0(p, q);
  for (Eigen::Index j = 0; j < q; ++j)
    for (Eigen::Index i = 0; i < p; ++i) L0(i, j) = normal(rng);
  Eigen::MatrixXd Q = orthonormalColumns(L0);

  result.status = PcaEmStatus::kMaxIterations;
  result.reason = "max_iterations (" + std::to_string(options.max_iterations) + ") reached";
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::MatrixXd X = Yc * Q;  // E-step, Eq. 9 with L L^T = I
    // M-step, Eq. 10: L = (X^T X)^-1 X^T Y, i.e. the least-squares solution of X L = Y (rank-revealing).
    const Eigen::MatrixXd L = X.completeOrthogonalDecomposition().solve(Yc);  // q x p
    const Eigen::MatrixXd Qn = orthonormalColumns(L.transpose());
    const double moved = subspaceDistance(Q, Qn);
    Q = Qn;
    result.iterations = it + 1;
    if (moved <= options.tolerance) {
      result.status = PcaEmStatus::kConverged;
      result.reason.clear();
      break;
    }
  }

  // Principal axes within the subspace: eigenvectors of the latent covariance, descending.
  const Eigen::MatrixXd Xl = Yc * Q;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Xl.transpose() * Xl / dof);
  result.basis.resize(p, q);
  result.variances.resize(q);
  for (Eigen::Index j = 0; j < q; ++j) {
    result.variances(j) = std::max(eig.eigenvalues()(q - 1 - j), 0.0);
    Eigen::VectorXd axis = Q * eig.eigenvectors().col(q - 1 - j);
    Eigen::Index largest = 0;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis(largest) < 0.0) axis = -axis;
    result.basis.col(j) = axis;
  }
  result.explained_ratio = result.variances / result.total_variance;
  return result;
}

Eigen::VectorXd PcaEmResult::project(const Eigen::VectorXd& y) const {
  if (y.size() != mean.size())
    throw std::invalid_argument("PcaEmResult::project: y has " + std::to_string(y.size()) + " entries, expected " +
                                std::to_string(mean.size()));
  return basis.transpose() * ((y - mean).array() / scale.array()).matrix();
}

Eigen::VectorXd PcaEmResult::reconstruct(const Eigen::VectorXd& x) const {
  if (x.size() != basis.cols())
    throw std::invalid_argument("PcaEmResult::reconstruct: x has " + std::to_string(x.size()) + " entries, expected " +
                                std::to_string(basis.cols()));
  return mean + ((basis * x).array() * scale.array()).matrix();
}

Eigen::MatrixXd PcaEmResult::projectRows(const Eigen::MatrixXd& Y) const {
  if (Y.cols() != mean.size())
    throw std::invalid_argument("PcaEmResult::projectRows: Y has " + std::to_string(Y.cols()) + " columns, expected " +
                                std::to_string(mean.size()));
  Eigen::MatrixXd Yc = Y.rowwise() - mean.transpose();
  Yc.array().rowwise() /= scale.transpose().array();
  return Yc * basis;
}

Eigen::MatrixXd PcaEmResult::reconstructRows(const Eigen::MatrixXd& X) const {
  if (X.cols() != basis.cols())
    throw std::invalid_argument("PcaEmResult::reconstructRows: X has " + std::to_string(X.cols()) +
                                " columns, expected " + std::to_string(basis.cols()));
  Eigen::MatrixXd out = X * basis.transpose();
  out.array().rowwise() *= scale.transpose().array();
  out.rowwise() += mean.transpose();
  return out;
}

int chooseComponents(const Eigen::VectorXd& explained_ratio, double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw std::invalid_argument("chooseComponents: fraction must be in (0, 1], got " + num(fraction));
  double sum = 0.0;
  for (Eigen::Index k = 0; k < explained_ratio.size(); ++k) {
    sum += explained_ratio(k);
    if (sum >= fraction) return static_cast<int>(k + 1);
  }
  return static_cast<int>(explained_ratio.size());
}

}  // namespace dualpick::shape
