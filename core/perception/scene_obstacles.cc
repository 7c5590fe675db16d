#include "dualpick/core/perception/scene_obstacles.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace dualpick::perception {

Eigen::MatrixXd sceneObstacles(const LabelImage& labels, const ObjectMask& target, const robot::RgbdFrame& frame,
                               const Eigen::MatrixXd& object, double support_height, const SceneObstacleOptions& o) {
  const int W = frame.intrinsics.width, H = frame.intrinsics.height;
  const size_t n = static_cast<size_t>(std::max(0, W)) * static_cast<size_t>(std::max(0, H));
  if (labels.width != W || labels.height != H || labels.labels.size() != n || frame.depth.size() != n ||
      (!target.region.empty() && target.region.size() != n))
    throw std::invalid_argument("scene obstacles: labels " + std::to_string(labels.width) + "x" +
                                std::to_string(labels.height) + ", target mask and frame " + std::to_string(W) + "x" +
                                std::to_string(H) + " differ in size");
  if (object.rows() == 0 || object.cols() != 3) return Eigen::MatrixXd(0, 3);
  const Eigen::Vector2d centre = object.leftCols(2).colwise().mean().transpose();
  const double floor_z = std::isfinite(support_height) ? support_height + o.min_height : object.col(2).minCoeff();

  pcl::PointCloud<pcl::PointXYZ>::Ptr own(new pcl::PointCloud<pcl::PointXYZ>);
  for (Eigen::Index i = 0; i < object.rows(); ++i)
    own->push_back(pcl::PointXYZ(static_cast<float>(object(i, 0)), static_cast<float>(object(i, 1)),
                                 static_cast<float>(object(i, 2))));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(own);
  std::vector<int> index(1);
  std::vector<float> sq(1);
  const double clear_sq = o.object_clearance * o.object_clearance;

  std::map<std::tuple<long, long, long>, int> voxels;  // ordered: a deterministic output
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u);
      if (labels.labels[i] == kBackgroundLabel || (!target.region.empty() && target.region[i])) continue;
      const float z = frame.depth[i];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      const Eigen::Vector3d p = frame.T_base_camera * frame.intrinsics.backProject(u, v, z);
      if (p.z() < floor_z || (p.head<2>() - centre).norm() > o.max_distance) continue;
      const std::tuple<long, long, long> key{std::lround(std::floor(p.x() / o.voxel)), std::lround(std::floor(p.y() / o.voxel)),
                                             std::lround(std::floor(p.z() / o.voxel))};
      const pcl::PointXYZ q(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      if (tree.nearestKSearch(q, 1, index, sq) == 1 && sq[0] < clear_sq) continue;
      ++voxels[key];
    }
  }
  std::vector<Eigen::Vector3d> out;
  for (const auto& [key, count] : voxels)
    if (count >= o.min_voxel_pixels)
      out.push_back((Eigen::Vector3d(std::get<0>(key), std::get<1>(key), std::get<2>(key)) + Eigen::Vector3d::Constant(0.5)) *
                    o.voxel);
  Eigen::MatrixXd points(static_cast<Eigen::Index>(out.size()), 3);
  for (size_t k = 0; k < out.size(); ++k) points.row(static_cast<Eigen::Index>(k)) = out[k].transpose();
  return points;
}

}  // namespace dualpick::perception
