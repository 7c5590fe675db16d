#include "dualpick/core/shape/frame_search.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace dualpick::shape {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Coarse scales closer than this ratio are one candidate.
constexpr double kSameScaleRatio = 1.01;
constexpr int kNormalNeighbours = 10;
// The golden-section search of a refined candidate's scale spans its coarse scale times or over
// this, about half the coarse factors' spacing.
constexpr double kScaleRefineRatio = 1.12;

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(std::clamp(0.5 * ((a.transpose() * b).trace() - 1.0), -1.0, 1.0));
}

// Every k-th row, k the smallest that leaves at most n (deterministic).
Eigen::MatrixXd evenSubsample(const Eigen::MatrixXd& p, int n) {
  const Eigen::Index stride = (p.rows() + n - 1) / n;
  Eigen::MatrixXd out((p.rows() + stride - 1) / stride, 3);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) = p.row(i * stride);
  return out;
}

double rmsRadius(const Eigen::MatrixXd& p) {
  return std::sqrt((p.rowwise() - p.colwise().mean()).rowwise().squaredNorm().mean());
}

// For each row of a: the index of the nearest row of b and the squared distance to it.
void nearest(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, std::vector<Eigen::Index>& index, Eigen::VectorXd& d2) {
  const Eigen::VectorXd bb = b.rowwise().squaredNorm();
  index.assign(a.rows(), 0);
  d2.resize(a.rows());
  constexpr Eigen::Index kBlock = 256;
  for (Eigen::Index i0 = 0; i0 < a.rows(); i0 += kBlock) {
    const Eigen::Index n = std::min(kBlock, a.rows() - i0);
    const Eigen::MatrixXd ab = a.middleRows(i0, n) * b.transpose();
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index j = 0;
      const double m = (bb.transpose() - 2.0 * ab.row(i)).minCoeff(&j);
      index[i0 + i] = j;
      d2(i0 + i) = std::max(m + a.row(i0 + i).squaredNorm(), 0.0);
    }
  }
}

// Unit normals of a point set from the smallest principal axis of each point's k nearest
// neighbours.
Eigen::MatrixXd normals(const Eigen::MatrixXd& p, int k) {
  Eigen::MatrixXd n(p.rows(), 3);
  const Eigen::VectorXd pp = p.rowwise().squaredNorm();
  std::vector<std::pair<double, Eigen::Index>> order(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const Eigen::VectorXd d2 = pp + Eigen::VectorXd::Constant(p.rows(), pp(i)) - 2.0 * p * p.row(i).transpose();
    for (Eigen::Index j = 0; j < p.rows(); ++j) order[j] = {d2(j), j};
    const int kk = static_cast<int>(std::min<Eigen::Index>(k, p.rows()));
    std::partial_sort(order.begin(), order.begin() + kk, order.end());
    Eigen::MatrixXd q(kk, 3);
    for (int j = 0; j < kk; ++j) q.row(j) = p.row(order[j].second);
    const Eigen::MatrixXd c = q.rowwise() - q.colwise().mean();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c.transpose() * c);
    n.row(i) = es.eigenvectors().col(0).transpose();
  }
  return n;
}

// The fit of a reconstructed shape (model points) to the object's surface points: the mean of
// (a) each model point's distance to the nearest surface point and (b) each surface point's
// distance to the plane of its nearest model point. Both stay near zero for a perfect fit at
// the model's point spacing (about 1 cm), which a point-to-point distance would not.
double fitError(const Eigen::MatrixXd& model_points, const Eigen::MatrixXd& surface) {
  std::vector<Eigen::Index> index;
  Eigen::VectorXd d2;
  nearest(model_points, surface, index, d2);
  const double a = d2.cwiseSqrt().mean();
  nearest(surface, model_points, index, d2);
  const Eigen::MatrixXd n = normals(model_points, kNormalNeighbours);
  double b = 0.0;
  for (Eigen::Index i = 0; i < surface.rows(); ++i)
    b += std::abs((surface.row(i) - model_points.row(index[i])).dot(n.row(index[i])));
  return 0.5 * (a + b / static_cast<double>(surface.rows()));
}

// work(0..n-1) on up to `threads` threads (0: the hardware's); the first exception a worker
// throws stops the others from taking new items and is rethrown here.
void runOn(int threads, int n, const std::function<void(int)>& work) {
  const int t = std::max(1, std::min(n, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency())));
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto loop = [&] {
    for (int k = next++; k < n && !failed; k = next++) {
      try {
        work(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < t; ++i) pool.emplace_back(loop);
  loop();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

Eigen::Vector3d axisVector(const std::string& name) {
  const double sign = name[0] == '-' ? -1.0 : 1.0;
  const char axis = name.back();
  return sign * Eigen::Vector3d::Unit(axis - 'x');
}

struct Problem {
  const ShapeSpaceModel& model;
  const Eigen::MatrixXd& points;  // subsampled, their own units: registered
  const Eigen::MatrixXd& surface;  // all of them: the fit
  Eigen::Vector3d mean_centroid;  // the mean shape's, object frame
  double mean_bottom;
};

// Registers the points seen through `rotation` at `scale`; the hypothesis's frame is the
// registered one.
FrameHypothesis evaluate(const Problem& pb, const Eigen::Matrix3d& rotation, double scale, RegistrationOptions options) {
  FrameHypothesis h;
  h.scale = scale;
  h.fit_error = kInf;
  const Eigen::MatrixXd P = scale * pb.points * rotation.transpose();
  Eigen::Isometry3d T0 = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d c = P.colwise().mean().transpose();
  T0.translation() << c.x() - pb.mean_centroid.x(), c.y() - pb.mean_centroid.y(), P.col(2).minCoeff() - pb.mean_bottom;
  const RegistrationResult r = registerView(pb.model, P, T0, options);
  h.rotation = rotation;
  if (!r.ok()) return h;
  const Eigen::Matrix3d Rt = r.T_base_object.linear();
  h.rotation = Rt.transpose() * rotation;
  h.offset = Rt.transpose() * r.T_base_object.translation();
  h.latent = r.latent;
  h.fit_error = fitError(r.shape_base, scale * pb.surface * rotation.transpose());
  return h;
}

std::string checkOptions(const FrameSearchOptions& o, const Eigen::MatrixXd& points) {
  if (points.cols() != 3) return "points: must be N x 3";
  if (points.rows() < 50) return "points: " + std::to_string(points.rows()) + " given, at least 50 needed";
  if (!points.allFinite()) return "points: not all finite";
  const auto& s = o.scale_range;
  if (!(s[0] > 0.0) || !(s[1] >= s[0]) || !std::isfinite(s[1]))
    return "scale_range: [" + std::to_string(s[0]) + ", " + std::to_string(s[1]) + "] must be 0 < min <= max";
  if (o.scale_factors.empty()) return "scale_factors: empty";
  for (const double f : o.scale_factors)
    if (!(f > 0.0) || !std::isfinite(f)) return "scale_factors: " + std::to_string(f) + " is not positive";
  if (o.refine_candidates < 1) return "refine_candidates: must be >= 1";
  if (o.scale_refine_steps < 0) return "scale_refine_steps: must be >= 0";
  if (o.max_points < 50) return "max_points: must be >= 50";
  if (o.max_fit_points < 50) return "max_fit_points: must be >= 50";
  if (o.coarse_iterations < 1) return "coarse_iterations: must be >= 1";
  if (!(o.distinct_angle > 0.0)) return "distinct_angle: must be positive";
  if (!(o.axis_snap_angle >= 0.0)) return "axis_snap_angle: must be >= 0";
  return {};
}

}  // namespace

RegistrationOptions wholeObjectRegistration() {
  RegistrationOptions o;
  o.model_weight = 1.0;
  o.bars.enabled = false;
  return o;
}

const char* toString(FrameSearchStatus status) {
  switch (status) {
    case FrameSearchStatus::kFound: return "found";
    case FrameSearchStatus::kNotConfident: return "not_confident";
    case FrameSearchStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

std::vector<AxisRotation> axisAlignedRotations() {
  std::vector<AxisRotation> out;
  const char* names[] = {"x", "y", "z", "-x", "-y", "-z"};
  for (const char* up : names)
    for (const char* forward : names) {
      const Eigen::Vector3d u = axisVector(up), f = axisVector(forward);
      if (std::abs(u.dot(f)) > 0.5) continue;
      AxisRotation a;
      a.rotation.row(0) = f.transpose();  // rows: the axes that become canonical x, y, z
      a.rotation.row(1) = u.cross(f).transpose();
      a.rotation.row(2) = u.transpose();
      a.up = up;
      a.forward = forward;
      out.push_back(a);
    }
  return out;
}

FrameSearchResult findFrame(const ShapeSpaceModel& model, const Eigen::MatrixXd& points, const FrameSearchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  FrameSearchResult result;
  if (const std::string bad = checkOptions(options, points); !bad.empty()) {
    result.reason = "frame search: " + bad;
    return result;
  }
  const Eigen::MatrixXd sub = evenSubsample(points, options.max_points);
  const Eigen::MatrixXd surface = evenSubsample(points, options.max_fit_points);
  const Eigen::MatrixXd mean_shape = model.shape(Eigen::VectorXd::Zero(model.latentDimension()));
  const Problem pb{model, sub, surface, mean_shape.colwise().mean().transpose(), mean_shape.col(2).minCoeff()};

  // Coarse: every axis-aligned rotation at every coarse scale.
  const auto& range = options.scale_range;
  const double s0 = std::clamp(rmsRadius(mean_shape) / std::max(rmsRadius(sub), 1e-12), range[0], range[1]);
  std::vector<double> scales;
  for (const double f : options.scale_factors) {
    const double s = std::clamp(s0 * f, range[0], range[1]);
    if (std::none_of(scales.begin(), scales.end(), [&](double t) { return std::max(s, t) / std::min(s, t) < kSameScaleRatio; }))
      scales.push_back(s);
  }
  // One start: the four forward axes per up axis are the yaw starts 90 degrees apart.
  RegistrationOptions coarse = options.registration;
  coarse.max_iterations = std::min(coarse.max_iterations, options.coarse_iterations);
  coarse.yaw_starts = {0.0};
  const std::vector<AxisRotation> axes = axisAlignedRotations();
  result.coarse.resize(axes.size() * scales.size());
  runOn(options.threads, static_cast<int>(result.coarse.size()), [&](int k) {
    const AxisRotation& a = axes[k / scales.size()];
    FrameHypothesis h = evaluate(pb, a.rotation, scales[k % scales.size()], coarse);
    h.up = a.up;
    h.forward = a.forward;
    result.coarse[k] = std::move(h);
  });
  std::stable_sort(result.coarse.begin(), result.coarse.end(),
                   [](const FrameHypothesis& a, const FrameHypothesis& b) { return a.fit_error < b.fit_error; });

  // Refine the best few distinct rotations: the scale by golden section on its logarithm (the
  // registration turning the object about its up axis only), then a common unit.
  std::vector<const FrameHypothesis*> candidates;
  for (const FrameHypothesis& c : result.coarse) {
    if (static_cast<int>(candidates.size()) >= options.refine_candidates || !std::isfinite(c.fit_error)) break;
    if (std::none_of(candidates.begin(), candidates.end(), [&](const FrameHypothesis* r) {
          return rotationAngle(r->rotation, c.rotation) < options.distinct_angle;
        }))
      candidates.push_back(&c);
  }
  const double step = scales.size() > 1 ? kScaleRefineRatio : 1.0;
  std::vector<FrameHypothesis> refined(candidates.size());
  runOn(options.threads, static_cast<int>(candidates.size()), [&](int i) {
    const FrameHypothesis& c = *candidates[i];
    const Eigen::Matrix3d start =
        std::find_if(axes.begin(), axes.end(), [&](const AxisRotation& a) { return a.up == c.up && a.forward == c.forward; })
            ->rotation;
    auto fit = [&](double log_s) { return evaluate(pb, start, std::exp(log_s), options.registration); };
    FrameHypothesis best = fit(std::log(c.scale));
    if (step > 1.0 && options.scale_refine_steps > 0) {
      double lo = std::log(std::max(c.scale / step, range[0])), hi = std::log(std::min(c.scale * step, range[1]));
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      FrameHypothesis f1 = fit(x1), f2 = fit(x2);
      for (int k = 0; k < options.scale_refine_steps; ++k) {
        if (f1.fit_error < f2.fit_error) {
          hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = fit(x1);
        } else {
          lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = fit(x2);
        }
      }
      for (FrameHypothesis* f : {&f1, &f2})
        if (f->fit_error < best.fit_error) best = *f;
      // A file's unit (metres, millimetres, ...) that fits about as well wins: within the
      // family's size spread the latent and the scale trade off.
      for (const double u : options.unit_scales) {
        if (u < range[0] || u > range[1] || std::max(u, best.scale) / std::min(u, best.scale) > options.unit_snap_ratio) continue;
        FrameHypothesis at_unit = fit(std::log(u));
        if (at_unit.fit_error <= best.fit_error * (1.0 + options.unit_fit_tolerance)) best = at_unit;
      }
    }
    best.off_axis_angle = rotationAngle(best.rotation, start);
    best.axis_aligned = best.off_axis_angle < options.axis_snap_angle;
    if (best.axis_aligned) best.rotation = start;
    best.up = c.up;
    best.forward = c.forward;
    refined[i] = std::move(best);
  });
  if (refined.empty()) {
    result.status = FrameSearchStatus::kNotConfident;
    result.reason = "frame search: no hypothesis registered";
    return result;
  }
  std::stable_sort(refined.begin(), refined.end(),
                   [](const FrameHypothesis& a, const FrameHypothesis& b) { return a.fit_error < b.fit_error; });
  result.best = refined.front();
  double alternative = kInf;
  for (const auto* list : {&refined, &result.coarse})
    for (const FrameHypothesis& h : *list)
      if (rotationAngle(h.rotation, result.best.rotation) > options.distinct_angle) alternative = std::min(alternative, h.fit_error);
  result.alternative_fit_error = alternative;
  result.confidence = std::isfinite(alternative) && alternative > 0.0 ? 1.0 - result.best.fit_error / alternative : 1.0;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char buf[256];
  if (result.best.fit_error > options.max_fit_error) {
    std::snprintf(buf, sizeof buf, "frame search: the best frame (up %s, forward %s, scale %.4g) fits the shape space "
                  "only within %.1f mm (at most %.1f mm): not this category, or a scale outside the range",
                  result.best.up.c_str(), result.best.forward.c_str(), result.best.scale, 1e3 * result.best.fit_error,
                  1e3 * options.max_fit_error);
    result.status = FrameSearchStatus::kNotConfident;
    result.reason = buf;
  } else if (result.confidence < options.min_confidence) {
    std::snprintf(buf, sizeof buf, "frame search: confidence %.3f (at least %.3f): the best frame (up %s, forward %s) fits "
                  "within %.1f mm, another one within %.1f mm",
                  result.confidence, options.min_confidence, result.best.up.c_str(), result.best.forward.c_str(),
                  1e3 * result.best.fit_error, 1e3 * alternative);
    result.status = FrameSearchStatus::kNotConfident;
    result.reason = buf;
  } else {
    result.status = FrameSearchStatus::kFound;
  }
  return result;
}

}  // namespace dualpick::shape
