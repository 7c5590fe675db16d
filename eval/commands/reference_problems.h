// Configurations the benchmarks share: DESIGN.md's table1 problem (j_arm1_1..7 then j_arm2_1..7)
// and the simulation's home pose in the same order.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {

inline const std::vector<std::string>& armJoints() {
  static const std::vector<std::string> names = {"j_arm1_1", "j_arm1_2", "j_arm1_3", "j_arm1_4", "j_arm1_5",
                                                 "j_arm1_6", "j_arm1_7", "j_arm2_1", "j_arm2_2", "j_arm2_3",
                                                 "j_arm2_4", "j_arm2_5", "j_arm2_6", "j_arm2_7"};
  return names;
}

// Both hands 0.40 m apart in front of the chest, palms facing (start), and 0.30 m higher (goal).
inline Eigen::VectorXd table1Start() {
  Eigen::VectorXd q(14);
  q << -0.1233, -0.8404, 0.2154, -1.7688, 0.6376, 0.8405, -1.4485, 0.0841, 0.6598, 0.0445, 1.7198, -0.5771, -0.6331,
      1.1797;
  return q;
}
inline Eigen::VectorXd table1Goal() {
  Eigen::VectorXd q(14);
  q << -0.9931, -1.3829, 0.5018, -1.9095, -0.3108, 1.2286, -1.0901, -0.7034, 1.9506, 0.8905, 1.8602, 0.3885, -0.9870,
      1.5166;
  return q;
}

// sim::SimOptions::home over armJoints() (joints it does not name are 0).
inline Eigen::VectorXd simHome() {
  const auto home = sim::SimOptions{}.home;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(14);
  for (size_t i = 0; i < armJoints().size(); ++i) {
    const auto it = home.find(armJoints()[i]);
    if (it != home.end()) q[static_cast<Eigen::Index>(i)] = it->second;
  }
  return q;
}

}  // namespace dualpick::eval
