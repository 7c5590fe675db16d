// The learned detector: the RefineNet-style segmenter labels the frame, the dominant object of
// the category is kept (contours, eroded at depth edges), its cloud filtered (voxel grid,
// statistical outliers) and its pose estimated (translation from the points and the table round
// them, yaw from their principal axis and the category's asymmetry); the other objects' points
// become the arms' obstacles.
#include <chrono>
#include <stdexcept>

#include "dualpick/core/perception/dominant_object.h"
#include "dualpick/core/perception/object_cloud.h"
#include "dualpick/core/perception/pose_estimation.h"
#include "dualpick/core/perception/scene_obstacles.h"
#include "dualpick/core/perception/segmenter.h"
#include "dualpick/core/pipeline/object_detector.h"

namespace dualpick::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

class NetworkDetector final : public ObjectDetector {
 public:
  explicit NetworkDetector(const DetectorOptions& o) : options_(o), segmenter_(perception::Segmenter::load(o.weights)) {}

  Detection detect(const robot::RgbdFrame& frame, const std::string& category) override {
    Detection d;
    const perception::SegmentationResult s = segmenter_.segment(frame);
    d.segmentation_s = s.seconds;
    if (!s.ok()) {
      d.reason = "segmentation: " + s.reason;
      return d;
    }
    const Clock::time_point t1 = Clock::now();
    const perception::ObjectMask mask = perception::findDominantObject(s.labels, frame, category);
    if (!mask.ok()) {
      d.status = DetectionStatus::kNoObject;
      d.reason = "dominant object: " + mask.reason;
      d.cloud_s = since(t1);
      return d;
    }
    const perception::ObjectCloudResult cloud = perception::objectCloud(frame, mask);
    d.cloud_s = since(t1);
    if (!cloud.ok()) {
      d.status = cloud.status == perception::ObjectCloudStatus::kBadInput ? DetectionStatus::kInvalidInput
                                                                            : DetectionStatus::kNoObject;
      d.reason = "object cloud: " + cloud.reason;
      return d;
    }
    d.points_base = cloud.points_base;
    d.depthless_pixels = cloud.depthless_pixels;
    d.obstacle_points_base = perception::sceneObstacles(s.labels, mask, frame, d.points_base, cloud.support_height,
                                                        options_.obstacles);
    const Clock::time_point t2 = Clock::now();
    perception::PoseEstimationOptions po;
    po.camera_base = frame.T_base_camera.translation();
    po.support_height = cloud.support_height;
    const perception::PoseEstimate pose = perception::estimatePose(d.points_base, category, po);
    d.pose_s = since(t2);
    if (!pose.ok()) {
      d.status = DetectionStatus::kNoObject;
      d.reason = "pose: " + pose.reason;
      return d;
    }
    d.T_base_object = pose.T_base_object;
    d.status = DetectionStatus::kDetected;
    return d;
  }

 private:
  DetectorOptions options_;
  perception::Segmenter segmenter_;
};

}  // namespace

std::unique_ptr<ObjectDetector> makeNetworkDetector(const DetectorOptions& options) {
  if (options.weights.empty()) throw std::runtime_error("network detector: no weights file (pick.weights)");
  return std::make_unique<NetworkDetector>(options);
}

}  // namespace dualpick::pipeline
