#include "dualpick/core/perception/template_yaw.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace dualpick::perception {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDistinctYaw = 0.5;  // rad: starts that end this far apart are different answers
constexpr int kMinPoints = 10;

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// Nearest template point within a radius: a uniform grid of cells as wide as the radius, so the
// 27 cells around a query hold every candidate.
class TemplateGrid {
 public:
  TemplateGrid(const Eigen::MatrixXd& points, double radius) : points_(points), cell_(radius) {
    lo_ = points.colwise().minCoeff().transpose().array() - radius;
    const Eigen::Vector3d hi = points.colwise().maxCoeff().transpose().array() + radius;
    for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo_[k]) / cell_)));
    const size_t cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
    start_.assign(cells + 1, 0);
    std::vector<size_t> cell_of(static_cast<size_t>(points.rows()));
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      cell_of[static_cast<size_t>(i)] = index(cellOf(points.row(i).transpose()));
      ++start_[cell_of[static_cast<size_t>(i)] + 1];
    }
    for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    order_.resize(static_cast<size_t>(points.rows()));
    std::vector<size_t> fill(start_.begin(), start_.end() - 1);
    for (Eigen::Index i = 0; i < points.rows(); ++i) order_[fill[cell_of[static_cast<size_t>(i)]]++] = static_cast<int>(i);
  }

  // The nearest point's index within the radius, or -1; its squared distance in d2.
  int nearest(const Eigen::Vector3d& q, double& d2) const {
    const Eigen::Vector3i c = cellOf(q);
    int best = -1;
    d2 = cell_ * cell_;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          if ((n.array() < 0).any() || n.x() >= dims_[0] || n.y() >= dims_[1] || n.z() >= dims_[2]) continue;
          const size_t k = index(n);
          for (size_t j = start_[k]; j < start_[k + 1]; ++j) {
            const double e = (points_.row(order_[j]).transpose() - q).squaredNorm();
            if (e < d2) d2 = e, best = order_[j];
          }
        }
      }
    }
    return best;
  }

 private:
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k) c[k] = static_cast<int>(std::floor((p[k] - lo_[k]) / cell_));
    return c;
  }
  size_t index(const Eigen::Vector3i& c) const {
    return (static_cast<size_t>(c.z()) * dims_[1] + static_cast<size_t>(c.y())) * dims_[0] + static_cast<size_t>(c.x());
  }

  const Eigen::MatrixXd& points_;
  double cell_;
  Eigen::Vector3d lo_;
  int dims_[3] = {1, 1, 1};
  std::vector<size_t> start_;
  std::vector<int> order_;
};

struct Planar {
  double yaw = 0.0;
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  double cost = std::numeric_limits<double>::infinity();
};

void checkOptions(const TemplateYawOptions& o) {
  auto bad = [](const char* field, const std::string& why) {
    throw std::invalid_argument(std::string("TemplateYawOptions.") + field + ": " + why);
  };
  if (o.yaw_starts < 1) bad("yaw_starts", "must be >= 1");
  if (o.iterations < 1) bad("iterations", "must be >= 1");
  if (!(o.truncation > 0.0)) bad("truncation", "must be > 0");
  if (o.max_points < kMinPoints) bad("max_points", "must be >= " + std::to_string(kMinPoints));
  if (!(o.max_shift >= 0.0)) bad("max_shift", "must be >= 0");
  if (!(o.converged > 0.0)) bad("converged", "must be > 0");
}

}  // namespace

TemplateYawResult fitTemplateYaw(const Eigen::MatrixXd& points_base, const Eigen::MatrixXd& template_object,
                                   const Eigen::Isometry3d& T_initial, const TemplateYawOptions& o) {
  checkOptions(o);
  TemplateYawResult r;
  r.T_base_object = T_initial;
  for (const Eigen::MatrixXd* m : {&points_base, &template_object}) {
    if (m->cols() != 3 || !m->allFinite()) {
      r.status = PoseStatus::kBadInput;
      r.reason = std::string(m == &points_base ? "observed points" : "template points") + " must be N x 3 and finite (got " +
                 std::to_string(m->rows()) + " x " + std::to_string(m->cols()) + ")";
      return r;
    }
    if (m->rows() < kMinPoints) {
      r.status = PoseStatus::kTooFewPoints;
      r.reason = std::string(m == &points_base ? "observed points" : "template points") + ": " +
                 std::to_string(m->rows()) + ", at least " + std::to_string(kMinPoints) + " needed";
      return r;
    }
  }

  // Observed points in the initial object frame, an even-stride subsample.
  const Eigen::Isometry3d T_inv = T_initial.inverse();
  const Eigen::Index n = points_base.rows();
  const Eigen::Index used = std::min<Eigen::Index>(n, o.max_points);
  std::vector<Eigen::Vector3d> p(static_cast<size_t>(used));
  for (Eigen::Index k = 0; k < used; ++k) p[static_cast<size_t>(k)] = T_inv * Eigen::Vector3d(points_base.row(k * n / used).transpose());

  const TemplateGrid grid(template_object, o.truncation);
  const double trunc2 = o.truncation * o.truncation;
  // Model: p = Rz(yaw) m + (shift, 0). Each observed point's nearest template point (-1: none
  // within the truncation) under s, and the RMS truncated residual.
  std::vector<int> nearest(p.size());
  auto residuals = [&](const Planar& s) {
    const Eigen::Matrix2d Rt = Eigen::Rotation2Dd(s.yaw).toRotationMatrix().transpose();
    double sum = 0.0;
    for (size_t i = 0; i < p.size(); ++i) {
      Eigen::Vector3d local;
      local.head<2>() = Rt * (p[i].head<2>() - s.shift);
      local.z() = p[i].z();
      double d2 = 0.0;
      nearest[i] = grid.nearest(local, d2);
      sum += nearest[i] < 0 ? trunc2 : d2;
    }
    return std::sqrt(sum / static_cast<double>(p.size()));
  };
  auto solve = [&](Planar s) {
    for (int it = 0; it < o.iterations; ++it) {
      s.cost = residuals(s);
      Eigen::Vector2d mc = Eigen::Vector2d::Zero(), pc = Eigen::Vector2d::Zero();
      int matched = 0;
      for (size_t i = 0; i < p.size(); ++i) {
        if (nearest[i] < 0) continue;
        mc += template_object.row(nearest[i]).head<2>().transpose();
        pc += p[i].head<2>();
        ++matched;
      }
      if (matched < 3) return s;
      mc /= static_cast<double>(matched);
      pc /= static_cast<double>(matched);
      double cross = 0.0, dot = 0.0;
      for (size_t i = 0; i < p.size(); ++i) {
        if (nearest[i] < 0) continue;
        const Eigen::Vector2d a = template_object.row(nearest[i]).head<2>().transpose() - mc, b = p[i].head<2>() - pc;
        dot += a.dot(b);
        cross += a.x() * b.y() - a.y() * b.x();
      }
      const double yaw = std::atan2(cross, dot);
      Eigen::Vector2d shift = pc - Eigen::Rotation2Dd(yaw) * mc;
      if (shift.norm() > o.max_shift) shift *= o.max_shift / shift.norm();
      const double step = std::max(std::abs(wrapAngle(yaw - s.yaw)), (shift - s.shift).norm());
      s.yaw = yaw;
      s.shift = shift;
      if (step < o.converged) break;
    }
    s.cost = residuals(s);  // at the final estimate
    return s;
  };

  std::vector<Planar> ends;
  for (int k = 0; k < o.yaw_starts; ++k) {
    Planar s;
    s.yaw = wrapAngle(2.0 * kPi * k / o.yaw_starts);
    ends.push_back(solve(s));
  }
  const auto best = std::min_element(ends.begin(), ends.end(), [](const Planar& a, const Planar& b) { return a.cost < b.cost; });
  if (!(best->cost < o.truncation)) {
    r.status = PoseStatus::kDegenerate;
    r.reason = "no start brought any observed point within " + std::to_string(o.truncation) + " m of the template";
    return r;
  }
  double other = o.truncation;
  for (const Planar& e : ends)
    if (std::abs(wrapAngle(e.yaw - best->yaw)) > kDistinctYaw) other = std::min(other, e.cost);
  r.cost = best->cost;
  r.yaw_margin = other - best->cost;
  r.yaw_change = wrapAngle(best->yaw);
  r.shift = T_initial.linear() * Eigen::Vector3d(best->shift.x(), best->shift.y(), 0.0);
  r.T_base_object.linear() = T_initial.linear() * Eigen::AngleAxisd(best->yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return r;
}

}  // namespace dualpick::perception
