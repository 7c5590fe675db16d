#include "dualpick/sim/kinect_noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dualpick::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Incidence angles are clamped this far below 90 deg so that sigma_z stays finite.
constexpr double kMaxThetaRad = kPi / 2 - 1e-3;

void checkOptions(const robot::CameraIntrinsics& in, const KinectNoiseOptions& o, size_t depth_size) {
  if (in.width <= 0 || in.height <= 0)
    throw std::invalid_argument("applyKinectNoise: intrinsics size " + std::to_string(in.width) + "x" +
                                std::to_string(in.height) + " must be positive");
  const size_t expected = static_cast<size_t>(in.width) * static_cast<size_t>(in.height);
  if (depth_size != expected)
    throw std::invalid_argument("applyKinectNoise: depth has " + std::to_string(depth_size) + " pixels, intrinsics " +
                                std::to_string(in.width) + "x" + std::to_string(in.height) + " need " +
                                std::to_string(expected));
  if (!(in.fx > 0) || !(in.fy > 0)) throw std::invalid_argument("applyKinectNoise: intrinsics fx, fy must be > 0");
  if (!(in.min_depth >= 0) || !(in.max_depth > in.min_depth))
    throw std::invalid_argument("applyKinectNoise: intrinsics need 0 <= min_depth < max_depth (got " +
                                std::to_string(in.min_depth) + ", " + std::to_string(in.max_depth) + ")");
  if (!(o.lateral_sigma_px >= 0))
    throw std::invalid_argument("KinectNoiseOptions.lateral_sigma_px must be >= 0, got " +
                                std::to_string(o.lateral_sigma_px));
  if (!(o.axial_scale >= 0))
    throw std::invalid_argument("KinectNoiseOptions.axial_scale must be >= 0, got " + std::to_string(o.axial_scale));
  if (!(o.dropout_rate >= 0 && o.dropout_rate <= 1))
    throw std::invalid_argument("KinectNoiseOptions.dropout_rate must be in [0, 1], got " +
                                std::to_string(o.dropout_rate));
  if (!(o.max_incidence_deg > 0 && o.max_incidence_deg <= 90))
    throw std::invalid_argument("KinectNoiseOptions.max_incidence_deg must be in (0, 90], got " +
                                std::to_string(o.max_incidence_deg));
  if (!(o.edge_jump_min_m > 0) || !(o.edge_jump_rel >= 0))
    throw std::invalid_argument("KinectNoiseOptions.edge_jump_min_m must be > 0 and edge_jump_rel >= 0");
}

double jumpThreshold(const KinectNoiseOptions& o, double z) { return std::max(o.edge_jump_min_m, o.edge_jump_rel * z); }

// One image's geometry: back-projection and neighbour tests.
struct DepthView {
  const robot::CameraIntrinsics& in;
  const KinectNoiseOptions& o;
  const std::vector<float>& depth;

  float at(int u, int v) const { return depth[static_cast<size_t>(v) * static_cast<size_t>(in.width) + u]; }
  bool inside(int u, int v) const { return u >= 0 && v >= 0 && u < in.width && v < in.height; }
  // A neighbour that lies on the same surface as a pixel of depth z.
  bool continuous(int u, int v, double z) const {
    if (!inside(u, v)) return false;
    const float zn = at(u, v);
    return zn > 0 && std::abs(zn - z) <= jumpThreshold(o, z);
  }
  Eigen::Vector3d point(int u, int v) const { return in.backProject(u, v, at(u, v)); }
};

}  // namespace

double kinectAxialSigma(const KinectNoiseOptions& o, double z, double theta) {
  const double t = std::clamp(std::abs(theta), 0.0, kMaxThetaRad);
  const double angular = t * t / ((kPi / 2 - t) * (kPi / 2 - t));
  const double sigma_mm = o.axial_a0_mm + o.axial_a1_mm_per_m * z + o.axial_a2_mm_per_m2 * z * z +
                          o.axial_a3_mm_per_m1_5 * std::pow(z, 1.5) * angular;
  return o.axial_scale * std::max(sigma_mm, 0.0) * 1e-3;
}

std::vector<float> incidenceAngles(const robot::CameraIntrinsics& in, const KinectNoiseOptions& o,
                                   const std::vector<float>& depth) {
  const DepthView view{in, o, depth};
  std::vector<float> theta(depth.size(), -1.0f);
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const double z = view.at(u, v);
      if (!(z > 0)) continue;
      const Eigen::Vector3d p = view.point(u, v);
      // Tangent along one image axis: central difference where both neighbours are on the
      // surface, one-sided where only one is.
      auto tangent = [&](int du, int dv, Eigen::Vector3d& t) {
        const bool plus = view.continuous(u + du, v + dv, z);
        const bool minus = view.continuous(u - du, v - dv, z);
        if (plus && minus) t = view.point(u + du, v + dv) - view.point(u - du, v - dv);
        else if (plus) t = view.point(u + du, v + dv) - p;
        else if (minus) t = p - view.point(u - du, v - dv);
        else return false;
        return true;
      };
      Eigen::Vector3d tu, tv;
      if (!tangent(1, 0, tu) || !tangent(0, 1, tv)) continue;
      const Eigen::Vector3d n = tu.cross(tv);
      const double nn = n.norm() * p.norm();
      if (!(nn > 0)) continue;
      const double c = std::clamp(std::abs(n.dot(p)) / nn, 0.0, 1.0);
      theta[static_cast<size_t>(v) * static_cast<size_t>(in.width) + u] = static_cast<float>(std::acos(c));
    }
  }
  return theta;
}

void applyKinectNoise(const robot::CameraIntrinsics& in, const KinectNoiseOptions& o, std::vector<float>& depth,
                      std::mt19937_64& rng) {
  checkOptions(in, o, depth.size());
  auto in_range = [&](double z) { return z >= in.min_depth && z <= in.max_depth; };
  if (!o.enabled) {
    for (float& z : depth)
      if (!in_range(z)) z = 0.0f;
    return;
  }

  const std::vector<float> clean = depth;
  const DepthView view{in, o, clean};
  const std::vector<float> theta = incidenceAngles(in, o, clean);
  const double max_theta = o.max_incidence_deg * kPi / 180.0;

  // Pixels whose return the sensor loses: grazing incidence, no normal estimate, or a
  // discontinuity (or invalid pixel) next to them (flying pixels).
  std::vector<std::uint8_t> lost(clean.size(), 0);
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(in.width) + u;
      const double z = clean[i];
      bool bad = !(z > 0) || theta[i] < 0 || theta[i] > max_theta;
      const int nu[4] = {u + 1, u - 1, u, u};
      const int nv[4] = {v, v, v + 1, v - 1};
      for (int k = 0; k < 4 && !bad; ++k)
        if (view.inside(nu[k], nv[k]) && !view.continuous(nu[k], nv[k], z)) bad = true;
      lost[i] = bad ? 1 : 0;
    }
  }

  // Lateral displacement round(N(0, sigma_l^2)) per axis, drawn by inverse CDF from a table
  // of that discrete distribution (exact, and cheaper than two Gaussian draws a pixel).
  constexpr int kMaxShift = 4;
  double cdf[2 * kMaxShift + 1];
  for (int k = -kMaxShift; k <= kMaxShift; ++k) {
    const double x = k + 0.5;
    cdf[k + kMaxShift] = o.lateral_sigma_px > 0 ? 0.5 * std::erfc(-x / (o.lateral_sigma_px * std::sqrt(2.0)))
                                                : (x > 0 ? 1.0 : 0.0);
  }
  cdf[2 * kMaxShift] = 1.0;
  auto shift = [&](std::uint32_t bits) {
    const double p = (bits + 0.5) * (1.0 / 4294967296.0);
    int k = 0;
    while (cdf[k] < p) ++k;
    return k - kMaxShift;
  };

  // Every pixel draws the same numbers, so the stream does not depend on the scene.
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const std::uint64_t lateral_bits = rng();
      const double drop = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
      const double axial = gauss(rng);
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(in.width) + u;
      int su = u + shift(static_cast<std::uint32_t>(lateral_bits));
      int sv = v + shift(static_cast<std::uint32_t>(lateral_bits >> 32));
      if (!view.inside(su, sv)) {
        su = u;
        sv = v;
      }
      const size_t s = static_cast<size_t>(sv) * static_cast<size_t>(in.width) + su;
      if (lost[s] || drop < o.dropout_rate) {
        depth[i] = 0.0f;
        continue;
      }
      const double z = clean[s] + kinectAxialSigma(o, clean[s], theta[s]) * axial;
      depth[i] = in_range(z) ? static_cast<float>(z) : 0.0f;
    }
  }
}

void applyKinectNoise(const robot::CameraIntrinsics& in, const KinectNoiseOptions& o, std::vector<float>& depth) {
  std::mt19937_64 rng(o.seed);
  applyKinectNoise(in, o, depth, rng);
}

}  // namespace dualpick::sim
