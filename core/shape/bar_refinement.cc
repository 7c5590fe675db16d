// refineBarGrasp (bar_refinement.h): RANSAC circle in the plane across the bar, Gauss-Newton
// on its inliers, the hand moved so its palm touches the fitted circle.
#include "dualpick/core/shape/bar_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace dualpick::shape {
namespace {

struct Circle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

// The circle through three points; false when they are (nearly) collinear.
bool circleThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, Circle& out) {
  const double d = 2.0 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
  if (std::abs(d) < 1e-12) return false;
  const double a2 = a.squaredNorm(), b2 = b.squaredNorm(), c2 = c.squaredNorm();
  out.centre = Eigen::Vector2d(a2 * (b.y() - c.y()) + b2 * (c.y() - a.y()) + c2 * (a.y() - b.y()),
                               a2 * (c.x() - b.x()) + b2 * (a.x() - c.x()) + c2 * (b.x() - a.x())) /
               d;
  out.radius = (a - out.centre).norm();
  return true;
}

// Points just outside the circle (within `clearance` of it), where a bar's fingers go and a body
// fitted by a small circle has its surface going on; with `inside`, also the points inside it,
// where a solid bar has none and a post or a bend seen across has its side (the Kinect's noise
// puts a few there: they only rank the samples, the acceptance counts the outside).
int clutterOf(const std::vector<Eigen::Vector2d>& pts, const Circle& c, double tolerance, double clearance,
              bool inside) {
  int clutter = 0;
  for (const Eigen::Vector2d& q : pts) {
    const double gap = (q - c.centre).norm() - c.radius;
    clutter += (gap > tolerance && gap <= clearance) || (inside && gap < -tolerance) ? 1 : 0;
  }
  return clutter;
}

std::vector<int> inliersOf(const std::vector<Eigen::Vector2d>& pts, const Circle& c, double tolerance) {
  std::vector<int> in;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (std::abs((pts[i] - c.centre).norm() - c.radius) <= tolerance) in.push_back(static_cast<int>(i));
  return in;
}

// Geometric least squares: residual |p - c| - r over the inliers.
Circle refine(const std::vector<Eigen::Vector2d>& pts, const std::vector<int>& in, Circle c) {
  for (int it = 0; it < 8; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const int i : in) {
      const Eigen::Vector2d d = pts[static_cast<std::size_t>(i)] - c.centre;
      const double len = d.norm();
      if (len < 1e-9) continue;
      const Eigen::Vector3d J(-d.x() / len, -d.y() / len, -1.0);
      JtJ += J * J.transpose();
      Jtr += J * (len - c.radius);
    }
    const Eigen::Vector3d step = -JtJ.ldlt().solve(Jtr);
    if (!step.allFinite()) break;
    c.centre += step.head<2>();
    c.radius += step.z();
    if (step.norm() < 1e-7) break;
  }
  return c;
}

// 2 pi minus the largest angular gap between the inliers about the centre.
double arcCovered(const std::vector<Eigen::Vector2d>& pts, const std::vector<int>& in, const Circle& c) {
  std::vector<double> angles;
  for (const int i : in) {
    const Eigen::Vector2d d = pts[static_cast<std::size_t>(i)] - c.centre;
    angles.push_back(std::atan2(d.y(), d.x()));
  }
  if (angles.size() < 2) return 0.0;
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2.0 * M_PI - angles.back();
  for (std::size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
  return 2.0 * M_PI - gap;
}

// The straight extent of the bar whose axis passes through `centre` along `axis` with `radius`:
// slices along the axis, each "bar" (most of its points on the cylinder), "other" (most off it)
// or "empty" (too few points), walked outwards from the slice at 0 (the contact's plane).
// Returns the span of bar slices seen about the contact (m along the axis), found or not.
struct Span {
  double low = 0.0, high = 0.0;
  bool low_end = false, high_end = false;  // that end seen (another part beyond it)
  // m, where that end's other part begins, to better than a slice: the kEdgeRank-th point off the
  // cylinder from the last bar slice outwards (the slices quantise the ends to 5 mm, as large as
  // the field's errors a seen end corrects).
  double low_edge = 0.0, high_edge = 0.0;
};
constexpr std::size_t kEdgeRank = 3;  // a point or two of noise off the cylinder do not end it
Span measureExtent(const Eigen::MatrixXd& points, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                   double radius, const BarRefinementOptions& o, BarRefinement& out) {
  const int half = static_cast<int>(std::ceil(o.max_extent / o.slice));
  std::vector<int> on(static_cast<std::size_t>(2 * half), 0), all(static_cast<std::size_t>(2 * half), 0);
  std::vector<double> off;  // axial coordinates of the points near the axis but off the cylinder
  const double reach = radius + o.along_search;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d d = points.row(i).transpose() - centre;
    const double s = d.dot(axis);
    if (std::abs(s) >= half * o.slice) continue;
    const double rho = (d - s * axis).norm();
    if (rho > reach) continue;
    const auto k = static_cast<std::size_t>(static_cast<int>(std::floor(s / o.slice)) + half);
    ++all[k];
    const bool is_on = std::abs(rho - radius) <= o.along_tolerance;
    on[k] += is_on ? 1 : 0;
    if (!is_on) off.push_back(s);
  }
  enum class Slice { kBar, kOther, kEmpty };
  auto kind = [&](int k) {  // k: slice index from -half to half - 1
    const auto j = static_cast<std::size_t>(k + half);
    if (all[j] < o.slice_min_points) return Slice::kEmpty;
    return on[j] >= o.slice_min_share * all[j] ? Slice::kBar : Slice::kOther;
  };
  // Walks from slice `from` in steps of `step`; the last bar slice before another part, or the
  // reason it is not seen.
  // The other part's first points beyond the last bar slice `last`, up to the end of slice `other`.
  auto edge = [&](int last, int other, int step) {
    const double a = step > 0 ? last * o.slice : other * o.slice;
    const double b = step > 0 ? (other + 1) * o.slice : (last + 1) * o.slice;
    std::vector<double> in;
    for (const double s : off)
      if (s >= a && s < b) in.push_back(step > 0 ? s : -s);
    if (in.empty()) return step > 0 ? other * o.slice : (other + 1) * o.slice;
    const std::size_t rank = std::min(kEdgeRank, in.size()) - 1;
    std::nth_element(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(rank), in.end());
    return step > 0 ? in[rank] : -in[rank];
  };
  auto walk = [&](int from, int step, int& last, std::string& why, double& end) {
    last = from;
    int gap = 0;
    for (int k = from + step; k >= -half && k < half; k += step) {
      const Slice c = kind(k);
      if (c == Slice::kOther) {
        end = edge(last, k, step);
        return true;
      }
      if (c == Slice::kBar) {
        last = k;
        gap = 0;
      } else if (++gap > o.max_gap_slices) {
        why = "its " + std::string(step > 0 ? "upper" : "lower") + " end is out of view";
        return false;
      }
    }
    why = "it runs on past " + std::to_string(o.max_extent) + " m";
    return false;
  };
  if (kind(0) != Slice::kBar && kind(-1) != Slice::kBar) {
    out.extent = BarExtentStatus::kOpen;
    out.extent_reason = "the contact's slice is not on the fitted cylinder";
    return {};
  }
  const int start = kind(0) == Slice::kBar ? 0 : -1;
  int hi = 0, lo = 0;
  std::string why;
  double hi_edge = 0.0, lo_edge = 0.0;
  const bool hi_found = walk(start, 1, hi, why, hi_edge);
  const bool lo_found = walk(start, -1, lo, why, lo_edge);
  const Span span{lo * o.slice, (hi + 1) * o.slice, lo_found, hi_found, lo_edge, hi_edge};
  if (!hi_found || !lo_found) {
    out.extent = BarExtentStatus::kOpen;
    out.extent_reason = why;
    return span;
  }
  out.extent_low = span.low;
  out.extent_high = span.high;
  if (out.extent_high - out.extent_low < o.min_length) {
    out.extent = BarExtentStatus::kTooShort;
    out.extent_reason = "the straight bar is " + std::to_string(out.extent_high - out.extent_low) + " m long (needs " +
                        std::to_string(o.min_length) + ")";
    return span;
  }
  out.extent = BarExtentStatus::kFound;
  return span;
}

// The bar's direction: a cylinder (axis point in the plane across `axis` at `centre`, direction,
// radius) fitted by Gauss-Newton to the points on the first-guess cylinder within the span.
// Returns the fitted direction (same sense as `axis`), or nothing when the fit is short, has
// few points, does not converge or does not fit.
bool fitBarDirection(const Eigen::MatrixXd& points, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                     const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double radius, const Span& span,
                     const BarRefinementOptions& o, Eigen::Vector3d& direction) {
  if (span.high - span.low < o.min_axis_length) return false;
  std::vector<Eigen::Vector3d> in;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d d = points.row(i).transpose() - centre;
    const double s = d.dot(axis);
    if (s < span.low || s > span.high) continue;
    if (std::abs((d - s * axis).norm() - radius) <= o.along_tolerance) in.push_back(d);
  }
  if (static_cast<int>(in.size()) < 2 * o.min_inliers) return false;
  // Parameters: axis point c = g e1 + h e2, direction u ~ axis + a e1 + b e2, radius r.
  Eigen::Matrix<double, 5, 1> x;
  x << 0.0, 0.0, 0.0, 0.0, radius;
  auto residuals = [&](const Eigen::Matrix<double, 5, 1>& p) {
    const Eigen::Vector3d u = (axis + p[0] * e1 + p[1] * e2).normalized();
    const Eigen::Vector3d c = p[2] * e1 + p[3] * e2;
    Eigen::VectorXd r(static_cast<Eigen::Index>(in.size()));
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Eigen::Vector3d d = in[i] - c;
      r[static_cast<Eigen::Index>(i)] = (d - d.dot(u) * u).norm() - p[4];
    }
    return r;
  };
  constexpr double kStep = 1e-6;
  for (int it = 0; it < 10; ++it) {
    const Eigen::VectorXd r0 = residuals(x);
    Eigen::MatrixXd J(r0.size(), 5);
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> xk = x;
      xk[k] += kStep;
      J.col(k) = (residuals(xk) - r0) / kStep;
    }
    const Eigen::Matrix<double, 5, 1> step = (J.transpose() * J).ldlt().solve(-J.transpose() * r0);
    if (!step.allFinite()) return false;
    x += step;
    if (step.norm() < 1e-9) break;
  }
  const Eigen::VectorXd r = residuals(x);
  if (!(std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) <= o.inlier_distance)) return false;
  direction = (axis + x[0] * e1 + x[1] * e2).normalized();
  return true;
}

// The bar's section in the slab of half width half_length along `axis` about `p`: the points
// within search_radius, in (n, fingers) coordinates about p, and the circle fitted to them.
struct Section {
  BarRefinementStatus status = BarRefinementStatus::kNoBar;
  std::string reason;
  Circle circle;
  int points = 0, inliers = 0;
};

// The palm touched the predicted bar at the origin, its centre along +n: a circle of radius r
// about c means the contact moves to c - (r, 0).
Eigen::Vector2d shiftOf(const Circle& c) { return Eigen::Vector2d(c.centre.x() - c.radius, c.centre.y()); }

Section fitSection(const Eigen::MatrixXd& observed_base, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                   const Eigen::Vector3d& axis, const Eigen::Vector3d& fingers, double half_length,
                   const BarRefinementOptions& o) {
  Section out;
  std::vector<Eigen::Vector2d> pts;
  for (Eigen::Index i = 0; i < observed_base.rows(); ++i) {
    const Eigen::Vector3d d = observed_base.row(i).transpose() - p;
    if (std::abs(d.dot(axis)) > half_length) continue;
    const Eigen::Vector2d q(d.dot(n), d.dot(fingers));
    if (q.squaredNorm() <= o.search_radius * o.search_radius) pts.push_back(q);
  }
  out.points = static_cast<int>(pts.size());
  if (out.points < o.min_inliers) {
    out.status = BarRefinementStatus::kTooFewPoints;
    out.reason = std::to_string(out.points) + " observed points about the bar (needs " + std::to_string(o.min_inliers) + ")";
    return out;
  }
  auto acceptable = [&](const Circle& c) {
    return c.radius >= o.min_radius && c.radius <= o.max_radius && shiftOf(c).norm() <= o.max_shift;
  };
  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  // The sample's score: its inliers less its clutter, so a free bar beats a denser patch of the
  // body next to it that a small circle also fits.
  Circle best;
  std::size_t best_count = 0;
  double best_score = 0.0;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const std::size_t i = pick(rng), j = pick(rng), k = pick(rng);
    Circle c;
    if (i == j || j == k || i == k || !circleThrough(pts[i], pts[j], pts[k], c) || !acceptable(c)) continue;
    const std::size_t count = inliersOf(pts, c, o.inlier_distance).size();
    if (count < static_cast<std::size_t>(o.min_inliers)) continue;
    const double score =
        static_cast<double>(count) - o.clutter_penalty * clutterOf(pts, c, o.inlier_distance, o.clearance, true);
    if (best_count == 0 || score > best_score) {
      best_count = count;
      best_score = score;
      best = c;
    }
  }
  if (best_count == 0) {
    out.reason = "no circle of radius " + std::to_string(o.min_radius) + "-" + std::to_string(o.max_radius) +
                 " m within " + std::to_string(o.max_shift) + " m holds " + std::to_string(o.min_inliers) + " of the " +
                 std::to_string(out.points) + " points";
    return out;
  }
  // The least squares may run off along a nearly straight arc; then the sample's circle stands.
  Circle fitted = refine(pts, inliersOf(pts, best, o.inlier_distance), best);
  if (!acceptable(fitted) || inliersOf(pts, fitted, o.inlier_distance).size() < best_count) fitted = best;
  const std::vector<int> in = inliersOf(pts, fitted, o.inlier_distance);
  out.circle = fitted;
  out.inliers = static_cast<int>(in.size());
  const double arc = arcCovered(pts, in, fitted);
  const int clutter = clutterOf(pts, fitted, o.inlier_distance, o.clearance, false);
  if (!acceptable(fitted) || out.inliers < o.min_inliers || arc < o.min_arc || clutter > o.max_clutter * out.inliers) {
    out.reason = "the fitted circle (radius " + std::to_string(fitted.radius) + " m, " + std::to_string(out.inliers) +
                 " inliers over " + std::to_string(arc) + " rad, " + std::to_string(clutter) +
                 " points just outside) is not a free bar near the prediction";
    return out;
  }
  out.status = BarRefinementStatus::kRefined;
  return out;
}

void check(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("refineBarGrasp: options.") + field + " " + what);
}

}  // namespace

const char* toString(BarRefinementStatus status) {
  switch (status) {
    case BarRefinementStatus::kRefined: return "refined";
    case BarRefinementStatus::kDisabled: return "disabled";
    case BarRefinementStatus::kTooFewPoints: return "too few points";
    case BarRefinementStatus::kNoBar: return "no bar";
  }
  return "?";
}

const char* toString(BarExtentStatus status) {
  switch (status) {
    case BarExtentStatus::kNotRun: return "not run";
    case BarExtentStatus::kFound: return "found";
    case BarExtentStatus::kOneEnd: return "one end";
    case BarExtentStatus::kOpen: return "open";
    case BarExtentStatus::kTooShort: return "too short";
    case BarExtentStatus::kTooFar: return "too far";
  }
  return "?";
}

double BarRefinement::contactFraction() const {
  if (extent != BarExtentStatus::kFound) return std::numeric_limits<double>::quiet_NaN();
  return -extent_low / (extent_high - extent_low);
}

BarRefinement refineBarGrasp(const Eigen::MatrixXd& observed_base, const Eigen::Isometry3d& grasp_base,
                             const Eigen::Vector3d& palm_contact, const BarRefinementOptions& o,
                             double bar_fraction, const Eigen::MatrixXd* reconstruction_base) {
  BarRefinement out;
  if (!o.enabled) {
    out.reason = "disabled";
    return out;
  }
  check(o.half_length > 0.0 && o.search_radius > 0.0, "half_length and search_radius", "must be > 0");
  check(o.slab_search >= 0.0, "slab_search", "must be >= 0");
  check(o.fallback_half_length >= 0.0 && o.fallback_half_length < o.half_length, "fallback_half_length",
        "must be >= 0 and < half_length");
  check(o.min_radius > 0.0 && o.max_radius > o.min_radius, "min_radius / max_radius", "must be 0 < min < max");
  check(o.inlier_distance > 0.0 && o.max_shift > 0.0, "inlier_distance and max_shift", "must be > 0");
  check(o.wide_search_radius == 0.0 || (o.wide_search_radius > o.search_radius && o.wide_max_shift > o.max_shift),
        "wide_search_radius / wide_max_shift", "must be 0 (no wider search) or above search_radius / max_shift");
  check(o.min_inliers >= 3 && o.ransac_iterations >= 1, "min_inliers / ransac_iterations", "must be >= 3 / >= 1");
  check(o.clearance >= 0.0 && o.max_clutter >= 0.0 && o.clutter_penalty >= 0.0, "clearance, max_clutter and clutter_penalty",
        "must be >= 0");
  check(o.slice > 0.0 && o.max_extent >= o.slice && o.along_tolerance > 0.0 && o.along_search >= 0.0,
        "slice / max_extent / along_tolerance / along_search", "must be > 0, max_extent >= slice");
  check(o.slice_min_points >= 1 && o.slice_min_share > 0.0 && o.slice_min_share <= 1.0 && o.max_gap_slices >= 0,
        "slice_min_points / slice_min_share / max_gap_slices", "must be >= 1 / in (0, 1] / >= 0");
  check(o.min_length >= 0.0 && o.max_along_shift >= 0.0, "min_length and max_along_shift", "must be >= 0");
  check(o.min_axis_length >= 0.0 && o.max_tilt >= 0.0, "min_axis_length and max_tilt", "must be >= 0");
  check(o.max_end_shift >= 0.0 && o.max_end_radius >= 0.0, "max_end_shift and max_end_radius", "must be >= 0");
  if (!(std::isnan(bar_fraction) || (bar_fraction >= 0.0 && bar_fraction <= 1.0)))
    throw std::invalid_argument("refineBarGrasp: bar_fraction must be in [0, 1] or NaN, got " + std::to_string(bar_fraction));
  if (observed_base.cols() != 3) throw std::invalid_argument("refineBarGrasp: observed cloud must have 3 columns");
  if (reconstruction_base && reconstruction_base->cols() != 3)
    throw std::invalid_argument("refineBarGrasp: reconstruction must have 3 columns");

  const Eigen::Vector3d p = grasp_base * palm_contact;
  const Eigen::Vector3d n = grasp_base.linear().col(0), axis = grasp_base.linear().col(1),
                        fingers = grasp_base.linear().col(2);
  // The slab at the prediction first, then the slabs beside it along the bar, nearest first: a
  // contact predicted a centimetre or two along a short grip puts its slab on the bend or the
  // arm that joins the grip to the body, where no section of the grip is seen.
  // Then the same with the narrower slabs: a grip shorter than the slab (a can's 2-3 cm rear
  // grip between its arms) shows its arms in every slab of the first width.
  std::vector<std::pair<double, double>> slabs;  // (offset, half width)
  for (const double half : {o.half_length, o.fallback_half_length}) {
    if (!(half > 0.0)) continue;  // no fallback
    slabs.emplace_back(0.0, half);
    for (double d = half; d <= o.slab_search + 1e-9; d += half) {
      slabs.emplace_back(d, half);
      slabs.emplace_back(-d, half);
    }
  }
  // Then all again, farther out.
  BarRefinementOptions wider = o;
  wider.search_radius = o.wide_search_radius;
  wider.max_shift = o.wide_max_shift;
  const BarRefinementOptions& wide = wider;
  const bool widen = o.wide_search_radius > 0.0;
  Section section;
  double offset = 0.0, slab_half = 0.0;
  bool found = false;
  for (const BarRefinementOptions* pass : {&o, &wide}) {
    if (found || (pass == &wide && !widen)) break;
    for (std::size_t k = 0; k < slabs.size(); ++k) {
      const auto [d, half] = slabs[k];
      const Section here = fitSection(observed_base, p + d * axis, n, axis, fingers, half, *pass);
      if (k == 0 && pass == &o) section = here;  // its reason stands when no slab has a bar
      if (here.status == BarRefinementStatus::kRefined) {
        section = here;
        offset = d;
        slab_half = half;
        found = true;
        break;
      }
    }
  }
  out.points = section.points;
  out.inliers = section.inliers;
  out.radius = section.circle.radius;
  if (section.status != BarRefinementStatus::kRefined) {
    out.status = section.status;
    out.reason = section.reason;
    if (slabs.size() > 1) out.reason += " (nor a bar within " + std::to_string(o.slab_search) + " m along it)";
    if (widen) out.reason += " (nor within " + std::to_string(o.wide_max_shift) + " m of it)";
    return out;
  }
  const Circle fitted = section.circle;
  const Eigen::Vector2d s = shiftOf(fitted);
  out.shift = s.x() * n + s.y() * fingers;
  out.status = BarRefinementStatus::kRefined;
  out.correction = Eigen::Translation3d(out.shift) * Eigen::Isometry3d::Identity();
  if (!o.along && !o.tilt) return out;
  const Eigen::Vector3d bar_centre = p + offset * axis + fitted.centre.x() * n + fitted.centre.y() * fingers;
  const Span span = measureExtent(observed_base, bar_centre, axis, fitted.radius, o, out);
  if (out.extent == BarExtentStatus::kFound || out.extent == BarExtentStatus::kTooShort) {
    out.extent_low += offset;  // from the predicted contact, not the slab's centre
    out.extent_high += offset;
  }
  // Turned about the palm normal through the refined contact so that the palm's y lies along the
  // fitted bar as seen in the palm's plane: the hand keeps its approach (a bar that leans towards
  // the palm is held as the categories' grasps hold it, objects::barGrasp's projected axis).
  Eigen::Vector3d direction;
  if (o.tilt && fitBarDirection(observed_base, bar_centre, axis, n, fingers, fitted.radius, span, o, direction) &&
      (direction - direction.dot(n) * n).norm() > 0.5) {
    direction = (direction - direction.dot(n) * n).normalized();
    const double tilt = std::acos(std::clamp(direction.dot(axis), -1.0, 1.0));
    if (tilt <= o.max_tilt) {
      out.tilt = tilt;
      const Eigen::Vector3d pivot = p + out.shift;
      out.correction = Eigen::Translation3d(pivot) * Eigen::Quaterniond::FromTwoVectors(axis, direction) *
                       Eigen::Translation3d(-pivot) * out.correction;
    }
  }
  if (!o.along) return out;
  // The same bar on the reconstruction, about the same place along it (spans from the slab's
  // centre, as the view's).
  auto rebuiltSpan = [&](Span& r) {
    if (!reconstruction_base) return false;
    const Section rebuilt = fitSection(*reconstruction_base, p + offset * axis, n, axis, fingers, slab_half, o);
    if (rebuilt.status != BarRefinementStatus::kRefined) return false;
    BarRefinement measured;
    const Eigen::Vector3d centre =
        p + offset * axis + rebuilt.circle.centre.x() * n + rebuilt.circle.centre.y() * fingers;
    r = measureExtent(*reconstruction_base, centre, axis, rebuilt.circle.radius, o, measured);
    return true;
  };
  double along = 0.0;
  double limit = o.max_along_shift;
  Span r;
  if (out.extent == BarExtentStatus::kFound && !std::isnan(bar_fraction)) {
    along = out.extent_low + bar_fraction * (out.extent_high - out.extent_low);
  } else if (out.extent == BarExtentStatus::kOpen && o.end_anchor && fitted.radius <= o.max_end_radius &&
             span.low_end != span.high_end && rebuiltSpan(r)) {
    // One end seen: where the reconstruction's is, from the predicted contact, the seen one should be.
    if (span.low_end && r.low_end) along = span.low_edge - r.low_edge;
    else if (span.high_end && r.high_end) along = span.high_edge - r.high_edge;
    else return out;
    limit = o.max_end_shift;
    out.extent = BarExtentStatus::kOneEnd;
    out.extent_reason = std::string("placed from its ") + (span.low_end ? "lower" : "upper") + " end (" +
                        out.extent_reason + ")";
  } else {
    return out;
  }
  if (std::abs(along) > limit) {
    out.extent = BarExtentStatus::kTooFar;
    out.extent_reason = "the hand would move " + std::to_string(along) + " m along the bar (at most " +
                        std::to_string(limit) + ")";
    return out;
  }
  out.along_shift = along;
  out.shift += along * axis;
  out.correction = Eigen::Translation3d(along * axis) * out.correction;
  return out;
}

}  // namespace dualpick::shape
