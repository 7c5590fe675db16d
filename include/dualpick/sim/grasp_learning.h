// Sampled grasp learning (RA-L 2018 §III-D): motions sampled around a transferred canonical
// grasping motion, executed in the floating hand, the best functional one kept. Pure functions
// of their inputs and seeds; executeMotions runs its own threads (one FloatingHand each).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "dualpick/sim/floating_hand.h"

namespace dualpick::sim {

struct GraspSamplingOptions {
  int samples = 40;                // K motions per instance (the transferred one comes first, unperturbed)
  double translation_sigma = 0.02; // m, per component
  double max_translation = 0.04;   // m, per component (RA-L)
  double max_rotation = 0.2;       // rad (RA-L): a uniform random rotation conditioned on this
};

// `around` first, then samples - 1 perturbed copies: the same rigid motion applied to its
// pre-grasp and grasp, turning about `pivot` (object frame: the point the hand holds).
// Throws std::invalid_argument naming a bad option.
std::vector<GraspMotion> sampleMotions(const GraspMotion& around, const Eigen::Vector3d& pivot,
                                       const GraspSamplingOptions& options, unsigned long long seed);

// Each motion executed once in a fresh state of `world`, on `jobs` threads; results in order.
std::vector<FloatingHandResult> executeMotions(const std::shared_ptr<const FloatingHandWorld>& world,
                                               const std::vector<GraspMotion>& motions, int jobs);

// The index of the best functional result (highest score, the earliest on ties); -1: none.
int bestFunctional(const std::vector<FloatingHandResult>& results);
// The index of the functional result whose motion lies nearest to `around` (translation of the
// pivot in m plus rotation in rad times `metres_per_radian`); -1: none. Why: the floating hand
// knows no arm, and the canonical motion was designed where the robot's arms reach; the
// functional grasp nearest to it keeps that.
int nearestFunctional(const std::vector<FloatingHandResult>& results, const std::vector<GraspMotion>& motions,
                      const GraspMotion& around, const Eigen::Vector3d& pivot, double metres_per_radian = 0.1);

}  // namespace dualpick::sim
