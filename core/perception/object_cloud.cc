#include "dualpick/core/perception/object_cloud.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <map>
#include <vector>

namespace dualpick::perception {

namespace {
std::string metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", m);
  return buf;
}
}  // namespace

double supportHeight(const robot::RgbdFrame& frame, const ObjectMask& mask, const ObjectCloudOptions& o);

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
  int region_pixels = 0;
  if (mask.region.size() == n) {
    for (size_t i = 0; i < n; ++i) {
      if (!mask.region[i]) continue;
      ++region_pixels;
      if (!(frame.depth[i] > 0.0f) || !std::isfinite(frame.depth[i])) r.depthless_pixels.push_back(static_cast<int>(i));
    }
  }
  r.region_without_depth = static_cast<int>(r.depthless_pixels.size());
  // Why a view shows so little: the share of the object's pixels the depth sensor gave nothing for.
  const std::string without_depth =
      region_pixels > 0 ? "; " + std::to_string(r.region_without_depth) + " of the object's " + std::to_string(region_pixels) +
                              " pixels have no depth (nearer than " + metres(frame.intrinsics.min_depth) + " m, or no return)"
                        : "";
  if (raw->empty()) {
    r.status = ObjectCloudStatus::kNoValidDepth;
    r.reason = "none of the " + std::to_string(mask.pixels) + " mask pixels has valid depth" + without_depth;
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
  r.support_height = supportHeight(frame, mask, o);
  if (static_cast<int>(filtered.size()) < o.min_points) {
    r.status = ObjectCloudStatus::kTooFewPoints;
    r.reason = std::to_string(filtered.size()) + " points after filtering (" + std::to_string(r.raw_points) +
               " raw), fewer than " + std::to_string(o.min_points) + without_depth;
  }
  return r;
}

double supportHeight(const robot::RgbdFrame& frame, const ObjectMask& mask, const ObjectCloudOptions& o) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  if (o.support_ring_px <= 0 || mask.region.size() != mask.mask.size() || !(o.up_base.norm() > 0.0)) return none;
  const int W = mask.width, H = mask.height;
  cv::Mat region(H, W, CV_8UC1);
  for (size_t i = 0; i < mask.region.size(); ++i) region.data[i] = mask.region[i] ? 255 : 0;
  cv::Mat grown;
  const int k = 2 * o.support_ring_px + 1;
  cv::dilate(region, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  const Eigen::Vector3d up = o.up_base.normalized();
  std::vector<double> heights;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u);
      const float z = frame.depth[i];
      if (!grown.data[i] || region.data[i] || !(z > 0.0f) || !std::isfinite(z)) continue;
      heights.push_back(up.dot(frame.T_base_camera * frame.intrinsics.backProject(u, v, z)));
    }
  }
  std::map<long, int> bins;
  for (double h : heights) ++bins[static_cast<long>(std::floor(h / o.support_bin))];
  long best = 0;
  int best_count = 0;
  for (const auto& [b, c] : bins) {
    const int around = c + (bins.count(b - 1) ? bins.at(b - 1) : 0) + (bins.count(b + 1) ? bins.at(b + 1) : 0);
    if (around > best_count) best = b, best_count = around;
  }
  if (best_count < o.support_min_points) return none;
  std::vector<double> near;
  for (double h : heights)
    if (std::abs(h - (best + 0.5) * o.support_bin) <= 1.5 * o.support_bin) near.push_back(h);
  std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(near.size() / 2), near.end());
  return near[near.size() / 2];
}

}  // namespace dualpick::perception
