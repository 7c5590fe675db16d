// The `table1` problem of DESIGN.md (both hands 0.40 m apart in front of the chest, palms
// facing, lifted 0.30 m) and the toy obstacles the planning tests put on its path.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/planning/problem.h"

namespace dualpick::test {

inline planning::DualArmProblem table1Problem(const kinematics::RobotModel& model, bool closure) {
  planning::DualArmProblem p;
  p.model = &model;
  p.start.resize(14);
  p.goal.resize(14);
  p.start << -0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485, 0.0841, 0.6598, 0.0445, 1.7198, -0.5771,
      -0.6331, 1.1797;
  p.goal << -0.9931, -1.3829, 0.5018, -1.9095, -0.3108, 1.2286, -1.0901, -0.7034, 1.9506, 0.8905, 1.8602, 0.3885,
      -0.9870, 1.5166;
  p.fixed_q = model.zeroConfiguration();
  p.closure = closure;
  return p;
}

// Pose of `link` at the planned joints theta (the problem's fixed_q elsewhere).
inline Eigen::Isometry3d palmPose(const planning::DualArmProblem& p, const Eigen::VectorXd& theta,
                                  const std::string& link = "left_hand_palm") {
  const auto& model = *p.model;
  Eigen::VectorXd q = p.fixed_q;
  for (size_t i = 0; i < p.joints.size(); ++i)
    q[model.joints()[model.jointIndex(p.joints[i])].q_index] = theta[static_cast<Eigen::Index>(i)];
  return kinematics::linkPose(model, q, model.linkIndex(link));
}

// Link-origin distance to a sphere, for the left palm only.
class PalmSphere : public planning::ObstacleDistance {
 public:
  PalmSphere(const kinematics::RobotModel& model, Eigen::Vector3d c, double r)
      : palm_(model.linkIndex("left_hand_palm")), c_(std::move(c)), r_(r) {}
  double minDistance(const std::vector<Eigen::Isometry3d>& T) override {
    return std::min(1.0, (T[palm_].translation() - c_).norm() - r_);
  }

 private:
  int palm_;
  Eigen::Vector3d c_;
  double r_;
};

// A horizontal slab the left palm can never pass (infinite in x and y).
class PalmSlab : public planning::ObstacleDistance {
 public:
  PalmSlab(const kinematics::RobotModel& model, double z, double half)
      : palm_(model.linkIndex("left_hand_palm")), z_(z), half_(half) {}
  double minDistance(const std::vector<Eigen::Isometry3d>& T) override {
    return std::min(1.0, std::abs(T[palm_].translation().z() - z_) - half_);
  }

 private:
  int palm_;
  double z_, half_;
};

}  // namespace dualpick::test
