// learnInstance / applyRecord (grasp_learning_run.h).
#include "commands/grasp_learning_run.h"
#include "commands/shape_space_training.h"

#include <spdlog/spdlog.h>

#include <array>
#include <stdexcept>

#include "dualpick/sim/image_io.h"

namespace dualpick::eval {
namespace {

nlohmann::json poseJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", {T.translation().x(), T.translation().y(), T.translation().z()}},
          {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

Eigen::Isometry3d poseFrom(const nlohmann::json& j, const std::string& source) {
  try {
    const auto p = j.at("position"), q = j.at("quaternion");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(), q.at(3).get<double>())
                     .normalized()
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
    return T;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("learning record '" + source + "': bad pose: " + e.what());
  }
}

}  // namespace

shape::GraspFunction designedFunction(const objects::ObjectInstance& o, const objects::HandGrasp& grasp, bool right) {
  if (right && !o.triggers.empty()) return shape::GraspFunction::kTrigger;
  for (const auto& f : o.functional)
    if (f.name == grasp.region) return shape::GraspFunction::kRegion;
  return shape::GraspFunction::kHold;
}

void setFunction(sim::GraspMotion& motion, shape::GraspFunction function, const std::string& region) {
  motion.trigger = function == shape::GraspFunction::kTrigger;
  motion.region = function == shape::GraspFunction::kRegion ? region : "";
}

nlohmann::json learnInstance(const shape::ShapeSpaceModel& model, std::size_t i, const objects::ObjectInstance& o,
                             const shape::CanonicalGrasps& grasps, const LearnOptions& options) {
  const shape::CanonicalVariant& v = grasps.variant(model.grasp_variants[i]);
  const shape::AnchoredGrasp moved = onTrainingInstance(model, i, v.anchored());
  const shape::ControlPoses hands = shape::handPoses(moved);
  nlohmann::json row = {{"instance", o.name}, {"variant", v.name}};
  for (const bool right : {false, true}) {
    const shape::CanonicalHandMotion& h = right ? v.right : v.left;
    sim::GraspMotion around;
    around.T_object_pregrasp = right ? hands.right_pregrasp : hands.left_pregrasp;
    around.T_object_grasp = right ? hands.right_grasp : hands.left_grasp;
    around.posture = h.posture;
    setFunction(around, h.function, h.region);
    const Eigen::Vector3d anchor = (right ? moved.anchors.right_grasp : moved.anchors.left_grasp).translation();
    const Eigen::Vector3d anchor_in_palm = around.T_object_grasp.inverse() * anchor;
    nlohmann::json hand = {{"region", h.region},
                           {"function", shape::toString(h.function)},
                           {"posture", h.posture},
                           {"anchor_in_palm", {anchor_in_palm.x(), anchor_in_palm.y(), anchor_in_palm.z()}},
                           {"transferred_pregrasp", poseJson(around.T_object_pregrasp)},
                           {"transferred_grasp", poseJson(around.T_object_grasp)}};
    std::array<int, sim::kGraspOutcomeCount> n{};
    int best = -1;
    sim::GraspMotion kept = around;
    double sim_s = 0.0;
    std::string transferred = "not run";
    if (right ? options.right : options.left) {
      sim::FloatingHandOptions fo;
      fo.hand = right ? robot::Arm::kRight : robot::Arm::kLeft;
      const auto world = sim::FloatingHandWorld::compile(o, {}, fo);
      const auto motions = sim::sampleMotions(around, anchor, options.sampling, options.seed + 2 * i + (right ? 1 : 0));
      const auto results = sim::executeMotions(world, motions, options.jobs);
      for (const auto& r : results) ++n[static_cast<std::size_t>(r.outcome)], sim_s += r.sim_time;
      transferred = sim::toString(results[0].outcome);
      hand["transferred_reason"] = results[0].reason;
      best = options.select == "score" ? sim::bestFunctional(results)
                                       : sim::nearestFunctional(results, motions, around, anchor);
      if (best >= 0) kept = motions[static_cast<std::size_t>(best)];
      hand["best_score"] = best >= 0 ? results[static_cast<std::size_t>(best)].score() : 0.0;
      if (!options.pictures.empty()) {
        sim::FloatingHand replay(world);
        replay.execute(kept);
        sim::writePngRgb(options.pictures + "/" + o.name + "_" + (right ? "right" : "left") + ".png", 480, 360,
                         replay.render(480, 360));
      }
      spdlog::info("{} {} hand on '{}' ({}): {} sampled, {} collided, {} held, {} functional; transferred: {}{}", o.name,
                   right ? "right" : "left", h.region, shape::toString(h.function), results.size(), n[0], n[3] + n[4],
                   n[4], transferred, best >= 0 ? "; kept sample " + std::to_string(best) : "; none functional");
    }
    hand["sampled"] = n[0] + n[1] + n[2] + n[3] + n[4];
    hand["collided"] = n[0];
    hand["not_lifted"] = n[1];
    hand["slipped"] = n[2];
    hand["held"] = n[3] + n[4];
    hand["functional"] = n[4];
    hand["learned"] = best >= 0;
    hand["best_sample"] = best;
    hand["transferred"] = transferred;
    hand["pregrasp"] = poseJson(kept.T_object_pregrasp);
    hand["grasp"] = poseJson(kept.T_object_grasp);
    hand["sim_s"] = sim_s;
    row[right ? "right" : "left"] = hand;
  }
  return row;
}

void applyRecord(const nlohmann::json& row, objects::ObjectInstance& o, bool learned, const std::string& source) {
  try {
    for (const bool right : {false, true}) {
      const nlohmann::json& h = row.at(right ? "right" : "left");
      objects::HandGrasp& g = right ? o.right : o.left;
      g.T_object_pregrasp = poseFrom(h.at(learned ? "pregrasp" : "transferred_pregrasp"), source);
      g.T_object_grasp = poseFrom(h.at(learned ? "grasp" : "transferred_grasp"), source);
      g.posture = h.at("posture").get<std::string>();
      const auto& p = h.at("anchor_in_palm");
      g.palm_contact = Eigen::Vector3d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("learning record '" + source + "': " + e.what());
  }
}

}  // namespace dualpick::eval
