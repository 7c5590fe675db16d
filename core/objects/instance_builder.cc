#include <algorithm>
#include "instance_builder.h"

#include <cmath>
#include <stdexcept>

namespace dualpick::objects::detail {
namespace {

constexpr double kTestWidening = 0.25;  // of the training width, on each side

// SplitMix64: decorrelates the seeds of neighbouring instances.
unsigned long long mix(unsigned long long x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

unsigned long long hashString(const std::string& s) {
  unsigned long long h = 1469598103934665603ULL;  // FNV-1a
  for (const unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

// Points on the rim of circles of radius r around the segment's ends plus the two cap poles:
// their hull is a capsule up to the polygonal approximation (which stays inside it, so the
// ring radius is enlarged to circumscribe the true circle).
std::vector<Eigen::Vector3d> capsulePoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  constexpr int kRing = 16;
  constexpr int kLatitudes = 3;
  Eigen::Vector3d axis = b - a;
  if (axis.norm() < 1e-9) axis = Eigen::Vector3d::UnitZ();
  axis.normalize();
  const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
  const double rc = r / std::cos(M_PI / kRing);  // circumscribe
  std::vector<Eigen::Vector3d> pts;
  for (int end = 0; end < 2; ++end) {
    const Eigen::Vector3d c = end ? b : a;
    const double sign = end ? 1.0 : -1.0;
    for (int lat = 0; lat < kLatitudes; ++lat) {
      const double phi = 0.5 * M_PI * lat / kLatitudes;  // 0 = equator
      const double ring = rc / std::cos(0.25 * M_PI / kLatitudes) * std::cos(phi);
      const double h = rc / std::cos(0.25 * M_PI / kLatitudes) * std::sin(phi);
      for (int k = 0; k < kRing; ++k) {
        const double t = 2 * M_PI * k / kRing;
        pts.push_back(c + sign * h * axis + ring * (std::cos(t) * u + std::sin(t) * v));
      }
    }
    pts.push_back(c + sign * rc * axis);
  }
  return pts;
}

}  // namespace

ParameterSampler::ParameterSampler(const std::string& category, unsigned long long seed, Split split, int index)
    : rng_(mix(mix(seed ^ hashString(category)) + (split == Split::kTest ? 0x5eedULL : 0ULL) + static_cast<unsigned>(index))),
      split_(split) {}

double ParameterSampler::uniform(const std::string& name, double lo, double hi) {
  double a = lo, b = hi;
  if (split_ == Split::kTest) {
    a -= kTestWidening * (hi - lo);
    b += kTestWidening * (hi - lo);
  }
  const double x = std::uniform_real_distribution<double>(a, b)(rng_);
  if (x < lo || x > hi) novel_ = true;
  values_[name] = x;
  return x;
}

int ParameterSampler::choice(const std::string& name, int count) {
  const int k = std::uniform_int_distribution<int>(0, count - 1)(rng_);
  values_[name] = k;
  return k;
}

bool ParameterSampler::bernoulli(const std::string& name, double p) {
  const bool b = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p;
  values_[name] = b ? 1.0 : 0.0;
  return b;
}

void ParameterSampler::restart() {
  novel_ = false;
  values_.clear();
}

void PartBuilder::add(const sdf::Field& f) { field_ = field_ ? sdf::smoothUnite(field_, f, blend_) : f; }

void PartBuilder::capsule(const std::string& name, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  add(sdf::capsule(a, b, r));
  parts_.push_back({name, capsulePoints(a, b, r)});
}

void PartBuilder::tube(const std::string& name, const std::vector<Eigen::Vector3d>& points, double r) {
  add(sdf::tube(points, r));
  for (size_t i = 0; i + 1 < points.size(); ++i)
    parts_.push_back({name + "_" + std::to_string(i), capsulePoints(points[i], points[i + 1], r)});
}

void PartBuilder::sphere(const std::string& name, const Eigen::Vector3d& c, double r) {
  add(sdf::sphere(c, r));
  parts_.push_back({name, capsulePoints(c, c, r)});
}

void PartBuilder::box(const std::string& name, const Eigen::Isometry3d& T, const Eigen::Vector3d& half,
                      double rounding) {
  add(sdf::roundedBox(T, half, rounding));
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 8; ++k)
    pts.push_back(T * Eigen::Vector3d((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(),
                                      (k & 4 ? 1 : -1) * half.z()));
  parts_.push_back({name, pts});
}

void PartBuilder::taperedBody(const std::string& name, double z0, double z1, const Eigen::Vector2d& bottom,
                              const Eigen::Vector2d& top, double rounding, const Eigen::Isometry3d& T) {
  add(sdf::taperedEllipticCylinder(z0, z1, bottom, top, rounding, T));
  constexpr int kRing = 32, kLevels = 6;
  const double grow = 1.0 / std::cos(M_PI / kRing);
  std::vector<Eigen::Vector3d> pts;
  for (int l = 0; l <= kLevels; ++l) {
    const double s = static_cast<double>(l) / kLevels;
    const Eigen::Vector2d radii = (1 - s) * bottom + s * top;
    for (int k = 0; k < kRing; ++k) {
      const double t = 2 * M_PI * k / kRing;
      pts.push_back(T * Eigen::Vector3d(grow * radii.x() * std::cos(t), grow * radii.y() * std::sin(t),
                                        z0 + s * (z1 - z0)));
    }
  }
  parts_.push_back({name, pts});
}

void PartBuilder::detail(const sdf::Field& f) { add(f); }

ObjectInstance newInstance(const std::string& category, const GenerateOptions& options, Split split, int index,
                           const ParameterSampler& sampler) {
  ObjectInstance o;
  o.category = category;
  o.split = split;
  o.seed = options.seed;
  o.name = category + "_" + toString(split) + "_" + (index < 10 ? "0" : "") + std::to_string(index);
  o.parameters = sampler.values();
  return o;
}

void finishInstance(ObjectInstance& instance, const PartBuilder& parts, double density, double wall, double cell) {
  if (!parts.field()) throw std::logic_error(instance.name + ": no parts");
  // Bounds from the collision points, which contain the surface.
  Eigen::AlignedBox3d bounds;
  for (const auto& part : parts.parts())
    for (const auto& p : part.points) bounds.extend(p);
  bounds.min().array() -= 3 * cell;
  bounds.max().array() += 3 * cell;
  instance.surface = sdf::mesh(parts.field(), bounds, cell);
  instance.collision = parts.parts();
  if (std::abs(instance.surface.bounds().min().z()) > cell)
    throw std::logic_error(instance.name + ": the surface does not rest on z = 0 (lowest point " +
                           std::to_string(instance.surface.bounds().min().z()) + " m)");

  MassProperties solid = massProperties(instance.surface);
  if (wall > 0) {
    // Hollow: subtract the solid inside the inner wall (mass moments are additive).
    const sdf::Field outer = parts.field();
    const sdf::Field inside_wall = [outer, wall](const Eigen::Vector3d& p) { return outer(p) + wall; };
    const MassProperties inner = massProperties(sdf::mesh(inside_wall, bounds, cell));
    const auto secondMoment = [](const MassProperties& m) {
      // About the origin: I_o = I_c + V (|c|^2 1 - c c^T).
      return Eigen::Matrix3d(m.inertia_unit + m.volume * (m.centroid.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                          m.centroid * m.centroid.transpose()));
    };
    MassProperties shell;
    shell.volume = solid.volume - inner.volume;
    shell.centroid = (solid.volume * solid.centroid - inner.volume * inner.centroid) / shell.volume;
    const Eigen::Matrix3d I_origin = secondMoment(solid) - secondMoment(inner);
    shell.inertia_unit = I_origin - shell.volume * (shell.centroid.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                    shell.centroid * shell.centroid.transpose());
    solid = shell;
  }
  instance.density = density;
  instance.mass = density * solid.volume;
  instance.com = solid.centroid;
  instance.inertia = density * solid.inertia_unit;
}

HandGrasp barGrasp(const std::string& region, bool right_hand, const Eigen::Vector3d& centre,
                   const Eigen::Vector3d& axis, const Eigen::Vector3d& approach, double bar_radius, BarSeat seat,
                   double retreat) {
  Eigen::Matrix3d R;
  R.col(0) = approach.normalized();                                          // palm normal
  R.col(1) = (axis - axis.dot(R.col(0)) * R.col(0)).normalized();           // along the bar
  R.col(2) = R.col(0).cross(R.col(1));                                      // fingers
  HandGrasp g;
  g.region = region;
  g.T_object_grasp.linear() = R;
  g.T_object_grasp.translation() = centre - R * barCentreInPalm(right_hand, bar_radius, seat);
  g.palm_contact = barCentreInPalm(right_hand, 0.0, seat);
  // The SVH wraps the bar from its palm: it comes along the palm normal. The HERI holds it
  // between its finger row and its thumb, which lie on either side of the palm normal: it
  // slides on along its fingers, the bar entering between them from the tips.
  g.T_object_pregrasp = g.T_object_grasp;
  g.T_object_pregrasp.translation() -= retreat * (right_hand ? R.col(0) : R.col(2));
  g.posture = "power";
  return g;
}

}  // namespace dualpick::objects::detail

namespace dualpick::objects {

Eigen::Vector3d barCentreInPalm(bool right_hand, double bar_radius, BarSeat seat) {
  // SVH: over the palm plate (x ~ 0.012 m) at the finger knuckles, or pressed onto the palm
  // frame's plane (the guarded approach stops on the contact) 4.5 cm nearer the wrist; HERI:
  // at the base of its fingers, in front of the palm block. The knuckle seat is 0.125 m out: 3 cm
  // nearer the wrist the fingers close above a drill's 16-20 mm grip, which slides out at the lift.
  if (!right_hand) return Eigen::Vector3d(-0.02 + bar_radius, 0.0, 0.035);
  return seat == BarSeat::kPalm ? Eigen::Vector3d(bar_radius, 0.0, 0.08) : Eigen::Vector3d(0.017 + bar_radius, 0.0, 0.125);
}

double FunctionalRegion::distanceToCore(const Eigen::Vector3d& p) const {
  if (path.empty()) return (p - centre).norm();
  double best = (p - path.front()).norm();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d a = path[k], ab = path[k + 1] - a;
    const double t = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

Eigen::Vector3d graspAnchor(const HandGrasp& grasp) { return grasp.T_object_grasp * grasp.palm_contact; }

}  // namespace dualpick::objects
