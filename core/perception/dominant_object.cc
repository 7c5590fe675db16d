#include "dualpick/core/perception/dominant_object.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

namespace dualpick::perception {

const char* toString(ObjectMaskStatus status) {
  switch (status) {
    case ObjectMaskStatus::kOk: return "ok";
    case ObjectMaskStatus::kEmptyLabels: return "empty_labels";
    case ObjectMaskStatus::kNoObject: return "no_object";
    case ObjectMaskStatus::kBadInput: return "bad_input";
  }
  return "unknown";
}

ObjectMask findDominantObject(const LabelImage& labels, const robot::RgbdFrame& frame, const std::string& category,
                              const DominantObjectOptions& options) {
  const std::uint8_t label = labelOf(category);  // throws listing the classes
  ObjectMask out;
  if (labels.width <= 0 || labels.height <= 0 || labels.labels.empty()) {
    out.status = ObjectMaskStatus::kEmptyLabels;
    out.reason = "the label image is empty";
    return out;
  }
  const int W = labels.width, H = labels.height;
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(H);
  if (labels.labels.size() != n || frame.intrinsics.width != W || frame.intrinsics.height != H ||
      frame.depth.size() != n) {
    out.status = ObjectMaskStatus::kBadInput;
    out.reason = "label image " + std::to_string(W) + "x" + std::to_string(H) + " and frame " +
                 std::to_string(frame.intrinsics.width) + "x" + std::to_string(frame.intrinsics.height) +
                 " (depth " + std::to_string(frame.depth.size()) + " pixels) do not match";
    return out;
  }
  out.width = W;
  out.height = H;
  cv::Mat binary(H, W, CV_8UC1);
  for (size_t i = 0; i < n; ++i) binary.data[i] = labels.labels[i] == label ? 1 : 0;

  // Regions of the category; the dominant one by pixel count.
  cv::Mat components, stats, centroids;
  const int count = cv::connectedComponentsWithStats(binary, components, stats, centroids, 8, CV_32S);
  int best = -1, best_area = 0;
  for (int c = 1; c < count; ++c) {
    const int area = stats.at<int>(c, cv::CC_STAT_AREA);
    if (area >= options.min_pixels) ++out.regions;
    if (area > best_area) best = c, best_area = area;
  }
  if (best < 0 || best_area < options.min_pixels) {
    out.status = ObjectMaskStatus::kNoObject;
    out.reason = "no region of '" + category + "' with at least " + std::to_string(options.min_pixels) +
                 " pixels (largest " + std::to_string(best_area) + ")";
    return out;
  }
  cv::Mat region = components == best;  // 255 inside
  out.region_pixels = best_area;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  for (const auto& c : contours) {
    std::vector<std::array<int, 2>> poly;
    for (const auto& p : c) poly.push_back({p.x, p.y});
    out.contour.push_back(std::move(poly));
  }

  // Depth edges (a jump to a neighbour, or invalid depth) inside the region's bounding box.
  cv::Mat edges = cv::Mat::zeros(H, W, CV_8UC1);
  const cv::Rect box(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
                     stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  const int m = options.edge_erosion_px + 1;
  const int u0 = std::max(0, box.x - m), u1 = std::min(W - 1, box.x + box.width + m);
  const int v0 = std::max(0, box.y - m), v1 = std::min(H - 1, box.y + box.height + m);
  auto depth = [&](int u, int v) { return frame.depth[static_cast<size_t>(v) * W + u]; };
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const float z = depth(u, v);
      bool edge = !(z > 0.0f) || !std::isfinite(z);
      if (!edge && u + 1 < W) {
        const float zr = depth(u + 1, v);
        edge = zr > 0.0f && std::abs(zr - z) > options.depth_edge_step;
      }
      if (!edge && v + 1 < H) {
        const float zd = depth(u, v + 1);
        edge = zd > 0.0f && std::abs(zd - z) > options.depth_edge_step;
      }
      if (edge) edges.at<std::uint8_t>(v, u) = 255;
    }
  }
  if (options.edge_erosion_px > 0) {
    const int k = 2 * options.edge_erosion_px + 1;
    cv::dilate(edges, edges, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  out.mask.assign(n, 0);
  out.region.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    out.region[i] = region.data[i] ? 1 : 0;
    if (region.data[i] && !edges.data[i]) {
      out.mask[i] = 1;
      ++out.pixels;
    }
  }
  if (out.pixels == 0) {
    out.status = ObjectMaskStatus::kNoObject;
    out.reason = "the dominant region of '" + category + "' (" + std::to_string(best_area) +
                 " pixels) has no pixel left away from depth edges and invalid depth";
  }
  return out;
}

}  // namespace dualpick::perception
