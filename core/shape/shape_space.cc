// ShapeSpaceModel evaluation and the grasp descriptor (training: shape_training.cc, files:
// shape_space_io.cc).
#include "dualpick/core/shape/shape_space.h"

#include <Eigen/SVD>
#include <stdexcept>

namespace dualpick::shape {
namespace {

constexpr int kPoseValues = 9;  // translation, x axis, z axis
constexpr int kDescriptorSize = 4 * kPoseValues;

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& A) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0.0) U.col(2) *= -1.0;
  return U * svd.matrixV().transpose();
}

void putPose(const Eigen::Isometry3d& T, Eigen::VectorXd& d, int at) {
  d.segment<3>(at) = T.translation();
  d.segment<3>(at + 3) = T.linear().col(0);
  d.segment<3>(at + 6) = T.linear().col(2);
}

Eigen::Isometry3d getPose(const Eigen::VectorXd& d, int at) {
  const Eigen::Vector3d x = d.segment<3>(at + 3), z = d.segment<3>(at + 6);
  Eigen::Matrix3d A;
  A.col(0) = x;
  A.col(2) = z;
  A.col(1) = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = nearestRotation(A);
  T.translation() = d.segment<3>(at);
  return T;
}

Eigen::MatrixXd unflatten(const Eigen::VectorXd& w) {
  // Row-major x y z per point.
  Eigen::MatrixXd W(w.size() / 3, 3);
  for (Eigen::Index m = 0; m < W.rows(); ++m) W.row(m) = w.segment<3>(3 * m).transpose();
  return W;
}

}  // namespace

Eigen::VectorXd toDescriptor(const ControlPoses& p) {
  Eigen::VectorXd d(kDescriptorSize);
  putPose(p.left_pregrasp, d, 0);
  putPose(p.left_grasp, d, kPoseValues);
  putPose(p.right_pregrasp, d, 2 * kPoseValues);
  putPose(p.right_grasp, d, 3 * kPoseValues);
  return d;
}

ControlPoses fromDescriptor(const Eigen::VectorXd& d) {
  if (d.size() != kDescriptorSize)
    throw std::invalid_argument("fromDescriptor: descriptor has " + std::to_string(d.size()) + " values, expected " +
                                std::to_string(kDescriptorSize));
  return {getPose(d, 0), getPose(d, kPoseValues), getPose(d, 2 * kPoseValues), getPose(d, 3 * kPoseValues)};
}

Eigen::MatrixXd ShapeSpaceModel::weights(const Eigen::VectorXd& x) const {
  if (x.size() != latentDimension())
    throw std::invalid_argument("ShapeSpaceModel::weights: latent has " + std::to_string(x.size()) +
                                " values, the model " + std::to_string(latentDimension()));
  return unflatten(w_mean + w_basis * x);
}

DeformationField ShapeSpaceModel::field(const Eigen::VectorXd& x) const { return DeformationField(canonical, weights(x), beta); }

Eigen::MatrixXd ShapeSpaceModel::shape(const Eigen::VectorXd& x) const { return field(x).warpedTemplate(); }

ControlPoses ShapeSpaceModel::canonicalGrasp(const Eigen::VectorXd& x) const {
  if (x.size() != latentDimension())
    throw std::invalid_argument("ShapeSpaceModel::canonicalGrasp: latent has " + std::to_string(x.size()) +
                                " values, the model " + std::to_string(latentDimension()));
  return fromDescriptor(regression_offset + regression_matrix * x);
}

ControlPoses ShapeSpaceModel::transferGrasp(const Eigen::VectorXd& x, double axis_length) const {
  const DeformationField f = field(x);
  const ControlPoses c = canonicalGrasp(x);
  return {f.warpPose(c.left_pregrasp, axis_length), f.warpPose(c.left_grasp, axis_length),
          f.warpPose(c.right_pregrasp, axis_length), f.warpPose(c.right_grasp, axis_length)};
}

}  // namespace dualpick::shape
