// freeSpaceViolations (free_space.h): each surface point projected into the depth image.
#include "dualpick/core/perception/free_space.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace dualpick::perception {

namespace {

void checkFrame(const robot::RgbdFrame& frame, const char* who) {
  const robot::CameraIntrinsics& k = frame.intrinsics;
  if (k.width <= 0 || k.height <= 0 || frame.depth.size() != static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height))
    throw std::invalid_argument(std::string(who) + ": the frame has " + std::to_string(frame.depth.size()) +
                                " depth pixels for a " + std::to_string(k.width) + " x " + std::to_string(k.height) + " image");
}

// A point (camera frame) on the pixel whose ray it lies on, and the depth measured there.
struct Seen {
  Eigen::Vector3d p;
  int u = 0, v = 0;
  double depth = 0.0;
};

// nullopt for a point behind the camera, outside the image or on a pixel without depth.
std::optional<Seen> seenAt(const robot::RgbdFrame& frame, const Eigen::Isometry3d& T_camera_base, const Eigen::Vector3d& point_base) {
  const robot::CameraIntrinsics& k = frame.intrinsics;
  Seen s;
  s.p = T_camera_base * point_base;
  if (!(s.p.z() > 0.0)) return std::nullopt;
  const Eigen::Vector2d uv = k.project(s.p);
  // Pixel (u, v) is the ray through (u, v) itself (CameraIntrinsics::backProject).
  s.u = static_cast<int>(std::lround(uv.x()));
  s.v = static_cast<int>(std::lround(uv.y()));
  if (s.u < 0 || s.v < 0 || s.u >= k.width || s.v >= k.height) return std::nullopt;
  const float d = frame.depthAt(s.u, s.v);
  if (!(d > 0.0f)) return std::nullopt;
  s.depth = d;
  return s;
}

// Per depth layer, for every pixel the nearest pixel that does not show the layer empty (OpenCV's
// labelled distance transform: each zero pixel its own label, the label's pixel kept).
class NearestOccupied {
 public:
  NearestOccupied(robot::RgbdFrame frame, FreeSpacePullOptions options)
      : frame_(std::move(frame)), o_(options), T_camera_base_(frame_.T_base_camera.inverse()) {}

  void pull(const Eigen::MatrixXd& points_base, Eigen::MatrixXd& targets_base, std::vector<char>& seen) {
    const robot::CameraIntrinsics& k = frame_.intrinsics;
    for (Eigen::Index i = 0; i < points_base.rows(); ++i) {
      const std::optional<Seen> seen_at = seenAt(frame_, T_camera_base_, points_base.row(i).transpose());
      if (!seen_at || !(seen_at->depth > seen_at->p.z() + o_.margin)) continue;
      const Eigen::Vector3d& p = seen_at->p;
      const int u = seen_at->u, v = seen_at->v;
      const double d = seen_at->depth;
      // (b) along the ray, to where the measured surface no longer shows it empty.
      const double along = d - o_.margin - p.z();
      Eigen::Vector3d target = p * ((d - o_.margin) / p.z());
      double distance = along * p.norm() / p.z();
      // (a) sideways at the same depth.
      const std::array<int, 2>* nearest = nearestAt(p.z(), u, v);
      if (nearest) {
        const Eigen::Vector3d q = k.backProject((*nearest)[0], (*nearest)[1], p.z());
        const double sideways = (q - p).norm();
        if (sideways < distance) {
          distance = sideways;
          target = q;
        }
      }
      if (distance > o_.max_pull) continue;
      targets_base.row(i) = (frame_.T_base_camera * target).transpose();
      seen[static_cast<std::size_t>(i)] = 1;
    }
  }

 private:
  struct Layer {
    cv::Mat labels;                            // CV_32S, the nearest zero pixel's label
    std::vector<std::array<int, 2>> pixel_of;  // label -> (u, v)
  };

  // The pixel nearest (u, v) that does not show depth z empty; nullptr when every pixel does.
  const std::array<int, 2>* nearestAt(double z, int u, int v) {
    const int bin = static_cast<int>(std::floor(z / o_.bin));
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = layers_.find(bin);
    if (it == layers_.end()) it = layers_.emplace(bin, layer((bin + 0.5) * o_.bin)).first;
    const Layer& l = it->second;
    if (l.pixel_of.empty()) return nullptr;
    const int label = l.labels.at<int>(v, u);
    if (label < 0 || static_cast<std::size_t>(label) >= l.pixel_of.size()) return nullptr;
    return &l.pixel_of[static_cast<std::size_t>(label)];
  }

  Layer layer(double z) const {
    const robot::CameraIntrinsics& k = frame_.intrinsics;
    cv::Mat empty(k.height, k.width, CV_8UC1);
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const float d = frame_.depthAt(u, v);
        empty.at<std::uint8_t>(v, u) = (d > 0.0f && d > z + o_.margin) ? 1 : 0;
      }
    Layer l;
    cv::Mat distance;
    if (static_cast<std::size_t>(cv::countNonZero(empty)) == empty.total()) return l;
    cv::distanceTransform(empty, distance, l.labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    double max_label = 0.0;
    cv::minMaxLoc(l.labels, nullptr, &max_label);
    l.pixel_of.assign(static_cast<std::size_t>(max_label) + 1, {0, 0});
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u)
        if (!empty.at<std::uint8_t>(v, u)) l.pixel_of[static_cast<std::size_t>(l.labels.at<int>(v, u))] = {u, v};
    return l;
  }

  robot::RgbdFrame frame_;
  FreeSpacePullOptions o_;
  Eigen::Isometry3d T_camera_base_;
  std::mutex mutex_;
  std::map<int, Layer> layers_;
};

}  // namespace

shape::FreeSpacePull freeSpacePull(const robot::RgbdFrame& frame, const FreeSpacePullOptions& options) {
  checkFrame(frame, "freeSpacePull");
  if (!(options.margin >= 0.0) || !(options.bin > 0.0) || !(options.max_pull > 0.0))
    throw std::invalid_argument("freeSpacePull: options out of range (margin >= 0, bin > 0, max_pull > 0)");
  robot::RgbdFrame depth_only = frame;
  depth_only.rgb.clear();
  auto state = std::make_shared<NearestOccupied>(std::move(depth_only), options);
  shape::FreeSpacePull pull;
  pull.targets = [state](const Eigen::MatrixXd& points_base, Eigen::MatrixXd& targets_base, std::vector<char>& seen) {
    state->pull(points_base, targets_base, seen);
  };
  return pull;
}

shape::UnseenRays unseenRays(const robot::RgbdFrame& frame, const std::vector<int>& pixels,
                             const UnseenRayOptions& options) {
  checkFrame(frame, "unseenRays");
  if (options.max_rays < 1) throw std::invalid_argument("unseenRays: max_rays must be >= 1");
  const robot::CameraIntrinsics& k = frame.intrinsics;
  const long long size = static_cast<long long>(k.width) * k.height;
  for (const int i : pixels)
    if (i < 0 || i >= size)
      throw std::invalid_argument("unseenRays: pixel index " + std::to_string(i) + " outside the " + std::to_string(k.width) +
                                  " x " + std::to_string(k.height) + " image");
  shape::UnseenRays rays;
  rays.origin_base = frame.T_base_camera.translation();
  const std::size_t n = std::min<std::size_t>(pixels.size(), static_cast<std::size_t>(options.max_rays));
  rays.ends_base.resize(static_cast<Eigen::Index>(n), 3);
  for (std::size_t j = 0; j < n; ++j) {
    const int i = pixels[(j * pixels.size()) / n];
    const Eigen::Vector3d end = frame.T_base_camera * k.backProject(i % k.width, i / k.width, k.max_depth);
    rays.ends_base.row(static_cast<Eigen::Index>(j)) = end.transpose();
  }
  return rays;
}

FreeSpaceResult freeSpaceViolations(const Eigen::MatrixXd& surface_base, const robot::RgbdFrame& frame,
                                    const FreeSpaceOptions& options) {
  checkFrame(frame, "freeSpaceViolations");
  FreeSpaceResult r;
  if (surface_base.cols() != 3) return r;
  const Eigen::Isometry3d T_camera_base = frame.T_base_camera.inverse();
  for (Eigen::Index i = 0; i < surface_base.rows(); ++i) {
    const std::optional<Seen> seen_at = seenAt(frame, T_camera_base, surface_base.row(i).transpose());
    if (!seen_at) continue;
    ++r.points;
    if (seen_at->depth > seen_at->p.z() + options.margin) ++r.violations;
  }
  return r;
}

}  // namespace dualpick::perception
