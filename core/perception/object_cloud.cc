#include "dualpick/core/perception/object_cloud.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

namespace dualpick::perception {

const char* toString(ObjectCloudStatus status) {
  switch (status) {
    case ObjectCloudStatus::kOk: return "ok";
    case ObjectCloudStatus::kEmptyMask: return "empty_mask";
    case ObjectCloudStatus::kNoValidDepth: return "no_valid_depth";
    case ObjectCloudStatus::kTooFewPoints: return "too_few_points";
    case ObjectCloudStatus::kBadInput: return "bad_input";
  }
  return "unknown";
}

ObjectCloudResult objectCloud(const robot::RgbdFrame& frame, const ObjectMask& mask, const ObjectCloudOptions& o) {
  ObjectCloudResult r;
  const int W = frame.intrinsics.width, H = frame.intrinsics.height;
  const size_t n = static_cast<size_t>(std::max(0, W)) * static_cast<size_t>(std::max(0, H));
  if (!mask.ok() || mask.mask.empty() || mask.pixels == 0) {
    r.status = ObjectCloudStatus::kEmptyMask;
    r.reason = mask.ok() ? "the object mask is empty" : "no object mask: " + mask.reason;
    return r;
  }
  if (mask.width != W || mask.height != H || mask.mask.size() != n || frame.depth.size() != n) {
    r.status = ObjectCloudStatus::kBadInput;
    r.reason = "mask " + std::to_string(mask.width) + "x" + std::to_string(mask.height) + " and frame " +
               std::to_string(W) + "x" + std::to_string(H) + " do not match";
    return r;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr raw(new pcl::PointCloud<pcl::PointXYZ>);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u);
      const float z = frame.depth[i];
      if (!mask.mask[i] || !(z > 0.0f) || !std::isfinite(z)) continue;
      const Eigen::Vector3d p = frame.T_base_camera * frame.intrinsics.backProject(u, v, z);
      raw->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    }
  }
  r.raw_points = static_cast<int>(raw->size());
  if (raw->empty()) {
    r.status = ObjectCloudStatus::kNoValidDepth;
    r.reason = "none of the " + std::to_string(mask.pixels) + " mask pixels has valid depth";
    return r;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr voxels(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(raw);
  const float leaf = static_cast<float>(o.voxel);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*voxels);
  pcl::PointCloud<pcl::PointXYZ> filtered;
  if (static_cast<int>(voxels->size()) > o.outlier_neighbours && o.outlier_neighbours > 0) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(voxels);
    sor.setMeanK(o.outlier_neighbours);
    sor.setStddevMulThresh(o.outlier_stddev);
    sor.filter(filtered);
  } else {
    filtered = *voxels;
  }
  r.points_base.resize(static_cast<Eigen::Index>(filtered.size()), 3);
  for (size_t i = 0; i < filtered.size(); ++i)
    r.points_base.row(static_cast<Eigen::Index>(i)) << filtered[i].x, filtered[i].y, filtered[i].z;
  if (static_cast<int>(filtered.size()) < o.min_points) {
    r.status = ObjectCloudStatus::kTooFewPoints;
    r.reason = std::to_string(filtered.size()) + " points after filtering (" + std::to_string(r.raw_points) +
               " raw), fewer than " + std::to_string(o.min_points);
  }
  return r;
}

}  // namespace dualpick::perception
