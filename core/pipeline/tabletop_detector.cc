// The classical detector: the points above the table within its extent, grouped into clusters
// by a voxel flood fill, the largest kept (the dominant object), its pose from the footprint's
// principal axis. No learning; used when no segmentation weights are given and as the baseline
// of the network detector.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <stdexcept>
#include <unordered_map>

#include "dualpick/core/pipeline/object_detector.h"

namespace dualpick::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Key {
  int x, y, z;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    return (static_cast<std::size_t>(k.x) * 73856093u) ^ (static_cast<std::size_t>(k.y) * 19349663u) ^
           (static_cast<std::size_t>(k.z) * 83492791u);
  }
};

class TabletopDetector final : public ObjectDetector {
 public:
  explicit TabletopDetector(DetectorOptions options) : o_(std::move(options)) {
    if (!(o_.voxel > 0.0)) throw std::runtime_error("tabletop detector: voxel must be positive");
    if (!(o_.cluster_gap >= o_.voxel)) throw std::runtime_error("tabletop detector: cluster_gap must be >= voxel");
    if (!(o_.table.max_x > o_.table.min_x) || !(o_.table.max_y > o_.table.min_y))
      throw std::runtime_error("tabletop detector: the table region is empty");
  }

  Detection detect(const robot::RgbdFrame& frame, const std::string&) override {
    Detection d;
    const auto& K = frame.intrinsics;
    if (frame.depth.size() != static_cast<std::size_t>(K.width) * static_cast<std::size_t>(K.height)) {
      d.reason = "frame: depth has " + std::to_string(frame.depth.size()) + " pixels, intrinsics say " +
                 std::to_string(K.width) + " x " + std::to_string(K.height);
      return d;
    }
    // "Segmentation": the pixels whose points lie in the box above the table.
    const Clock::time_point t0 = Clock::now();
    std::vector<Eigen::Vector3d> above;
    int valid = 0;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const float z = frame.depthAt(u, v);
        if (!(z > 0.0f)) continue;
        ++valid;
        const Eigen::Vector3d p = frame.T_base_camera * K.backProject(u + 0.5, v + 0.5, z);
        if (p.z() < o_.table.top_z + o_.clearance || p.z() > o_.table.top_z + o_.max_height) continue;
        if (p.x() < o_.table.min_x || p.x() > o_.table.max_x || p.y() < o_.table.min_y || p.y() > o_.table.max_y)
          continue;
        above.push_back(p);
      }
    d.segmentation_s = since(t0);
    if (valid == 0) {
      d.status = DetectionStatus::kInvalidInput;
      d.reason = "frame: no valid depth pixel";
      return d;
    }
    // Cloud: voxel grid, then the largest cluster of occupied voxels.
    const Clock::time_point t1 = Clock::now();
    std::unordered_map<Key, std::pair<Eigen::Vector3d, int>, KeyHash> voxels;
    for (const auto& p : above) {
      const Key k{static_cast<int>(std::floor(p.x() / o_.voxel)), static_cast<int>(std::floor(p.y() / o_.voxel)),
                  static_cast<int>(std::floor(p.z() / o_.voxel))};
      auto [it, inserted] = voxels.try_emplace(k, Eigen::Vector3d::Zero(), 0);
      it->second.first += p;
      it->second.second += 1;
    }
    // Flood fill over a dense grid of the occupied voxels' bounding box: the neighbourhood of a
    // cluster gap holds (2 reach + 1)^3 cells, too many for hash lookups.
    const int reach = static_cast<int>(std::ceil(o_.cluster_gap / o_.voxel));
    Key lo{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    Key hi{std::numeric_limits<int>::min(), std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
    for (const auto& [key, cell] : voxels) {
      lo = {std::min(lo.x, key.x), std::min(lo.y, key.y), std::min(lo.z, key.z)};
      hi = {std::max(hi.x, key.x), std::max(hi.y, key.y), std::max(hi.z, key.z)};
    }
    const int nx = voxels.empty() ? 0 : hi.x - lo.x + 1, ny = voxels.empty() ? 0 : hi.y - lo.y + 1,
              nz = voxels.empty() ? 0 : hi.z - lo.z + 1;
    auto indexOf = [&](int x, int y, int z) {
      return (static_cast<std::size_t>(z - lo.z) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y - lo.y)) *
                 static_cast<std::size_t>(nx) +
             static_cast<std::size_t>(x - lo.x);
    };
    constexpr int kEmpty = -2, kUnlabelled = -1;
    std::vector<int> grid(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz), kEmpty);
    std::vector<Key> occupied;
    occupied.reserve(voxels.size());
    for (const auto& [key, c] : voxels) occupied.push_back(key);
    std::sort(occupied.begin(), occupied.end(), [](const Key& a, const Key& b) {  // deterministic cluster order
      return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
    });
    for (const Key& k : occupied) grid[indexOf(k.x, k.y, k.z)] = kUnlabelled;
    std::vector<std::vector<Key>> clusters;
    for (const Key& key : occupied) {
      if (grid[indexOf(key.x, key.y, key.z)] != kUnlabelled) continue;
      const int id = static_cast<int>(clusters.size());
      clusters.emplace_back();
      std::vector<Key> stack = {key};
      grid[indexOf(key.x, key.y, key.z)] = id;
      while (!stack.empty()) {
        const Key k = stack.back();
        stack.pop_back();
        clusters[static_cast<std::size_t>(id)].push_back(k);
        for (int z = std::max(lo.z, k.z - reach); z <= std::min(hi.z, k.z + reach); ++z)
          for (int y = std::max(lo.y, k.y - reach); y <= std::min(hi.y, k.y + reach); ++y)
            for (int x = std::max(lo.x, k.x - reach); x <= std::min(hi.x, k.x + reach); ++x) {
              int& g = grid[indexOf(x, y, z)];
              if (g == kUnlabelled) {
                g = id;
                stack.push_back({x, y, z});
              }
            }
      }
    }
    std::size_t best = 0;
    for (std::size_t c = 1; c < clusters.size(); ++c)
      if (clusters[c].size() > clusters[best].size()) best = c;
    if (clusters.empty() || static_cast<int>(clusters[best].size()) < o_.min_points) {
      d.status = DetectionStatus::kNoObject;
      d.reason = "no object above the table (" + std::to_string(above.size()) + " points above it, largest cluster " +
                 std::to_string(clusters.empty() ? 0 : clusters[best].size()) + " voxels, need " +
                 std::to_string(o_.min_points) + ")";
      d.cloud_s = since(t1);
      return d;
    }
    std::vector<Key> keys = clusters[best];
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {  // deterministic order
      return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
    });
    d.points_base.resize(static_cast<Eigen::Index>(keys.size()), 3);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const auto& cell = voxels.at(keys[i]);
      d.points_base.row(static_cast<Eigen::Index>(i)) = (cell.first / cell.second).transpose();
    }
    d.cloud_s = since(t1);
    // Pose: centroid on the table, yaw along the footprint's principal axis.
    const Clock::time_point t2 = Clock::now();
    const Eigen::Vector3d c = d.points_base.colwise().mean().transpose();
    d.T_base_object.translation() = Eigen::Vector3d(c.x(), c.y(), o_.table.top_z);
    d.T_base_object.linear() = Eigen::AngleAxisd(principalYaw(d.points_base), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    d.pose_s = since(t2);
    d.status = DetectionStatus::kDetected;
    return d;
  }

 private:
  DetectorOptions o_;
};

}  // namespace

double principalYaw(const Eigen::MatrixXd& P) {
  if (P.rows() < 2) return 0.0;
  const Eigen::MatrixXd xy = P.leftCols(2).rowwise() - P.leftCols(2).colwise().mean();
  const Eigen::Matrix2d C = xy.transpose() * xy / static_cast<double>(P.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);  // the largest eigenvalue's
  return std::atan2(axis.y(), axis.x());
}

const char* toString(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kDetected: return "detected";
    case DetectionStatus::kNoObject: return "no object";
    case DetectionStatus::kInvalidInput: return "invalid input";
    case DetectionStatus::kModelError: return "model error";
  }
  return "?";
}

std::unique_ptr<ObjectDetector> makeTabletopDetector(const DetectorOptions& options) {
  return std::make_unique<TabletopDetector>(options);
}

}  // namespace dualpick::pipeline
