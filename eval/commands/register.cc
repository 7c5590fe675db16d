// dualpick register CLOUD: one observed point cloud of an object in, its latent shape, pose,
// reconstructed shape and control poses out (the registration of the pick loop, for users with
// their own sensors and data). The cloud's frame needs an up direction (the supporting plane's
// normal) and, for a partial view, where the camera was; --any-orientation searches every
// axis-aligned frame instead (a whole-object cloud, shape::findFrame).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "commands/auto_frame.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "dualpick/core/objects/categories.h"
#include "dualpick/core/objects/mesh_import.h"
#include "dualpick/core/objects/training_clouds.h"
#include "dualpick/core/perception/pose_estimation.h"
#include "dualpick/core/perception/template_yaw.h"
#include "dualpick/core/pipeline/pick_pipeline.h"
#include "dualpick/core/shape/frame_search.h"
#include "dualpick/core/shape/registration.h"
#include "dualpick/sim/sim_options.h"

namespace dualpick::eval {
namespace {

// "z", "-y" or "a,b,c" (normalised); throws naming --up.
Eigen::Vector3d parseUp(const std::string& text) {
  if (text.size() <= 2 && !text.empty() && (text.back() == 'x' || text.back() == 'y' || text.back() == 'z') &&
      (text.size() == 1 || text[0] == '-')) {
    Eigen::Vector3d v = Eigen::Vector3d::Unit(text.back() - 'x');
    return text[0] == '-' ? -v : v;
  }
  std::stringstream in(text);
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0;
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof() || !v.allFinite() ||
      v.norm() < 1e-9)
    throw std::runtime_error("register: --up '" + text + "': give an axis (x, -y, ...) or a non-zero vector a,b,c");
  return v.normalized();
}

nlohmann::json poseJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  return {{"position", {p.x(), p.y(), p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

// ASCII PLY of points, written to PATH.tmp and renamed.
void writePlyPoints(const std::string& path, const Eigen::MatrixXd& points) {
  {
    std::ofstream out(path + ".tmp", std::ios::binary);
    out << "ply\nformat ascii 1.0\ncomment dualpick register: the reconstructed shape\nelement vertex " << points.rows()
        << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    char line[96];
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n", points(i, 0), points(i, 1), points(i, 2));
      out << line;
    }
    if (!out) throw std::runtime_error("register: cannot write '" + path + "'");
  }
  std::filesystem::rename(path + ".tmp", path);
}

}  // namespace

Runner setupRegister(CLI::App& app) {
  struct Args {
    std::string cloud, category, shape_space, json, ply, up = "z";
    std::vector<double> camera;
    double support_height = std::numeric_limits<double>::quiet_NaN();
    bool whole = false, any_orientation = false;
    std::vector<double> scale_range;
  };
  auto a = std::make_shared<Args>();
  const std::string names = categoryNames();
  app.add_option("cloud", a->cloud, "The object's points: PCD (ascii, binary, binary_compressed) or PLY (its vertices)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--category", a->category, names)->required();
  app.add_option("--shape-space", a->shape_space, "The category's model (default: models/shape_spaces/CATEGORY.json)");
  app.add_option("--json", a->json, "Write the result (latent, pose, control poses) as JSON");
  app.add_option("--ply", a->ply, "Write the reconstructed shape as PLY points, in the cloud's frame");
  auto* up = app.add_option("--up", a->up, "The up direction in the cloud's frame: x, -y, ... or a,b,c (default z)");
  auto* camera = app.add_option("--camera", a->camera, "X Y Z: where the camera was, in the cloud's frame (default: its origin)")
                     ->expected(3);
  auto* support = app.add_option("--support-height", a->support_height,
                                 "Height along --up of the plane the object stands on (default: its lowest points)");
  auto* whole = app.add_flag("--whole", a->whole, "The cloud covers the whole object (fused views, a mesh's samples)");
  app.add_flag("--any-orientation", a->any_orientation,
               "Search every axis-aligned up and forward direction (a whole-object cloud; implies --whole)")
      ->excludes(up)
      ->excludes(camera)
      ->excludes(support)
      ->excludes(whole);
  app.add_option("--scale-range", a->scale_range, "MIN MAX: metres per cloud unit, searched with --any-orientation")
      ->expected(2)
      ->needs("--any-orientation");

  return [a]() {
    const objects::Category& category = objects::category(a->category);  // throws listing the names
    const std::string model_path = shapeSpaceFile(category.name, a->shape_space);
    const shape::ShapeSpaceModel model = shape::loadShapeSpace(model_path);
    const std::vector<Eigen::Vector3d> points = readCloud(a->cloud);
    if (points.size() < 20)
      throw std::runtime_error("register: '" + a->cloud + "' has " + std::to_string(points.size()) +
                               " finite points, at least 20 are needed");
    const Eigen::MatrixXd P = toMatrix(points);

    nlohmann::json out = {{"cloud", a->cloud}, {"category", category.name}, {"shape_space", model_path},
                          {"points", points.size()}};
    // frame: the cloud's frame -> the registration's (z up), applied to the points as s R p.
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    double scale = 1.0;
    Eigen::Isometry3d T_initial = Eigen::Isometry3d::Identity();
    shape::RegistrationOptions options = pipeline::forCategory({}, category.name);
    if (a->any_orientation) {
      shape::FrameSearchOptions fo;
      if (!a->scale_range.empty()) fo.scale_range = {a->scale_range[0], a->scale_range[1]};
      const shape::FrameSearchResult found = shape::findFrame(model, P, fo);
      spdlog::info("{}: {}", a->cloud, describe(found));
      out["frame_search"] = toJson(found);
      if (!found.ok()) throw std::runtime_error("register --any-orientation: '" + a->cloud + "': " + found.reason);
      R = found.best.rotation;
      scale = found.best.scale;
      T_initial.translation() = found.best.offset;  // canonical = s R p - offset
      options.model_weight = shape::wholeObjectRegistration().model_weight;
    } else {
      const Eigen::Vector3d u = parseUp(a->up);
      R = Eigen::Quaterniond::FromTwoVectors(u, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      perception::PoseEstimationOptions po;
      po.camera_base = R * (a->camera.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(a->camera[0], a->camera[1], a->camera[2]));
      po.support_height = a->support_height;
      const Eigen::MatrixXd Pz = P * R.transpose();
      // As the pick loop: principal axes, then the yaw chosen on the category's whole template.
      const perception::PoseEstimate pose = perception::estimatePose(Pz, category.name, po);
      if (!pose.ok()) throw std::runtime_error("register: '" + a->cloud + "': the initial pose: " + pose.reason);
      const perception::TemplateYawResult yaw = perception::fitTemplateYaw(Pz, model.canonical, pose.T_base_object);
      if (!yaw.ok()) throw std::runtime_error("register: '" + a->cloud + "': the template yaw: " + yaw.reason);
      T_initial = yaw.T_base_object;
      // A cloud alone cannot show what the camera saw through (the loop's half-turn check): the
      // pose turned half round is one more start, the lower energy wins.
      for (const double y : std::vector<double>(options.yaw_starts)) options.yaw_starts.push_back(y + M_PI);
      if (a->whole) options.model_weight = shape::wholeObjectRegistration().model_weight;
    }
    const Eigen::MatrixXd Q = scale * P * R.transpose();
    const shape::RegistrationResult r = shape::registerView(model, Q, T_initial, options);
    if (!r.ok()) throw std::runtime_error("register: '" + a->cloud + "': " + r.reason);

    // Back into the cloud's frame and units: p = R^T q / s.
    const auto back = [&](const Eigen::Isometry3d& T) {
      Eigen::Isometry3d B = T;
      B.linear() = R.transpose() * T.linear();
      B.translation() = R.transpose() * T.translation() / scale;
      return B;
    };
    out["status"] = shape::toString(r.status);
    out["iterations"] = r.iterations;
    out["sigma2_m2"] = r.sigma2;
    out["energy"] = r.energy;
    out["seconds"] = r.seconds;
    out["scale_m_per_unit"] = scale;
    out["latent"] = std::vector<double>(r.latent.data(), r.latent.data() + r.latent.size());
    out["grasp_variant"] = r.grasp_variant;
    out["initial_pose"] = poseJson(back(T_initial));
    out["pose"] = poseJson(back(r.T_base_object));
    const shape::ControlPoses& g = r.grasp_base;
    out["control_poses"] = {{"left_pregrasp", poseJson(back(g.left_pregrasp))},
                            {"left_grasp", poseJson(back(g.left_grasp))},
                            {"right_pregrasp", poseJson(back(g.right_pregrasp))},
                            {"right_grasp", poseJson(back(g.right_grasp))}};
    out["frame"] = "the cloud's (poses: object and hand frames in it; positions in its units)";
    const Eigen::Vector3d t = back(r.T_base_object).translation();
    spdlog::info("{}: {} in {} iterations ({:.2f} s), variant {}, object at ({:.3f}, {:.3f}, {:.3f})", a->cloud,
                 shape::toString(r.status), r.iterations, r.seconds, r.grasp_variant, t.x(), t.y(), t.z());
    if (!a->ply.empty()) {
      writePlyPoints(a->ply, (r.shape_base * R) / scale);
      spdlog::info("wrote {} ({} points)", a->ply, r.shape_base.rows());
    }
    if (!a->json.empty()) {
      writeResult(a->json, out);
      spdlog::info("wrote {}", a->json);
    } else {
      std::printf("%s\n", out.dump(2).c_str());
    }
    return 0;
  };
}

}  // namespace dualpick::eval
