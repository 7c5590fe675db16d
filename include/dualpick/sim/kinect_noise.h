// Kinect v2 depth-noise model after Fankhauser et al., "Kinect v2 for mobile robot navigation:
// evaluation and modeling", ICAR 2015. Pure functions on caller-owned buffers; thread-safe as
// long as each thread passes its own depth image and random engine.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::sim {

// All lengths in metres, angles in degrees, lateral noise in pixels.
struct KinectNoiseOptions {
  // false: an ideal sensor; only the range limits of the intrinsics are applied.
  bool enabled = true;
  std::uint64_t seed = 42;

  // Axial noise sigma_z(z, theta) = a0 + a1 z + a2 z^2 + a3 z^1.5 theta^2 / (pi/2 - theta)^2
  // (sigma in mm, z in m, theta in rad): the fit of Fankhauser et al. 2015 for the Kinect v2
  // (their axial-noise model, as reported in the paper's noise-model section).
  double axial_a0_mm = 1.5;
  double axial_a1_mm_per_m = -0.5;
  double axial_a2_mm_per_m2 = 0.3;
  double axial_a3_mm_per_m1_5 = 0.1;
  double axial_scale = 1.0;  // multiplies sigma_z (e.g. 0 for lateral/invalid effects only)

  // Lateral noise: each pixel returns the depth of a neighbour displaced by N(0, sigma_l^2)
  // pixels on each axis (rounded to the nearest pixel). Fankhauser et al. found the lateral
  // noise nearly independent of distance and angle, at about one pixel; 0.8 px is used here.
  double lateral_sigma_px = 0.8;

  // Invalid returns.
  // Incidence angle (surface normal vs. viewing ray) above which the sensor returns nothing;
  // Fankhauser et al. measured up to ~70-80 deg before the return vanished; 78 deg is used.
  double max_incidence_deg = 78.0;
  // Flying-pixel removal at depth discontinuities, as the Kinect v2 driver's edge filter does:
  // a pixel is invalid when one of its 4-neighbours is invalid (0) or differs in depth by more
  // than max(edge_jump_min_m, edge_jump_rel * z). The thresholds are this project's choice,
  // loose enough to keep a plane up to ~85 deg incidence.
  double edge_jump_min_m = 0.02;
  double edge_jump_rel = 0.03;
  // Pixels that drop out at random (multipath, low IR return); this project's choice.
  double dropout_rate = 0.002;
};

// sigma_z in metres for depth z (m) and incidence angle theta (rad); theta is clamped below pi/2.
double kinectAxialSigma(const KinectNoiseOptions& options, double z, double theta);

// Per-pixel incidence angle (rad) of the surface seen in `depth` (row-major, width x height of
// the intrinsics, 0 = invalid): the normal is estimated from the depth image gradient (central
// differences of back-projected neighbours, one-sided at invalid neighbours and discontinuities)
// and compared with the viewing ray. -1 where no estimate exists (invalid pixel, no neighbours).
std::vector<float> incidenceAngles(const robot::CameraIntrinsics& intrinsics, const KinectNoiseOptions& options,
                                   const std::vector<float>& depth);

// Applies the model to a noise-free depth image in place (metres along the optical axis,
// 0 = invalid). Deterministic for a given engine state: the same seed gives the same image.
// When options.enabled is false only the range limits [min_depth, max_depth] are applied.
// Throws std::invalid_argument when depth.size() != width * height of the intrinsics or an
// option is out of range (negative sigma, rate outside [0, 1], ...), naming it.
void applyKinectNoise(const robot::CameraIntrinsics& intrinsics, const KinectNoiseOptions& options,
                      std::vector<float>& depth, std::mt19937_64& rng);
// Same, with an engine seeded from options.seed.
void applyKinectNoise(const robot::CameraIntrinsics& intrinsics, const KinectNoiseOptions& options,
                      std::vector<float>& depth);

}  // namespace dualpick::sim
