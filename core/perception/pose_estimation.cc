#include "dualpick/core/perception/pose_estimation.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "dualpick/core/objects/categories.h"

namespace dualpick::perception {

const char* toString(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk: return "ok";
    case PoseStatus::kTooFewPoints: return "too_few_points";
    case PoseStatus::kDegenerate: return "degenerate";
    case PoseStatus::kBadInput: return "bad_input";
  }
  return "unknown";
}

namespace {

double quantile(std::vector<double> v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

PoseEstimate estimatePose(const Eigen::MatrixXd& points, const std::string& category, const PoseEstimationOptions& o) {
  const objects::PosePrior& p = objects::category(category).pose_prior;  // throws naming the category
  PoseEstimate r;
  if (points.cols() != 3 || !points.allFinite()) {
    r.status = PoseStatus::kBadInput;
    r.reason = "points must be N x 3 and finite (got " + std::to_string(points.rows()) + " x " +
               std::to_string(points.cols()) + ")";
    return r;
  }
  if (points.rows() < std::max(3, o.min_points)) {
    r.status = PoseStatus::kTooFewPoints;
    r.reason = std::to_string(points.rows()) + " points, at least " + std::to_string(std::max(3, o.min_points)) +
               " needed";
    return r;
  }
  if (!(o.up_base.norm() > 0.0) || !o.up_base.allFinite()) throw std::invalid_argument("estimatePose: up_base is zero");
  const Eigen::Vector3d up = o.up_base.normalized();
  const Eigen::Vector3d ref = std::abs(up.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (ref - up * ref.dot(up)).normalized();
  const Eigen::Vector3d e2 = up.cross(e1);
  const Eigen::Index n = points.rows();
  std::vector<double> h(static_cast<size_t>(n));
  std::vector<Eigen::Vector2d> q(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d x = points.row(i).transpose();
    h[static_cast<size_t>(i)] = x.dot(up);
    q[static_cast<size_t>(i)] = {x.dot(e1), x.dot(e2)};
  }
  const double bottom = quantile(h, o.bottom_quantile);

  // Horizontal centre: the median of the lowest slice (the body or battery).
  std::vector<double> sx, sy;
  for (size_t i = 0; i < q.size(); ++i) {
    if (h[i] > bottom + p.slice_height) continue;
    sx.push_back(q[i].x());
    sy.push_back(q[i].y());
  }
  if (sx.size() < 3) {
    sx.clear();
    sy.clear();
    for (const auto& v : q) sx.push_back(v.x()), sy.push_back(v.y());
  }
  Eigen::Vector2d centre(quantile(sx, 0.5), quantile(sy, 0.5));

  // Principal axis, horizontally, of the points in the top part (all when too few there).
  const double top = quantile(h, 1.0 - o.bottom_quantile);
  const double axis_floor = top - std::clamp(p.axis_top_fraction, 0.0, 1.0) * (top - bottom);
  std::vector<Eigen::Vector2d> axis_points;
  for (size_t i = 0; i < q.size(); ++i)
    if (h[i] >= axis_floor) axis_points.push_back(q[i]);
  if (axis_points.size() < 10) axis_points = q;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : axis_points) mean += v;
  mean /= static_cast<double>(axis_points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& v : axis_points) cov += (v - mean) * (v - mean).transpose();
  cov /= static_cast<double>(axis_points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const double small = std::max(eig.eigenvalues()[0], 0.0), large = eig.eigenvalues()[1];
  if (!(large > 1e-10)) {
    r.status = PoseStatus::kDegenerate;
    r.reason = "the points have no horizontal extent";
    return r;
  }
  r.elongation = std::sqrt(large / std::max(small, 1e-12));
  Eigen::Vector2d axis = eig.eigenvectors().col(1).normalized();

  if (p.axis_top_fraction < 1.0) {
    // The sign: the top part lies ahead of the bottom slice (a drill's motor body and chuck
    // reach forward of the battery, its grip leans forward).
    double top_mean = 0.0, bottom_mean = 0.0;
    for (const auto& v : axis_points) top_mean += axis.dot(v);
    for (size_t i = 0; i < sx.size(); ++i) bottom_mean += axis.dot(Eigen::Vector2d(sx[i], sy[i]));
    if (top_mean / static_cast<double>(axis_points.size()) < bottom_mean / static_cast<double>(sx.size())) axis = -axis;
  } else {
    // The sign: the longer side from the centre is +x.
    std::vector<double> s(q.size());
    for (size_t i = 0; i < q.size(); ++i) s[i] = axis.dot(q[i] - centre);
    const double plus = quantile(s, 1.0 - o.extent_quantile), minus = -quantile(s, o.extent_quantile);
    if (plus < minus) axis = -axis;
  }

  // Away from the camera by the view offset.
  Eigen::Vector3d camera = o.camera_base.allFinite() ? o.camera_base : Eigen::Vector3d::Zero();
  Eigen::Vector2d view = centre - Eigen::Vector2d(camera.dot(e1), camera.dot(e2));
  if (view.norm() > 1e-6) centre += p.view_offset * view.normalized();

  if (p.farthest_fraction > 0.0) {
    std::vector<double> d(q.size());
    for (size_t i = 0; i < q.size(); ++i) d[i] = (q[i] - centre).norm();
    const double cut = quantile(d, 1.0 - p.farthest_fraction);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < q.size(); ++i)
      if (d[i] >= cut) sum += q[i] - centre;
    if (sum.norm() > 1e-9) axis = sum.normalized();
  }

  const Eigen::Vector3d x = (axis.x() * e1 + axis.y() * e2).normalized();
  r.T_base_object.linear().col(0) = x;
  r.T_base_object.linear().col(1) = up.cross(x);
  r.T_base_object.linear().col(2) = up;
  double height = bottom;
  if (std::isfinite(o.support_height) && o.support_height >= bottom - o.support_below &&
      o.support_height <= bottom + o.support_above) {
    height = o.support_height;
    r.on_support = true;
  }
  r.T_base_object.translation() = centre.x() * e1 + centre.y() * e2 + height * up;
  return r;
}

}  // namespace dualpick::perception
