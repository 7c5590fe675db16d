// A dense CPD deformation field of a canonical (template) cloud, RA-L 2018 Eq. 2, 4 and 11:
// v(z) = sum_i G(z, y_i) w_i with the Gaussian kernel of width beta (Eq. 5), warp(z) = z + v(z),
// and the estimated inverse field v^-1(o) (Eq. 11), for points and for poses.
//
// Units: everything is in the units of the template points (metres in dualpick). A field made
// by nonRigidCpd (cpd.h) has its normalisation already folded in: beta here is the metric
// width (options.beta times the normalisation scale) and W the metric weights, so no state of
// the normalisation is needed to evaluate it.
//
// Ownership and threads: an immutable value type (copies own their matrices); all const
// members are thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dualpick::shape {

struct InverseFieldOptions {
  // Width of the kernel G(o, z_i + v(z_i)) of Eq. 11 (units of the points); 0 -> the field's
  // beta, as the equation is written in RA-L. Eq. 11 is a kernel-weighted average of the
  // template's displacements about o, so it is exact only where the field is nearly constant
  // over this width; a smaller width (a few point spacings) follows a varying field closer.
  double bandwidth = 0.0;
  // Fixed-point refinement after Eq. 11: z <- o - v(z), each step one forward evaluation. It
  // converges to the exact inverse of warp() where the field is a contraction (|dv/dz| < 1),
  // which holds for the smooth, moderate fields CPD produces with RA-L's beta and lambda.
  // 0 = Eq. 11 only.
  int refine_iterations = 0;
};

class DeformationField {
 public:
  // The zero field (no points): displacement() is 0 everywhere, warps are identities.
  DeformationField() = default;
  // points: M x 3 template cloud (the canonical shape), weights: M x 3 kernel weights W, beta:
  // kernel width. Precomputes v at the template points (O(M^2)). Throws std::invalid_argument
  // naming `points`, `weights` or `beta` when sizes differ, columns are not 3, values are not
  // finite or beta is not positive.
  DeformationField(Eigen::MatrixXd points, Eigen::MatrixXd weights, double beta);

  const Eigen::MatrixXd& points() const { return points_; }    // M x 3, the template Y
  const Eigen::MatrixXd& weights() const { return weights_; }  // M x 3, W
  double beta() const { return beta_; }
  Eigen::Index size() const { return points_.rows(); }
  bool empty() const { return points_.rows() == 0; }
  // v(y_i) = (G W)_i and y_i + v(y_i) for the template points (the moved template, Eq. 8).
  const Eigen::MatrixXd& templateDisplacements() const { return template_displacements_; }
  const Eigen::MatrixXd& warpedTemplate() const { return warped_template_; }

  // Forward field, Eq. 4 and Eq. 2: v(z) = G(z, Y) W, warp(z) = z + v(z). Batch versions take
  // and return one point per row (K x 3; other column counts throw std::invalid_argument).
  Eigen::Vector3d displacement(const Eigen::Vector3d& z) const;
  Eigen::MatrixXd displacements(const Eigen::MatrixXd& Z) const;
  Eigen::Vector3d warp(const Eigen::Vector3d& z) const { return z + displacement(z); }
  Eigen::MatrixXd warpPoints(const Eigen::MatrixXd& Z) const;

  // Inverse field, Eq. 11 (and the optional refinement, InverseFieldOptions):
  // v^-1(o) = -sum_i G(o, y_i + v(y_i)) v(y_i) / sum_i G(o, y_i + v(y_i)), the sums over the
  // template points; inverseWarp(o) = o + v^-1(o). Evaluated with the smallest kernel distance
  // factored out, so points far from the warped template get the displacement of the nearest
  // warped points instead of 0/0.
  Eigen::Vector3d inverseDisplacement(const Eigen::Vector3d& o, const InverseFieldOptions& options = {}) const;
  Eigen::MatrixXd inverseDisplacements(const Eigen::MatrixXd& O, const InverseFieldOptions& options = {}) const;
  Eigen::Vector3d inverseWarp(const Eigen::Vector3d& o, const InverseFieldOptions& options = {}) const;
  Eigen::MatrixXd inverseWarpPoints(const Eigen::MatrixXd& O, const InverseFieldOptions& options = {}) const;

  // Poses (RA-L Sec. III-D/F: "apply the field to the translation and the rotational vector
  // base, then orthonormalise"). The translation p goes to warp(p); the rotation's basis axes
  // r_k become the central differences a_k = (warp(p + h r_k) - warp(p - h r_k)) / (2h), i.e.
  // the field's Jacobian applied to the axes up to O(h^2), and the new rotation is the
  // orthonormal polar factor of A = [a_0 a_1 a_2] (U V^T of its SVD, the last column of U
  // flipped when det < 0): the rotation nearest to A in the Frobenius norm, which treats all
  // three axes alike (Gram-Schmidt would keep a_0's direction and bend the others). h =
  // axis_length (units of the points; small against beta); throws std::invalid_argument naming
  // `axis_length` when it is not positive and finite. The inverse version uses inverseWarp.
  Eigen::Isometry3d warpPose(const Eigen::Isometry3d& pose, double axis_length = 0.01) const;
  Eigen::Isometry3d inverseWarpPose(const Eigen::Isometry3d& pose, double axis_length = 0.01,
                                    const InverseFieldOptions& options = {}) const;

  // The rotation the field gives the template around z: the least-squares rotation (Kabsch) of
  // the template points, weighted by a Gaussian of width `radius` about z, onto their warped
  // positions. Unlike the Jacobian at one point (warpPose) it averages over the points the field
  // was fitted to, so a field that folds between them does not turn a pose by radians. Returns
  // the identity for the zero field; throws std::invalid_argument naming `radius` when it is not
  // positive and finite.
  Eigen::Matrix3d localRotation(const Eigen::Vector3d& z, double radius) const;

 private:
  Eigen::MatrixXd points_ = Eigen::MatrixXd(0, 3);
  Eigen::MatrixXd weights_ = Eigen::MatrixXd(0, 3);
  double beta_ = 1.0;
  Eigen::MatrixXd template_displacements_ = Eigen::MatrixXd(0, 3);
  Eigen::MatrixXd warped_template_ = Eigen::MatrixXd(0, 3);
};

}  // namespace dualpick::shape
