#include "dualpick/core/kinematics/dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/kinematics/robot_model.h"
#include "test_robots.h"

namespace dualpick::kinematics {
namespace {

constexpr double kClosedFormTol = 1e-10;  // [N m] closed-form pendulum / slider
constexpr double kFdStep = 1e-5;          // central-difference step of V(q)
constexpr double kGradientFdTol = 1e-6;   // [N m] tau vs dV/dq by central differences
constexpr double kMassTol = 1e-12;        // [kg]
constexpr double kComTol = 1e-12;         // [m]
constexpr int kRandomConfigurations = 200;
constexpr unsigned kSeed = 7;
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);



// A point mass `m` on a massless rod of length `l`, swinging about y; at q = 0 it hangs along -z.
std::string pendulumUrdf(double m, double l) {
  return R"(<robot name="pendulum"><link name="world"/>
    <link name="bob"><inertial><origin xyz="0 0 )" + std::to_string(-l) + R"("/><mass value=")" +
         std::to_string(m) + R"("/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
    <joint name="swing" type="continuous"><parent link="world"/><child link="bob"/><axis xyz="0 1 0"/></joint>
    </robot>)";
}


// V(q) = -sum_i m_i g . com_i(q), from forward kinematics only.
double potentialEnergy(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::Vector3d& gravity) {
  const auto T = linkPoses(model, q);
  double V = 0.0;
  for (size_t i = 0; i < model.links().size(); ++i)
    if (const auto& inertial = model.links()[i].inertial)
      V -= inertial->mass * gravity.dot(T[i] * inertial->com_link);
  return V;
}

TEST(Dynamics, GravityTorquesAreThePotentialGradient) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> g_component(-10.0, 10.0);
  double max_error = 0.0;
  for (int n = 0; n < kRandomConfigurations; ++n) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    // Half the draws use standard gravity, half an arbitrary direction (a tilted base).
    const Eigen::Vector3d g =
        n % 2 == 0 ? kGravity : Eigen::Vector3d(g_component(rng), g_component(rng), g_component(rng));
    const Eigen::VectorXd tau = gravityTorques(model, q, g);
    ASSERT_EQ(tau.size(), model.dof());
    for (int k = 0; k < model.dof(); ++k) {
      Eigen::VectorXd q_plus = q, q_minus = q;
      q_plus[k] += kFdStep;
      q_minus[k] -= kFdStep;
      const double dV = (potentialEnergy(model, q_plus, g) - potentialEnergy(model, q_minus, g)) / (2 * kFdStep);
      const double error = std::abs(tau[k] - dV);
      max_error = std::max(max_error, error);
      EXPECT_LT(error, kGradientFdTol) << "coordinate " << k << " tau " << tau[k] << " dV/dq " << dV;
    }
  }
  std::ostringstream max_error_text;
  max_error_text << std::scientific << max_error;
  RecordProperty("max_gravity_fd_error", max_error_text.str());
}

TEST(Dynamics, SinglePendulumClosedForm) {
  constexpr double m = 1.7, l = 0.45;
  const RobotModel model = RobotModel::fromUrdfString(pendulumUrdf(m, l), "pendulum.urdf");
  for (const double theta : {0.0, 0.3, M_PI / 2, 2.0, -1.1, M_PI}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, theta);
    // com = (-l sin t, 0, -l cos t): holding it needs +m g l sin t about +y.
    EXPECT_NEAR(gravityTorques(model, q)[0], m * 9.81 * l * std::sin(theta), kClosedFormTol) << theta;
    // Gravity along +x pulls the bob to +x: V = -m g_x x_com = m g_x l sin t, so tau = m g_x l cos t.
    EXPECT_NEAR(gravityTorques(model, q, Eigen::Vector3d(3.0, 0, 0))[0], m * 3.0 * l * std::cos(theta),
                kClosedFormTol)
        << theta;
  }
}

TEST(Dynamics, VerticalSliderHoldsItsSubtreeWeight) {
  const RobotModel model = RobotModel::fromUrdfString(R"(
    <robot name="lift"><link name="base"/>
      <link name="carriage"><inertial><mass value="3"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <link name="payload"><inertial><origin xyz="0.4 0 0"/><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <joint name="lift" type="prismatic"><parent link="base"/><child link="carriage"/><axis xyz="0 0 1"/>
        <limit lower="0" upper="1" effort="100" velocity="1"/></joint>
      <joint name="wrist" type="revolute"><parent link="carriage"/><child link="payload"/><axis xyz="0 1 0"/>
        <limit lower="-2" upper="2" effort="100" velocity="1"/></joint>
    </robot>)",
                                                      "lift.urdf");
  const Eigen::VectorXd tau = gravityTorques(model, Eigen::Vector2d(0.5, 0.0));
  EXPECT_NEAR(tau[0], 5.0 * 9.81, kClosedFormTol);  // pushes up with the weight of everything above
  // Payload sticks out along +x; gravity turns it about +y with 0.4 * 2 * 9.81 N m, the actuator opposes it.
  EXPECT_NEAR(tau[1], -0.4 * 2.0 * 9.81, kClosedFormTol);
}

TEST(Dynamics, ZeroGravityGivesZeroTorques) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed + 1);
  for (int n = 0; n < 20; ++n) {
    const Eigen::VectorXd tau = gravityTorques(model, randomConfiguration(model, rng), Eigen::Vector3d::Zero());
    EXPECT_EQ(tau.cwiseAbs().maxCoeff(), 0.0);
  }
  // Standard gravity does load the joints (guards against a trivially zero implementation).
  EXPECT_GT(gravityTorques(model, randomConfiguration(model, rng)).norm(), 1.0);
}

TEST(Dynamics, TotalMassSumsTheInertials) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  EXPECT_NEAR(totalMass(model), 7 + 2.5 + 1.2 + 0.8 + 1.7 + 0.6, kMassTol);
  EXPECT_NEAR(totalMass(RobotModel::fromUrdfString(pendulumUrdf(1.7, 0.45), "pendulum.urdf")), 1.7, kMassTol);
}

TEST(Dynamics, CentreOfMass) {
  const RobotModel pendulum = RobotModel::fromUrdfString(pendulumUrdf(1.7, 0.45), "pendulum.urdf");
  const Eigen::Vector3d com = centreOfMass(pendulum, Eigen::VectorXd::Constant(1, 0.6));
  EXPECT_LT((com - Eigen::Vector3d(-0.45 * std::sin(0.6), 0, -0.45 * std::cos(0.6))).norm(), kComTol);

  // On the tree it is the mass-weighted mean of the link coms from forward kinematics.
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  std::mt19937 rng(kSeed + 2);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const auto T = linkPoses(model, q);
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < T.size(); ++i)
    if (const auto& inertial = model.links()[i].inertial) expected += inertial->mass * (T[i] * inertial->com_link);
  expected /= totalMass(model);
  EXPECT_LT((centreOfMass(model, q) - expected).norm(), kComTol);
}

TEST(Dynamics, ErrorsNameTheProblem) {
  const RobotModel model = RobotModel::fromUrdfString(kTreeUrdf, "tree.urdf");
  EXPECT_THROW(gravityTorques(model, Eigen::VectorXd::Zero(model.dof() + 2)), std::invalid_argument);
  EXPECT_THROW(centreOfMass(model, Eigen::VectorXd::Zero(1)), std::invalid_argument);
  const RobotModel massless = RobotModel::fromUrdfString(
      R"(<robot name="ghost"><link name="base"/><link name="arm"/>
         <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
         </robot>)",
      "ghost.urdf");
  EXPECT_EQ(totalMass(massless), 0.0);
  EXPECT_EQ(gravityTorques(massless, Eigen::VectorXd::Zero(1))[0], 0.0);
  try {
    centreOfMass(massless, Eigen::VectorXd::Zero(1));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ghost"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualpick::kinematics
