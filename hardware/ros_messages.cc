#include "dualpick/hardware/ros_messages.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace dualpick::hardware {

SafetyResult applyJointState(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                             const std::map<std::string, size_t>& index_of, MeasuredJoints& joints) {
  const SafetyResult check = checkStateMessage(msg.name, msg.position, msg.velocity, msg.effort, names);
  if (!check.ok()) return check;
  const auto n = static_cast<Eigen::Index>(names.size());
  if (joints.q.size() != n) joints.q = joints.qd = joints.effort = Eigen::VectorXd::Zero(n);
  for (size_t i = 0; i < msg.name.size(); ++i) {
    const auto it = index_of.find(msg.name[i]);
    if (it == index_of.end()) continue;  // joints the interface does not expose (mimic fingers...)
    const auto k = static_cast<Eigen::Index>(it->second);
    joints.q[k] = msg.position[i];
    joints.qd[k] = msg.velocity.empty() ? 0.0 : msg.velocity[i];
    joints.effort[k] = msg.effort.empty() ? 0.0 : msg.effort[i];
  }
  return check;
}

namespace {

// Whether `img` holds height rows of `step` bytes, each with `width * bytes` bytes of pixels.
// In 64 bits: the message's 32-bit fields multiply beyond 32.
bool fits(const sensor_msgs::Image& img, uint64_t bytes_per_pixel) {
  const uint64_t step = img.step, rows = img.height, width = img.width;
  return step >= bytes_per_pixel * width && img.data.size() >= step * rows;
}

}  // namespace

robot::FrameResult decodeRgbd(const sensor_msgs::Image& color, const sensor_msgs::Image& depth,
                              const sensor_msgs::CameraInfo& info, const RosCameraOptions& cam) {
  robot::FrameResult result;
  auto sizeError = [&](const std::string& topic, const sensor_msgs::Image& img) {
    return "image on '" + topic + "' is " + std::to_string(img.width) + "x" + std::to_string(img.height) + ", '" +
           cam.info_topic + "' says " + std::to_string(info.width) + "x" + std::to_string(info.height);
  };
  // RgbdFrame indexes pixels with int: sizes beyond that are no Kinect.
  constexpr uint32_t kMaxSide = 1u << 15;
  if (info.width == 0 || info.height == 0 || info.width > kMaxSide || info.height > kMaxSide ||
      !(std::isfinite(info.K[0]) && info.K[0] > 0) || !(std::isfinite(info.K[4]) && info.K[4] > 0) ||
      !std::isfinite(info.K[2]) || !std::isfinite(info.K[5])) {
    result.reason = "camera info on '" + cam.info_topic + "' has no valid size or focal length";
    return result;
  }
  if (color.width != info.width || color.height != info.height) {
    result.reason = sizeError(cam.color_topic, color);
    return result;
  }
  if (depth.width != info.width || depth.height != info.height) {
    result.reason = sizeError(cam.depth_topic, depth);
    return result;
  }
  const auto w = static_cast<int>(info.width), h = static_cast<int>(info.height);
  robot::RgbdFrame& f = result.frame;
  f.stamp = depth.header.stamp.toSec();
  f.intrinsics.width = w;
  f.intrinsics.height = h;
  f.intrinsics.fx = info.K[0];
  f.intrinsics.fy = info.K[4];
  f.intrinsics.cx = info.K[2];
  f.intrinsics.cy = info.K[5];
  f.intrinsics.min_depth = cam.min_depth;
  f.intrinsics.max_depth = cam.max_depth;
  const size_t pixels = static_cast<size_t>(w) * static_cast<size_t>(h);

  const bool rgb = color.encoding == "rgb8", bgr = color.encoding == "bgr8";
  if (!(rgb || bgr) || !fits(color, 3)) {
    result.reason = "image on '" + cam.color_topic + "' has encoding '" + color.encoding + "' or a short buffer (rgb8 or bgr8 needed)";
    return result;
  }
  f.rgb.resize(3 * pixels);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const uint8_t* src = &color.data[static_cast<size_t>(v) * color.step + 3 * static_cast<size_t>(u)];
      uint8_t* dst = &f.rgb[3 * (static_cast<size_t>(v) * w + u)];
      dst[0] = src[bgr ? 2 : 0];
      dst[1] = src[1];
      dst[2] = src[bgr ? 0 : 2];
    }
  const bool mm = depth.encoding == "16UC1", metres = depth.encoding == "32FC1";
  const uint32_t bytes = mm ? 2 : 4;
  if (!(mm || metres) || depth.is_bigendian || !fits(depth, bytes)) {
    result.reason = "image on '" + cam.depth_topic + "' has encoding '" + depth.encoding +
                    "', big-endian data or a short buffer (little-endian 16UC1 mm or 32FC1 m needed)";
    return result;
  }
  f.depth.resize(pixels);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const uint8_t* src = &depth.data[static_cast<size_t>(v) * depth.step + bytes * static_cast<size_t>(u)];
      float z;
      if (mm) {
        uint16_t raw;
        std::memcpy(&raw, src, 2);
        z = 0.001f * static_cast<float>(raw);
      } else {
        std::memcpy(&z, src, 4);
      }
      f.depth[static_cast<size_t>(v) * w + u] = std::isfinite(z) && z >= cam.min_depth && z <= cam.max_depth ? z : 0.0f;
    }
  result.ok = true;
  result.reason = "received";
  return result;
}

}  // namespace dualpick::hardware
