// PCA by expectation maximisation (Roweis, NIPS 1998), RA-L 2018 Eq. 9-10: the principal
// subspace of the training deformation fields (one W matrix, flattened, per training instance).
//
// Layout: the design matrix Y is n x p, one sample per row (RA-L's row vectors y_i in R^p). The
// iteration uses L as q x p, which is what makes Eq. 9 and 10 consistent:
//   E-step X = Y L^T (L L^T)^-1   (n x q, the latent coordinates),
//   M-step L = (X^T X)^-1 X^T Y   (q x p),
// on the centred (optionally standardised) Y. (RA-L calls L "p x q" and projects by
// "postmultiplying by L"; with orthonormal rows that is postmultiplying by L^T, i.e. by `basis`
// below.) The rows of L are orthonormalised after every M-step (it spans the same subspace, so
// the EM sequence is unchanged, and X = Y L^T), and the iteration stops when the subspace moves
// less than `tolerance` (sine of the largest principal angle between consecutive iterates).
// The converged subspace is then rotated onto the principal axes (eigenvectors of the latent
// covariance), so the basis columns are ordered by decreasing variance.
//
// Errors: bad input comes back as PcaEmStatus::kInvalidInput with a reason naming it.
// Ownership and threads: pure function, thread-safe, seeded (PcaEmOptions::seed); the result
// is a value and its const members are thread-safe.
#pragma once

#include <Eigen/Core>
#include <string>

namespace dualpick::shape {

struct PcaEmOptions {
  int max_iterations = 1000;
  double tolerance = 1e-10;  // sine of the largest principal angle between consecutive subspaces
  unsigned seed = 1;         // of the random (Gaussian) initial L
  // RA-L normalises the vectors "to zero mean and unit variance": true divides every feature by
  // its standard deviation (features with no variance keep scale 1); false (default) only
  // centres them, i.e. plain PCA, which keeps all W entries in the same metric units.
  bool standardise = false;
};

enum class PcaEmStatus { kConverged, kMaxIterations, kInvalidInput };
const char* toString(PcaEmStatus status);

struct PcaEmResult {
  PcaEmStatus status = PcaEmStatus::kInvalidInput;
  std::string reason;  // empty when converged
  int iterations = 0;
  Eigen::VectorXd mean;   // p: feature means
  Eigen::VectorXd scale;  // p: feature divisors (ones unless standardise)
  // p x q, orthonormal columns, the principal axes in the (standardised) feature space, ordered by
  // decreasing variance; each column's largest-magnitude entry is positive.
  Eigen::MatrixXd basis;
  Eigen::VectorXd variances;        // q: sample variance (n - 1) of the data along each axis
  Eigen::VectorXd explained_ratio;  // q: variances / total_variance
  double total_variance = 0.0;      // sum of all p feature variances (standardised space)
  bool ok() const { return status == PcaEmStatus::kConverged || status == PcaEmStatus::kMaxIterations; }
  int dimension() const { return static_cast<int>(basis.cols()); }

  // Sample (p) -> latent (q): x = basis^T ((y - mean) / scale). Reconstruction: latent (q) ->
  // sample (p): y = mean + scale .* (basis x). The Rows versions take one vector per row. Wrong
  // sizes throw std::invalid_argument naming the argument.
  Eigen::VectorXd project(const Eigen::VectorXd& y) const;
  Eigen::VectorXd reconstruct(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd projectRows(const Eigen::MatrixXd& Y) const;
  Eigen::MatrixXd reconstructRows(const Eigen::MatrixXd& X) const;
};

// Y: n x p samples (n >= 2, finite), q: 1 <= q <= min(n - 1, p).
PcaEmResult pcaEm(const Eigen::MatrixXd& Y, int q, const PcaEmOptions& options = {});

// The smallest k with explained_ratio(0) + ... + explained_ratio(k-1) >= fraction (RA-L: q
// components for >= 95 % of the variance, fraction = 0.95); explained_ratio.size() when the
// given components do not reach it (compute more components then). fraction in (0, 1], else
// throws std::invalid_argument naming `fraction`.
int chooseComponents(const Eigen::VectorXd& explained_ratio, double fraction);

}  // namespace dualpick::shape
