#include "commands/auto_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "commands/common.h"
#include "dualpick/core/objects/triangle_mesh.h"

namespace dualpick::eval {
namespace {

constexpr int kSurfaceSamples = 4000;
constexpr double kSameFrameAngle = 0.5;  // rad: a frame found this close to the given one agrees

nlohmann::json hypothesisJson(const shape::FrameHypothesis& h) {
  const Eigen::Quaterniond q(h.rotation);
  return {{"up", h.up},
          {"forward", h.forward},
          {"scale", h.scale},
          {"fit_error_m", std::isfinite(h.fit_error) ? nlohmann::json(h.fit_error) : nlohmann::json(nullptr)},
          {"rotation_quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

}  // namespace

MeshFrame findMeshFrame(const std::string& file, const shape::ShapeSpaceModel& model,
                        const std::array<double, 2>& scale_range, unsigned seed) {
  objects::MeshImportOptions raw;  // the file's own axes and units
  raw.centre_on_bottom = false;
  raw.weld_tolerance = 0.0;
  const objects::TriangleMesh mesh = objects::importMesh(file, raw);
  shape::FrameSearchOptions o;
  o.scale_range = scale_range;
  MeshFrame out;
  out.search = shape::findFrame(model, toMatrix(objects::sampleSurface(mesh, kSurfaceSamples, seed)), o);
  if (out.search.status == shape::FrameSearchStatus::kInvalidInput)
    throw std::invalid_argument("mesh '" + file + "': " + out.search.reason);
  out.import.rotation = out.search.best.rotation;
  out.import.scale = out.search.best.scale;
  return out;
}

shape::FrameSearchResult checkGivenFrame(const std::string& file, const shape::ShapeSpaceModel& model,
                                         const objects::MeshImportOptions& given, unsigned seed) {
  const MeshFrame found = findMeshFrame(file, model, {given.scale, given.scale}, seed);
  const shape::FrameSearchResult& r = found.search;
  const Eigen::Matrix3d R = objects::canonicalRotation(given.up_axis, given.forward_axis);
  const Eigen::Matrix3d d = R * r.best.rotation.transpose();
  const double angle = std::acos(std::clamp(0.5 * (d.trace() - 1.0), -1.0, 1.0));
  if (r.ok() && angle > kSameFrameAngle)
    throw std::runtime_error("mesh '" + file + "': up " + given.up_axis + ", forward " + given.forward_axis +
                             " is not the frame the category's shape space finds (" + describe(r) +
                             "): give those axes, use auto_frame (--auto-frame), or turn the check off "
                             "(frame_check: false, --no-frame-check) to import it as given");
  return r;
}

nlohmann::json toJson(const shape::FrameSearchResult& r, int alternatives) {
  nlohmann::json j = hypothesisJson(r.best);
  j["status"] = shape::toString(r.status);
  j["off_axis_angle_rad"] = r.best.off_axis_angle;
  j["axis_aligned"] = r.best.axis_aligned;
  if (!r.reason.empty()) j["reason"] = r.reason;
  j["confidence"] = r.confidence;
  j["alternative_fit_error_m"] = std::isfinite(r.alternative_fit_error) ? nlohmann::json(r.alternative_fit_error) : nlohmann::json(nullptr);
  j["seconds"] = r.seconds;
  nlohmann::json coarse = nlohmann::json::array();
  for (int k = 0; k < alternatives && k < static_cast<int>(r.coarse.size()); ++k) coarse.push_back(hypothesisJson(r.coarse[k]));
  j["coarse_best"] = coarse;
  return j;
}

std::string describe(const shape::FrameSearchResult& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "up %s, forward %s, scale %.5g, fit %.1f mm (next other frame %.1f mm), confidence %.3f, %.3f rad off "
                "the axes (%s), %.1f s",
                r.best.up.c_str(), r.best.forward.c_str(), r.best.scale, 1e3 * r.best.fit_error,
                1e3 * r.alternative_fit_error, r.confidence, r.best.off_axis_angle,
                r.best.axis_aligned ? "snapped to them" : "kept", r.seconds);
  return buf;
}

}  // namespace dualpick::eval
