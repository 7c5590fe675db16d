// The Kinect topics as RosRobot receives them (colour, depth, camera info) decoded into a frame.
// A frame that decodes has its buffers sized to the camera info and its depths valid or 0.
#include <cstdlib>

#include "dualpick/hardware/ros_messages.h"
#include "fuzz_input.h"

namespace {

const char* const kEncodings[] = {"rgb8", "bgr8", "16UC1", "32FC1", "mono8", "rgba8"};

uint32_t side(dualpick::fuzz::ByteReader& in) {
  // Mostly small sizes (so buffers can fit), sometimes any 32-bit value.
  return in.below(4) == 0 ? in.take<uint32_t>() : in.below(9);
}

sensor_msgs::Image image(dualpick::fuzz::ByteReader& in, uint32_t width, uint32_t height) {
  sensor_msgs::Image img;
  const bool same = in.below(4) != 0;  // mostly the camera info's size
  img.width = same ? width : side(in);
  img.height = same ? height : side(in);
  const uint32_t e = in.below(7);
  img.encoding = e < 6 ? kEncodings[e] : in.text(8);
  img.is_bigendian = in.below(8) == 0;
  const uint32_t bytes = img.encoding == "rgb8" || img.encoding == "bgr8" ? 3 : img.encoding == "16UC1" ? 2 : 4;
  img.step = in.below(4) == 0 ? in.take<uint32_t>() : img.width * bytes + in.below(3);
  img.data = in.bytes(4096);
  return img;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dualpick::fuzz::ByteReader in(data, size);
  sensor_msgs::CameraInfo info;
  info.width = side(in);
  info.height = side(in);
  for (double& k : info.K) k = in.below(2) ? in.take<double>() : 100.0 + in.below(400);
  const sensor_msgs::Image color = image(in, info.width, info.height);
  const sensor_msgs::Image depth = image(in, info.width, info.height);
  const dualpick::hardware::RosCameraOptions camera;
  const auto result = dualpick::hardware::decodeRgbd(color, depth, info, camera);
  if (!result.ok) {
    if (result.reason.empty()) std::abort();
    return 0;
  }
  const auto& f = result.frame;
  const size_t pixels = static_cast<size_t>(info.width) * info.height;
  if (f.rgb.size() != 3 * pixels || f.depth.size() != pixels) std::abort();
  for (float z : f.depth)
    if (!(z == 0.0f || (z >= camera.min_depth && z <= camera.max_depth))) std::abort();
  return 0;
}
