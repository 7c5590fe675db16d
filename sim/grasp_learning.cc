// Sampling and parallel execution of grasping motions (grasp_learning.h).
#include "dualpick/sim/grasp_learning.h"

#include <algorithm>
#include <atomic>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

namespace dualpick::sim {

std::vector<GraspMotion> sampleMotions(const GraspMotion& around, const Eigen::Vector3d& pivot,
                                       const GraspSamplingOptions& o, unsigned long long seed) {
  if (o.samples < 1) throw std::invalid_argument("grasp sampling: samples = " + std::to_string(o.samples) + " must be >= 1");
  if (!(o.translation_sigma >= 0) || !(o.max_translation >= 0) || !(o.max_rotation >= 0) || !(o.max_rotation <= M_PI))
    throw std::invalid_argument("grasp sampling: translation_sigma, max_translation >= 0 and max_rotation in [0, pi]");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<GraspMotion> out{around};
  while (static_cast<int>(out.size()) < o.samples) {
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k) t[k] = std::clamp(o.translation_sigma * normal(rng), -o.max_translation, o.max_translation);
    // A uniform random rotation (normalised Gaussian quaternion) kept when within max_rotation:
    // RA-L's distribution, conditioned. Under 0.1 % are kept at 0.2 rad; drawing is cheap.
    Eigen::Quaterniond q;
    do {
      q = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    } while (Eigen::AngleAxisd(q).angle() > o.max_rotation);
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.linear() = q.toRotationMatrix();
    delta.translation() = pivot + t - q * pivot;  // turn about the pivot, then shift
    GraspMotion m = around;
    m.T_object_pregrasp = delta * around.T_object_pregrasp;
    m.T_object_grasp = delta * around.T_object_grasp;
    out.push_back(m);
  }
  return out;
}

std::vector<FloatingHandResult> executeMotions(const std::shared_ptr<const FloatingHandWorld>& world,
                                               const std::vector<GraspMotion>& motions, int jobs) {
  if (jobs < 1) throw std::invalid_argument("executeMotions: jobs = " + std::to_string(jobs) + " must be >= 1");
  std::vector<FloatingHandResult> results(motions.size());
  std::atomic<size_t> next{0};
  std::vector<std::exception_ptr> errors(static_cast<size_t>(jobs));
  const auto work = [&](int w) {
    try {
      FloatingHand hand(world);
      for (size_t k = next++; k < motions.size(); k = next++) results[k] = hand.execute(motions[k]);
    } catch (...) {
      errors[static_cast<size_t>(w)] = std::current_exception();
      next = motions.size();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < jobs; ++w) threads.emplace_back(work, w);
  work(0);
  for (auto& t : threads) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return results;
}

int bestFunctional(const std::vector<FloatingHandResult>& results) {
  int best = -1;
  for (size_t k = 0; k < results.size(); ++k)
    if (results[k].functional && (best < 0 || results[k].score() > results[static_cast<size_t>(best)].score()))
      best = static_cast<int>(k);
  return best;
}

int nearestFunctional(const std::vector<FloatingHandResult>& results, const std::vector<GraspMotion>& motions,
                      const GraspMotion& around, const Eigen::Vector3d& pivot, double metres_per_radian) {
  if (results.size() != motions.size())
    throw std::invalid_argument("nearestFunctional: " + std::to_string(results.size()) + " results for " +
                                std::to_string(motions.size()) + " motions");
  int best = -1;
  double nearest = 0.0;
  for (size_t k = 0; k < results.size(); ++k) {
    if (!results[k].functional) continue;
    const Eigen::Isometry3d delta = motions[k].T_object_grasp * around.T_object_grasp.inverse();
    const double d = (delta * pivot - pivot).norm() + metres_per_radian * Eigen::AngleAxisd(delta.linear()).angle();
    if (best < 0 || d < nearest) best = static_cast<int>(k), nearest = d;
  }
  return best;
}

}  // namespace dualpick::sim
