// ShapeSpaceModel evaluation and the grasp descriptor (training: shape_training.cc, files:
// shape_space_io.cc).
#include "dualpick/core/shape/shape_space.h"

#include <Eigen/SVD>
#include <stdexcept>

namespace dualpick::shape {
namespace {

constexpr int kPoseValues = 9;  // translation, x axis, z axis
constexpr int kOffsetsAt = 4 * kPoseValues;
static_assert(kOffsetsAt + 12 == kGraspDescriptorSize, "four poses and four offsets");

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

AnchoredGrasp anchorGrasp(const ControlPoses& hands, const Eigen::Vector3d& left_anchor,
                          const Eigen::Vector3d& right_anchor) {
  AnchoredGrasp g;
  const Eigen::Isometry3d* in[4] = {&hands.left_pregrasp, &hands.left_grasp, &hands.right_pregrasp, &hands.right_grasp};
  Eigen::Isometry3d* out[4] = {&g.anchors.left_pregrasp, &g.anchors.left_grasp, &g.anchors.right_pregrasp,
                               &g.anchors.right_grasp};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& a = k < 2 ? left_anchor : right_anchor;
    *out[k] = *in[k];
    out[k]->translation() = a;
    g.anchor_in_hand[static_cast<std::size_t>(k)] = in[k]->inverse() * a;
  }
  return g;
}

ControlPoses handPoses(const AnchoredGrasp& g) {
  auto hand = [&](const Eigen::Isometry3d& anchor, int k) {
    Eigen::Isometry3d T = anchor;
    T.translation() -= anchor.linear() * g.anchor_in_hand[static_cast<std::size_t>(k)];
    return T;
  };
  return {hand(g.anchors.left_pregrasp, 0), hand(g.anchors.left_grasp, 1), hand(g.anchors.right_pregrasp, 2),
          hand(g.anchors.right_grasp, 3)};
}

AnchoredGrasp warpGrasp(const DeformationField& f, const AnchoredGrasp& g, double rotation_radius, double h) {
  auto warp = [&](const Eigen::Isometry3d& T) {
    if (rotation_radius <= 0.0) return f.warpPose(T, h);
    Eigen::Isometry3d W = T;
    W.translation() = f.warp(T.translation());
    W.linear() = f.localRotation(T.translation(), rotation_radius) * T.linear();
    return W;
  };
  AnchoredGrasp w = g;
  w.anchors = {warp(g.anchors.left_pregrasp), warp(g.anchors.left_grasp), warp(g.anchors.right_pregrasp),
               warp(g.anchors.right_grasp)};
  return w;
}

Eigen::VectorXd toDescriptor(const AnchoredGrasp& g) {
  Eigen::VectorXd d(kGraspDescriptorSize);
  putPose(g.anchors.left_pregrasp, d, 0);
  putPose(g.anchors.left_grasp, d, kPoseValues);
  putPose(g.anchors.right_pregrasp, d, 2 * kPoseValues);
  putPose(g.anchors.right_grasp, d, 3 * kPoseValues);
  for (int k = 0; k < 4; ++k) d.segment<3>(kOffsetsAt + 3 * k) = g.anchor_in_hand[static_cast<std::size_t>(k)];
  return d;
}

AnchoredGrasp fromDescriptor(const Eigen::VectorXd& d) {
  if (d.size() != kGraspDescriptorSize)
    throw std::invalid_argument("fromDescriptor: descriptor has " + std::to_string(d.size()) + " values, expected " +
                                std::to_string(kGraspDescriptorSize));
  AnchoredGrasp g;
  g.anchors = {getPose(d, 0), getPose(d, kPoseValues), getPose(d, 2 * kPoseValues), getPose(d, 3 * kPoseValues)};
  for (int k = 0; k < 4; ++k) g.anchor_in_hand[static_cast<std::size_t>(k)] = d.segment<3>(kOffsetsAt + 3 * k);
  return g;
}

Eigen::MatrixXd ShapeSpaceModel::weights(const Eigen::VectorXd& x) const {
  if (x.size() != latentDimension())
    throw std::invalid_argument("ShapeSpaceModel::weights: latent has " + std::to_string(x.size()) +
                                " values, the model " + std::to_string(latentDimension()));
  return unflatten(w_mean + w_basis * x);
}

DeformationField ShapeSpaceModel::field(const Eigen::VectorXd& x) const { return DeformationField(canonical, weights(x), beta); }

Eigen::MatrixXd ShapeSpaceModel::shape(const Eigen::VectorXd& x) const { return field(x).warpedTemplate(); }

int ShapeSpaceModel::graspVariant(const Eigen::VectorXd& x) const {
  if (x.size() != latentDimension())
    throw std::invalid_argument("ShapeSpaceModel::graspVariant: latent has " + std::to_string(x.size()) +
                                " values, the model " + std::to_string(latentDimension()));
  if (grasp_regressions.empty()) throw std::logic_error("ShapeSpaceModel::graspVariant: the model has no grasp knowledge");
  if (grasp_regressions.size() == 1) return 0;
  if (training_latents.rows() != static_cast<Eigen::Index>(grasp_variants.size()))
    throw std::logic_error("ShapeSpaceModel::graspVariant: " + std::to_string(grasp_variants.size()) +
                           " grasp variants for " + std::to_string(training_latents.rows()) + " training latents");
  Eigen::Index nearest = 0;
  (training_latents.rowwise() - x.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  const std::string& name = grasp_variants[static_cast<std::size_t>(nearest)];
  for (std::size_t v = 0; v < grasp_regressions.size(); ++v)
    if (grasp_regressions[v].variant == name) return static_cast<int>(v);
  throw std::logic_error("ShapeSpaceModel::graspVariant: variant '" + name + "' has no regression");
}

AnchoredGrasp ShapeSpaceModel::canonicalGrasp(const Eigen::VectorXd& x, int variant) const {
  if (variant < 0) variant = graspVariant(x);
  if (x.size() != latentDimension())
    throw std::invalid_argument("ShapeSpaceModel::canonicalGrasp: latent has " + std::to_string(x.size()) +
                                " values, the model " + std::to_string(latentDimension()));
  if (variant >= static_cast<int>(grasp_regressions.size()))
    throw std::invalid_argument("ShapeSpaceModel::canonicalGrasp: variant " + std::to_string(variant) + ", the model has " +
                                std::to_string(grasp_regressions.size()));
  const GraspRegression& r = grasp_regressions[static_cast<std::size_t>(variant)];
  return fromDescriptor(r.offset + r.matrix * x);
}

ControlPoses ShapeSpaceModel::transferGrasp(const Eigen::VectorXd& x, double axis_length, int variant) const {
  return handPoses(warpGrasp(field(x), canonicalGrasp(x, variant), rotation_radius, axis_length));
}

}  // namespace dualpick::shape
