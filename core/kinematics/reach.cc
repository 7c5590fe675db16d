#include "dualpick/core/kinematics/reach.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dualpick/core/kinematics/forward_kinematics.h"

namespace dualpick::kinematics {

std::vector<ArmReach> reachBounds(const RobotModel& model, const std::vector<std::string>& tip_links,
                                  const ReachBoundOptions& options) {
  if (options.torso_samples < 1)
    throw std::invalid_argument("reachBounds: torso_samples must be >= 1, got " + std::to_string(options.torso_samples));
  std::vector<ArmReach> arms;
  for (const std::string& tip : tip_links) {
    if (!model.hasLink(tip)) throw std::invalid_argument("reachBounds: no link '" + tip + "' in " + model.source());
    const std::vector<int> chain = model.movableChainTo(tip);
    // The arm starts below the torso joint (or at the chain's first joint without one).
    std::size_t first = 0;
    int torso = -1;
    for (std::size_t k = 0; k < chain.size(); ++k)
      if (model.joints()[static_cast<std::size_t>(chain[k])].name == options.torso_joint) {
        torso = chain[k];
        first = k + 1;
      }
    if (first >= chain.size()) throw std::invalid_argument("reachBounds: link '" + tip + "' has no arm joint below the torso");

    ArmReach arm;
    arm.tip_link = tip;
    const Eigen::VectorXd zero = model.zeroConfiguration();
    const std::vector<Eigen::Isometry3d> T = linkPoses(model, zero);
    const auto origin = [&](int j) {
      const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
      return Eigen::Vector3d((T[static_cast<std::size_t>(joint.parent_link)] * joint.T_parent_joint).translation());
    };
    Eigen::Vector3d at = origin(chain[first]);
    for (std::size_t k = first; k < chain.size(); ++k) {
      const Joint& joint = model.joints()[static_cast<std::size_t>(chain[k])];
      const Eigen::Vector3d next = k + 1 < chain.size() ? origin(chain[k + 1]) : T[static_cast<std::size_t>(model.linkIndex(tip))].translation();
      arm.length += (next - at).norm();
      if (joint.type == JointType::kPrismatic) arm.length += std::max(std::abs(joint.lower), std::abs(joint.upper));
      at = next;
    }
    const int shoulder = chain[first];
    if (torso < 0) {
      arm.shoulders.push_back(origin(shoulder));
    } else {
      const Joint& t = model.joints()[static_cast<std::size_t>(torso)];
      for (int s = 0; s < options.torso_samples; ++s) {
        Eigen::VectorXd q = zero;
        const double f = options.torso_samples == 1 ? 0.5 : static_cast<double>(s) / (options.torso_samples - 1);
        q[t.q_index] = t.lower + f * (t.upper - t.lower);
        const std::vector<Eigen::Isometry3d> Tq = linkPoses(model, q);
        const Joint& sj = model.joints()[static_cast<std::size_t>(shoulder)];
        arm.shoulders.push_back((Tq[static_cast<std::size_t>(sj.parent_link)] * sj.T_parent_joint).translation());
      }
    }
    arms.push_back(std::move(arm));
  }
  return arms;
}

double reachShortfall(const ArmReach& arm, const Eigen::Vector3d& point) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& s : arm.shoulders) nearest = std::min(nearest, (point - s).norm());
  return nearest - arm.length;
}

}  // namespace dualpick::kinematics
