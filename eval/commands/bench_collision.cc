// dualpick bench collision: the planner's distance query (CollisionChecker::minDistance, capped at
// the obstacle cost's 2 d_safe) against FCL's own broad phase (DynamicAABBTreeCollisionManager of
// the robot's shapes against one of the obstacles) in the same process, on arm configurations
// around the reach from below the table to an object on it. The robot against the obstacles only
// (FCL's managers have no notion of the checker's self pairs); both must report the same distance
// wherever it is below the cap and the pair separated.
#include <fcl/fcl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/reference_problems.h"
#include "dualpick/core/collision/collision_checker.h"
#include "dualpick/core/kinematics/forward_kinematics.h"
#include "dualpick/core/planning/costs.h"

namespace dualpick::eval {
namespace {

constexpr double kAgreement = 1e-4;  // m: FCL's GJK on capsule-box pairs against the checker's closed form

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The scene of the pick loop's reach: the table of sim::SimOptions in the root (world) frame and
// an object on it as the loop sees it, spheres on a can-sized cylinder (PickOptions'
// object_spheres and object_sphere_radius).
struct Scene {
  Eigen::Isometry3d T_table = Eigen::Isometry3d::Identity();
  Eigen::Vector3d table_size = Eigen::Vector3d(0.80, 1.40, 0.04);
  std::vector<Eigen::Vector3d> spheres;
  double sphere_radius = 0.01;

  Scene() {
    T_table.translation() = Eigen::Vector3d(0.95, 0.0, 0.78);
    constexpr int kSpheres = 80;
    for (int k = 0; k < kSpheres; ++k) {
      const double a = 2.0 * M_PI * (k % 10) / 10.0, z = 0.80 + 0.25 * (k / 10) / 7.0;
      spheres.emplace_back(0.80 + 0.08 * std::cos(a), 0.08 * std::sin(a), z);
    }
  }
  collision::Environment environment() const {
    collision::Environment env;
    env.addBox("table_top", T_table, table_size);
    for (std::size_t k = 0; k < spheres.size(); ++k) env.addSphere("object_" + std::to_string(k), spheres[k], sphere_radius);
    return env;
  }
};

// FCL's broad phase over the same shapes: one collision object per robot shape in a dynamic AABB
// tree, refitted per configuration, queried against a tree of the obstacles.
class FclBaseline {
 public:
  FclBaseline(const kinematics::RobotModel& model, const Scene& scene, double cap) : cap_(cap) {
    for (std::size_t l = 0; l < model.links().size(); ++l)
      for (const auto& shape : model.links()[l].collisions) {
        robot_.push_back({l, shape.T_link_shape, std::make_unique<fcl::CollisionObjectd>(collision::fclGeometry(shape))});
        robot_manager_.registerObject(robot_.back().object.get());
      }
    auto box = std::make_shared<fcl::Boxd>(scene.table_size.x(), scene.table_size.y(), scene.table_size.z());
    obstacles_.push_back(std::make_unique<fcl::CollisionObjectd>(box, scene.T_table));
    auto sphere = std::make_shared<fcl::Sphered>(scene.sphere_radius);
    for (const auto& c : scene.spheres) {
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.translation() = c;
      obstacles_.push_back(std::make_unique<fcl::CollisionObjectd>(sphere, T));
    }
    for (auto& o : obstacles_) {
      o->computeAABB();
      obstacle_manager_.registerObject(o.get());
    }
    obstacle_manager_.setup();
    robot_manager_.setup();
  }

  double distance(const std::vector<Eigen::Isometry3d>& T_root_links) {
    for (auto& s : robot_) {
      s.object->setTransform(T_root_links[s.link] * s.T_link_shape);
      s.object->computeAABB();
    }
    robot_manager_.update();
    Query query{cap_};
    robot_manager_.distance(&obstacle_manager_, &query, &FclBaseline::callback);
    return query.best;
  }

 private:
  struct RobotShape {
    std::size_t link;
    Eigen::Isometry3d T_link_shape;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  struct Query {
    double best;
  };
  static bool callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
    auto* q = static_cast<Query*>(data);
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(a, b, request, result);
    q->best = std::min(q->best, result.min_distance);
    dist = q->best;
    return false;
  }

  double cap_;
  std::vector<RobotShape> robot_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacles_;
  fcl::DynamicAABBTreeCollisionManagerd robot_manager_, obstacle_manager_;
};

}  // namespace

Runner setupBenchCollision(CLI::App& app) {
  struct Args {
    int configurations = 2000;
    unsigned seed = 1;
    std::string json, urdf = std::string(DUALPICK_MODELS_DIR) + "/centauro/centauro_upper_body.urdf";
  };
  auto a = std::make_shared<Args>();
  app.add_option("--configurations", a->configurations, "Arm configurations queried")->check(CLI::PositiveNumber);
  app.add_option("--seed", a->seed, "Seed of the configurations");
  app.add_option("--json", a->json, "Write the results as JSON to this file");
  app.add_option("--urdf", a->urdf, "Robot URDF")->check(CLI::ExistingFile);
  return [a]() {
    const auto model = kinematics::RobotModel::fromUrdfFile(a->urdf);
    const Scene scene;
    const double cap = 2.0 * planning::CostOptions{}.d_safe;
    collision::CollisionOptions options;
    options.max_distance = cap;
    options.exclude_within_joints = static_cast<int>(model.joints().size());  // no self pairs: obstacles only
    collision::CollisionChecker ours(model, scene.environment(), options);
    FclBaseline fcl_baseline(model, scene, cap);

    // Along the reach (simHome to table1Start, both arms), each joint spread by 0.3 rad.
    std::mt19937 rng(a->seed);
    std::uniform_real_distribution<double> along(0.0, 1.0);
    std::normal_distribution<double> spread(0.0, 0.3);
    const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
    std::vector<std::vector<Eigen::Isometry3d>> poses;
    for (int n = 0; n < a->configurations; ++n) {
      const double t = along(rng);
      const Eigen::VectorXd arms = (1.0 - t) * simHome() + t * table1Start();
      Eigen::VectorXd q = model.zeroConfiguration();
      for (std::size_t i = 0; i < armJoints().size(); ++i) {
        const int k = model.joints()[static_cast<std::size_t>(model.jointIndex(armJoints()[i]))].q_index;
        q[k] = std::clamp(arms[static_cast<Eigen::Index>(i)] + spread(rng), lower[k], upper[k]);
      }
      model.applyMimic(q);
      poses.push_back(kinematics::linkPoses(model, q));
    }

    std::vector<double> d_ours(poses.size()), d_fcl(poses.size());
    auto t = Clock::now();
    for (std::size_t n = 0; n < poses.size(); ++n) {
      ours.setLinkPoses(poses[n]);
      d_ours[n] = ours.minDistance().distance;
    }
    const double ours_s = since(t);
    t = Clock::now();
    for (std::size_t n = 0; n < poses.size(); ++n) d_fcl[n] = fcl_baseline.distance(poses[n]);
    const double fcl_s = since(t);
    // For scale: the planner's full query, self pairs included.
    collision::CollisionOptions with_self;
    with_self.max_distance = cap;
    collision::CollisionChecker full(model, scene.environment(), with_self);
    t = Clock::now();
    for (const auto& p : poses) {
      full.setLinkPoses(p);
      full.minDistance();
    }
    const double full_s = since(t);

    int compared = 0, agree = 0, near = 0;
    double worst = 0.0;
    for (std::size_t n = 0; n < poses.size(); ++n) {
      const double capped_fcl = std::min(d_fcl[n], cap);
      if (d_ours[n] < cap) ++near;
      if (d_ours[n] <= 0.0 || capped_fcl <= 0.0) continue;  // penetration depths are estimates either way
      ++compared;
      const double e = std::abs(d_ours[n] - capped_fcl);
      worst = std::max(worst, e);
      if (e <= kAgreement) ++agree;
    }
    const double per_ours = ours_s / static_cast<double>(poses.size()), per_fcl = fcl_s / static_cast<double>(poses.size());
    spdlog::info("bench collision: {} configurations around the reach, the table and {} object spheres, cap {} m; "
                 "{} with an obstacle nearer than the cap",
                 poses.size(), scene.spheres.size(), cap, near);
    spdlog::info("CollisionChecker::minDistance: {:.1f} us a query; FCL DynamicAABBTree manager: {:.1f} us; "
                 "ratio FCL / ours = {:.2f}",
                 1e6 * per_ours, 1e6 * per_fcl, per_fcl / per_ours);
    spdlog::info("for scale, the planner's query with the self pairs ({}): {:.1f} us", full.selfPairCount(),
                 1e6 * full_s / static_cast<double>(poses.size()));
    spdlog::info("same distance (within {} m) on {}/{} separated configurations, largest difference {:.2e} m", kAgreement,
                 agree, compared, worst);
    if (!a->json.empty())
      writeResult(a->json, {{"configurations", poses.size()},
                          {"cap_m", cap},
                          {"near", near},
                          {"ours_s_per_query", per_ours},
                          {"fcl_s_per_query", per_fcl},
                          {"with_self_pairs_s_per_query", full_s / static_cast<double>(poses.size())},
                          {"ratio_fcl_over_ours", per_fcl / per_ours},
                          {"compared", compared},
                          {"agree", agree},
                          {"largest_difference_m", worst}});
    return agree == compared ? 0 : 1;
  };
}

}  // namespace dualpick::eval
