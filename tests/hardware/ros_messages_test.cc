#include "dualpick/hardware/ros_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace dualpick::hardware {
namespace {

constexpr float kDepthTol = 1e-6f;  // m

class JointStateTest : public ::testing::Test {
 protected:
  const std::vector<std::string> names_ = {"torso_yaw", "j_arm1_1", "j_arm2_1"};
  std::map<std::string, size_t> index_of_ = {{"torso_yaw", 0}, {"j_arm1_1", 1}, {"j_arm2_1", 2}};
};

TEST_F(JointStateTest, AValidMessageFillsTheExposedJointsInAnyOrder) {
  sensor_msgs::JointState msg;
  msg.name = {"j_arm2_1", "finger_mimic", "torso_yaw", "j_arm1_1"};
  msg.position = {0.3, 9.0, 0.1, 0.2};
  msg.effort = {3.0, 0.0, 1.0, 2.0};
  MeasuredJoints joints;
  ASSERT_TRUE(applyJointState(msg, names_, index_of_, joints).ok());
  EXPECT_EQ(joints.q, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(joints.qd, Eigen::Vector3d::Zero());  // no velocities sent
  EXPECT_EQ(joints.effort, Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST_F(JointStateTest, ARejectedMessageLeavesTheStateAsItWas) {
  MeasuredJoints joints;
  joints.q = joints.qd = joints.effort = Eigen::Vector3d(1, 2, 3);
  sensor_msgs::JointState msg;
  msg.name = {"torso_yaw", "j_arm1_1", "j_arm2_1"};
  msg.position = {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0};
  EXPECT_FALSE(applyJointState(msg, names_, index_of_, joints).ok());
  msg.position = {0.0, 0.0};  // one short
  EXPECT_FALSE(applyJointState(msg, names_, index_of_, joints).ok());
  msg.position = {0.0, 0.0, 0.0};
  msg.velocity = {1.0};  // neither empty nor one per name
  EXPECT_FALSE(applyJointState(msg, names_, index_of_, joints).ok());
  EXPECT_EQ(joints.q, Eigen::Vector3d(1, 2, 3));
}

class RgbdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    info_.width = 2;
    info_.height = 1;
    info_.K = {500, 0, 1, 0, 510, 0.5, 0, 0, 1};
    color_.width = depth_.width = 2;
    color_.height = depth_.height = 1;
    color_.encoding = "bgr8";
    color_.step = 6;
    color_.data = {10, 20, 30, 40, 50, 60};
    depth_.encoding = "16UC1";
    depth_.step = 4;
    const uint16_t mm[2] = {1250, 100};  // 1.25 m, and 0.1 m: nearer than the Kinect measures
    depth_.data.resize(4);
    std::memcpy(depth_.data.data(), mm, 4);
  }
  sensor_msgs::CameraInfo info_;
  sensor_msgs::Image color_, depth_;
  RosCameraOptions camera_;
};

TEST_F(RgbdTest, DecodesBgrAndMillimetresIntoTheFrame) {
  const auto r = decodeRgbd(color_, depth_, info_, camera_);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.frame.rgb, (std::vector<uint8_t>{30, 20, 10, 60, 50, 40}));
  ASSERT_EQ(r.frame.depth.size(), 2u);
  EXPECT_NEAR(r.frame.depth[0], 1.25f, kDepthTol);
  EXPECT_EQ(r.frame.depth[1], 0.0f);
  EXPECT_EQ(r.frame.intrinsics.fy, 510);
  EXPECT_EQ(r.frame.intrinsics.cy, 0.5);
}

TEST_F(RgbdTest, MismatchedOrShortImagesAreRefusedNamingTheirTopic) {
  sensor_msgs::Image short_color = color_;
  short_color.data.pop_back();
  auto r = decodeRgbd(short_color, depth_, info_, camera_);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find(camera_.color_topic), std::string::npos) << r.reason;

  sensor_msgs::Image wide_depth = depth_;
  wide_depth.width = 3;
  r = decodeRgbd(color_, wide_depth, info_, camera_);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find(camera_.depth_topic), std::string::npos) << r.reason;

  // Sizes whose products overflow 32 bits must not pass the buffer checks.
  sensor_msgs::CameraInfo huge = info_;
  huge.width = 1u << 31;
  huge.height = 2;
  sensor_msgs::Image c = color_, d = depth_;
  c.width = d.width = huge.width;
  c.height = d.height = 2;
  c.step = 3u << 31;  // wraps to 2^31 in 32 bits
  EXPECT_FALSE(decodeRgbd(c, d, huge, camera_).ok);

  sensor_msgs::CameraInfo no_focal = info_;
  no_focal.K[0] = std::numeric_limits<double>::quiet_NaN();
  r = decodeRgbd(color_, depth_, no_focal, camera_);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find(camera_.info_topic), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace dualpick::hardware
