// executeBarLift (bar_lift.h).
#include "commands/bar_lift.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "commands/trial_world.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/sim/mujoco_robot.h"

namespace dualpick::eval {
namespace {

constexpr const char* kBarBody = "bar";

Eigen::Isometry3d bodyPose(const sim::MujocoRobot& robot, int body) {
  const mjData* d = robot.data();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(d->xquat[4 * body], d->xquat[4 * body + 1], d->xquat[4 * body + 2],
                                  d->xquat[4 * body + 3]).toRotationMatrix();
  T.translation() = Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  return T;
}

// The bar's tilt: the largest of its long axis (local y) against the horizontal and its roll
// (local z against the vertical).
double tilt(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d y = T.linear().col(1), z = T.linear().col(2);
  return std::max(std::asin(std::min(1.0, std::abs(y.z()))), std::acos(std::min(1.0, std::abs(z.z()))));
}

// Palm positions at the arm configuration q over problem.joints, in the model's root frame,
// which is the simulation's world (the URDF's root sits at the world origin).
std::pair<Eigen::Vector3d, Eigen::Vector3d> palms(const planning::DualArmProblem& p, const Eigen::VectorXd& q) {
  const kinematics::RobotModel& m = *p.model;
  Eigen::VectorXd full = p.fixed_q.size() == m.dof() ? p.fixed_q : m.zeroConfiguration();
  for (std::size_t i = 0; i < p.joints.size(); ++i)
    full[m.joints()[m.jointIndex(p.joints[i])].q_index] = q[static_cast<Eigen::Index>(i)];
  const auto poses = kinematics::linkPoses(m, full);
  return {poses[m.linkIndex(p.left_hand)].translation(), poses[m.linkIndex(p.right_hand)].translation()};
}

}  // namespace

BarLiftResult executeBarLift(const sim::SimOptions& options, const planning::DualArmProblem& problem,
                             const robot::JointTrajectory& trajectory, const std::string& video_path,
                             const BarLiftOptions& bar) {
  BarLiftResult out;
  // The robot starts at the problem's start: its home, so that the servos hold it from t = 0.
  sim::SimOptions so = options;
  for (std::size_t i = 0; i < problem.joints.size(); ++i) so.home[problem.joints[i]] = problem.start[static_cast<Eigen::Index>(i)];
  const auto [left0, right0] = palms(problem, problem.start);
  const auto [left1, right1] = palms(problem, problem.goal);
  out.hand_lift_m = 0.5 * ((left1 - left0).z() + (right1 - right0).z());
  const Eigen::Vector3d mid = 0.5 * (left0 + right0);
  const double top = std::max(left0.z(), right0.z());
  std::ostringstream body;
  body << "<body name=\"" << kBarBody << "\" pos=\"" << mid.x() << " " << mid.y() << " "
       << top + bar.drop_height + 0.5 * bar.side << "\"><freejoint name=\"bar_free\"/>"
       << "<geom name=\"bar_geom\" type=\"box\" size=\"" << 0.5 * bar.side << " " << 0.5 * bar.length << " "
       << 0.5 * bar.side << "\" mass=\"" << bar.mass << "\" friction=\"1.0 0.02 0.0001\" rgba=\"0.75 0.6 0.3 1\"/></body>";
  sim::MujocoRobot robot(so, body.str());
  const int id = mj_name2id(robot.model(), mjOBJ_BODY, kBarBody);
  if (id < 0) throw std::logic_error("executeBarLift: the bar body is missing from the model");
  std::unique_ptr<TrialVideo> video;
  if (!video_path.empty()) {
    video = std::make_unique<TrialVideo>(robot, video_path, mid);
    video->setLabel("settle");
  }
  const double dt = robot.model()->opt.timestep;
  robot.step(static_cast<int>(std::lround(bar.settle_s / dt)));
  const Eigen::Isometry3d rest = bodyPose(robot, id);
  const double fall = top + bar.drop_height + 0.5 * bar.side - rest.translation().z();
  auto finish = [&](const char* stage, const std::string& reason) {
    out.failed_stage = stage;
    out.reason = reason;
    out.sim_time_s = robot.now();
    if (video) video->finish();
    return out;
  };
  if (fall > bar.drop_height + 0.10 || tilt(rest) > bar.max_rest_tilt)
    return finish("approach", "approach: the bar did not come to rest on the hands (fell " + std::to_string(fall) +
                                  " m, tilt " + std::to_string(tilt(rest)) + " rad)");
  if (video) video->setLabel("lift");
  const robot::ExecutionResult ex = robot.execute(trajectory);
  if (!ex.ok()) return finish("lift", "lift: execution: " + ex.reason);
  if (video) video->setLabel("hold");
  robot.step(static_cast<int>(std::lround(bar.hold_s / dt)));
  const Eigen::Isometry3d end = bodyPose(robot, id);
  out.bar_lift_m = end.translation().z() - rest.translation().z();
  out.tilt_rad = Eigen::AngleAxisd(rest.linear().transpose() * end.linear()).angle();
  if (out.bar_lift_m < bar.min_lift_fraction * out.hand_lift_m)
    return finish("hold", "hold: the bar rose " + std::to_string(out.bar_lift_m) + " m of the hands' " +
                              std::to_string(out.hand_lift_m) + " m");
  if (out.tilt_rad > bar.max_tilt)
    return finish("hold", "hold: the bar turned " + std::to_string(out.tilt_rad) + " rad on the hands");
  out.success = true;
  return finish("", "");
}

}  // namespace dualpick::eval
