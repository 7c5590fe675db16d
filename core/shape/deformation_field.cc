#include "dualpick/core/shape/deformation_field.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "dualpick/core/shape/gaussian_kernel.h"

namespace dualpick::shape {
namespace {

constexpr Eigen::Index kBlockElements = 1 << 16;  // kernel entries per row block (512 KiB)

void checkCloud(const Eigen::MatrixXd& m, const char* name) {
  if (m.cols() != 3)
    throw std::invalid_argument(std::string("DeformationField: ") + name + " must have 3 columns, has " +
                                std::to_string(m.cols()));
  if (!m.allFinite()) throw std::invalid_argument(std::string("DeformationField: ") + name + " has non-finite values");
}

void checkQuery(const Eigen::MatrixXd& m, const char* what) {
  if (m.cols() != 3)
    throw std::invalid_argument(std::string("DeformationField::") + what + ": points must have 3 columns, have " +
                                std::to_string(m.cols()));
}

void checkInverseOptions(const InverseFieldOptions& o) {
  if (!(o.bandwidth >= 0.0) || !std::isfinite(o.bandwidth))
    throw std::invalid_argument("InverseFieldOptions: bandwidth must be >= 0 and finite, got " +
                                std::to_string(o.bandwidth));
  if (o.refine_iterations < 0)
    throw std::invalid_argument("InverseFieldOptions: refine_iterations must be >= 0, got " +
                                std::to_string(o.refine_iterations));
}

void checkAxisLength(double h) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("DeformationField: axis_length must be positive and finite, got " + std::to_string(h));
}

// The rotation nearest to A (Frobenius): U V^T of A's SVD, with det(R) = +1.
Eigen::Matrix3d polarRotation(const Eigen::Matrix3d& A) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) *= -1.0;
  return U * V.transpose();
}

}  // namespace

DeformationField::DeformationField(Eigen::MatrixXd points, Eigen::MatrixXd weights, double beta)
    : points_(std::move(points)), weights_(std::move(weights)), beta_(beta) {
  checkCloud(points_, "points");
  checkCloud(weights_, "weights");
  if (weights_.rows() != points_.rows())
    throw std::invalid_argument("DeformationField: weights has " + std::to_string(weights_.rows()) +
                                " rows, points has " + std::to_string(points_.rows()));
  if (!(beta_ > 0.0) || !std::isfinite(beta_))
    throw std::invalid_argument("DeformationField: beta must be positive and finite, got " + std::to_string(beta_));
  template_displacements_ = points_.rows() == 0 ? Eigen::MatrixXd(0, 3) : displacements(points_);
  warped_template_ = points_ + template_displacements_;
}

Eigen::Vector3d DeformationField::displacement(const Eigen::Vector3d& z) const {
  const Eigen::MatrixXd out = displacements(z.transpose());
  return out.row(0).transpose();
}

Eigen::MatrixXd DeformationField::displacements(const Eigen::MatrixXd& Z) const {
  checkQuery(Z, "displacements");
  if (empty()) return Eigen::MatrixXd::Zero(Z.rows(), 3);
  return gaussianKernelProduct(Z, points_, beta_, weights_);
}

Eigen::MatrixXd DeformationField::warpPoints(const Eigen::MatrixXd& Z) const { return Z + displacements(Z); }

Eigen::Vector3d DeformationField::inverseDisplacement(const Eigen::Vector3d& o, const InverseFieldOptions& options) const {
  const Eigen::MatrixXd out = inverseDisplacements(o.transpose(), options);
  return out.row(0).transpose();
}

Eigen::MatrixXd DeformationField::inverseDisplacements(const Eigen::MatrixXd& O, const InverseFieldOptions& options) const {
  checkQuery(O, "inverseDisplacements");
  checkInverseOptions(options);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(O.rows(), 3);
  if (empty() || O.rows() == 0) return out;
  const double h = options.bandwidth > 0.0 ? options.bandwidth : beta_;
  const double scale = -0.5 / (h * h);
  const Eigen::Index m = size();
  const Eigen::Index block = std::max<Eigen::Index>(1, kBlockElements / m);
  for (Eigen::Index start = 0; start < O.rows(); start += block) {
    const Eigen::Index rows = std::min(block, O.rows() - start);
    Eigen::MatrixXd K = squaredDistances(O.middleRows(start, rows), warped_template_);  // rows x M
    const Eigen::VectorXd nearest = K.rowwise().minCoeff();
    K = ((K.colwise() - nearest).array() * scale).exp().matrix();  // the nearest term is exp(0) = 1
    const Eigen::VectorXd sums = K.rowwise().sum();
    out.middleRows(start, rows).noalias() = -(K * template_displacements_);
    out.middleRows(start, rows).array().colwise() /= sums.array();
  }
  if (options.refine_iterations > 0) {
    Eigen::MatrixXd z = O + out;
    for (int k = 0; k < options.refine_iterations; ++k) z = O - displacements(z);
    out = z - O;
  }
  return out;
}

Eigen::Vector3d DeformationField::inverseWarp(const Eigen::Vector3d& o, const InverseFieldOptions& options) const {
  return o + inverseDisplacement(o, options);
}

Eigen::MatrixXd DeformationField::inverseWarpPoints(const Eigen::MatrixXd& O, const InverseFieldOptions& options) const {
  return O + inverseDisplacements(O, options);
}

namespace {

// Rows: p, p + h r_0, p - h r_0, p + h r_1, ... (7 x 3).
Eigen::MatrixXd poseStencil(const Eigen::Isometry3d& pose, double h) {
  Eigen::MatrixXd S(7, 3);
  const Eigen::Vector3d p = pose.translation();
  S.row(0) = p.transpose();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d r = pose.linear().col(k);
    S.row(1 + 2 * k) = (p + h * r).transpose();
    S.row(2 + 2 * k) = (p - h * r).transpose();
  }
  return S;
}

Eigen::Isometry3d poseFromStencil(const Eigen::MatrixXd& S, double h) {
  Eigen::Matrix3d A;
  for (int k = 0; k < 3; ++k) A.col(k) = (S.row(1 + 2 * k) - S.row(2 + 2 * k)).transpose() / (2.0 * h);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = polarRotation(A);
  out.translation() = S.row(0).transpose();
  return out;
}

}  // namespace

Eigen::Isometry3d DeformationField::warpPose(const Eigen::Isometry3d& pose, double axis_length) const {
  checkAxisLength(axis_length);
  return poseFromStencil(warpPoints(poseStencil(pose, axis_length)), axis_length);
}

Eigen::Isometry3d DeformationField::inverseWarpPose(const Eigen::Isometry3d& pose, double axis_length,
                                                    const InverseFieldOptions& options) const {
  checkAxisLength(axis_length);
  return poseFromStencil(inverseWarpPoints(poseStencil(pose, axis_length), options), axis_length);
}

Eigen::Matrix3d DeformationField::localRotation(const Eigen::Vector3d& z, double radius) const {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("DeformationField::localRotation: radius must be positive, got " + std::to_string(radius));
  if (empty()) return Eigen::Matrix3d::Identity();
  const Eigen::VectorXd d2 = (points_.rowwise() - z.transpose()).rowwise().squaredNorm();
  // Weights relative to the nearest point, so a z far from the template still has some.
  const Eigen::VectorXd w = (-(d2.array() - d2.minCoeff()) / (2.0 * radius * radius)).exp().matrix();
  const double total = w.sum();
  const Eigen::RowVector3d a_mean = (w.transpose() * points_) / total;
  const Eigen::RowVector3d b_mean = (w.transpose() * warped_template_) / total;
  const Eigen::MatrixXd A = points_.rowwise() - a_mean;
  const Eigen::MatrixXd B = warped_template_.rowwise() - b_mean;
  const Eigen::Matrix3d H = B.transpose() * w.asDiagonal() * A;  // sum w b a^T: R maps a to b
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0.0) U.col(2) *= -1.0;
  return U * svd.matrixV().transpose();
}

}  // namespace dualpick::shape
