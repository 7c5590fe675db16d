// Gaussian kernel matrices of point sets, RA-L 2018 Eq. 5: g_ij = exp(-|a_i - b_j|^2 / (2 beta^2)).
// Point sets are matrices with one point per row (M x D); any D >= 1, the same for both sets.
// Pure functions (thread-safe); errors of the caller throw std::invalid_argument naming the
// argument.
#pragma once

#include <Eigen/Core>

namespace dualpick::shape {

// |a_i - b_j|^2 as an M x N matrix, computed in the GEMM form |a|^2 + |b|^2 - 2 a.b about the
// mean of A (so that clouds far from the origin keep their precision) and clamped at 0.
// Throws when the column counts differ.
Eigen::MatrixXd squaredDistances(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// G(A, B), M x N. Throws naming `beta` when it is not positive and finite, and naming the
// columns when they differ.
Eigen::MatrixXd gaussianKernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double beta);

// G(A, B) * W without forming all of G at once (row blocks of A): M x W.cols(). W has one row per
// point of B. Throws as gaussianKernel, and naming `W` when its rows are not B's.
Eigen::MatrixXd gaussianKernelProduct(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double beta,
                                      const Eigen::MatrixXd& W);

}  // namespace dualpick::shape
