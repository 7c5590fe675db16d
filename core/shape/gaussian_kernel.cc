#include "dualpick/core/shape/gaussian_kernel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dualpick::shape {
namespace {

constexpr Eigen::Index kBlockElements = 1 << 15;  // kernel entries per block (256 KiB, stays in cache)
constexpr double kUnderflow = 746.0;              // exp(-x) is 0 in double beyond this

void checkColumns(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  if (A.cols() != B.cols())
    throw std::invalid_argument("gaussian kernel: point sets have " + std::to_string(A.cols()) + " and " +
                                std::to_string(B.cols()) + " columns");
}

void checkBeta(double beta) {
  if (!(beta > 0.0) || !std::isfinite(beta))
    throw std::invalid_argument("gaussian kernel: beta must be positive and finite, got " + std::to_string(beta));
}

// out = |a_i - b_j|^2 for the rows of As, Bs (both already shifted by the same offset).
template <typename Out>
void squaredDistancesInto(const Eigen::MatrixXd& As, const Eigen::VectorXd& a_norms, const Eigen::MatrixXd& Bs,
                          const Eigen::VectorXd& b_norms, Out&& out) {
  out.noalias() = -2.0 * As * Bs.transpose();
  out.colwise() += a_norms;
  out.rowwise() += b_norms.transpose();
}

// In place: d -> exp(-d * scale) (d clamped at 0). glibc's scalar exp is as fast as Eigen's SSE2
// packet exp and has no slow path near underflow.
template <typename M>
void expNegativeScaled(M&& K, double scale) {
  for (Eigen::Index j = 0; j < K.cols(); ++j)
    for (Eigen::Index i = 0; i < K.rows(); ++i) {
      const double x = std::max(K(i, j), 0.0) * scale;
      K(i, j) = x < kUnderflow ? std::exp(-x) : 0.0;
    }
}

struct Shifted {
  Eigen::MatrixXd points;
  Eigen::VectorXd norms;
};

Shifted shifted(const Eigen::MatrixXd& P, const Eigen::RowVectorXd& offset) {
  Shifted s{P.rowwise() - offset, {}};
  s.norms = s.points.rowwise().squaredNorm();
  return s;
}

}  // namespace

Eigen::MatrixXd squaredDistances(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  checkColumns(A, B);
  Eigen::MatrixXd out(A.rows(), B.rows());
  if (A.rows() == 0 || B.rows() == 0) return out;
  const Eigen::RowVectorXd offset = A.colwise().mean();
  const Shifted a = shifted(A, offset), b = shifted(B, offset);
  squaredDistancesInto(a.points, a.norms, b.points, b.norms, out);
  out = out.cwiseMax(0.0);
  return out;
}

Eigen::MatrixXd gaussianKernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double beta) {
  checkColumns(A, B);
  checkBeta(beta);
  Eigen::MatrixXd G(A.rows(), B.rows());
  if (A.rows() == 0 || B.rows() == 0) return G;
  const Eigen::RowVectorXd offset = A.colwise().mean();
  const Shifted a = shifted(A, offset), b = shifted(B, offset);
  const double scale = 0.5 / (beta * beta);
  const Eigen::Index block = std::clamp<Eigen::Index>(kBlockElements / A.rows(), 1, B.rows());
  for (Eigen::Index start = 0; start < B.rows(); start += block) {
    const Eigen::Index cols = std::min(block, B.rows() - start);
    auto Gb = G.middleCols(start, cols);
    squaredDistancesInto(a.points, a.norms, b.points.middleRows(start, cols), b.norms.segment(start, cols), Gb);
    expNegativeScaled(Gb, scale);
  }
  return G;
}

Eigen::MatrixXd gaussianKernelProduct(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double beta,
                                      const Eigen::MatrixXd& W) {
  checkColumns(A, B);
  checkBeta(beta);
  if (W.rows() != B.rows())
    throw std::invalid_argument("gaussian kernel product: W has " + std::to_string(W.rows()) + " rows, B has " +
                                std::to_string(B.rows()) + " points");
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(A.rows(), W.cols());
  if (A.rows() == 0 || B.rows() == 0) return out;
  const Eigen::RowVectorXd offset = B.colwise().mean();
  const Shifted b = shifted(B, offset);
  const double scale = 0.5 / (beta * beta);
  const Eigen::Index block = std::clamp<Eigen::Index>(kBlockElements / B.rows(), 1, A.rows());
  Eigen::MatrixXd K(block, B.rows());
  for (Eigen::Index start = 0; start < A.rows(); start += block) {
    const Eigen::Index rows = std::min(block, A.rows() - start);
    const Shifted a = shifted(A.middleRows(start, rows), offset);
    auto Kb = K.topRows(rows);
    squaredDistancesInto(a.points, a.norms, b.points, b.norms, Kb);
    expNegativeScaled(Kb, scale);
    out.middleRows(start, rows).noalias() = Kb * W;
  }
  return out;
}

}  // namespace dualpick::shape
