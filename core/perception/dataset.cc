#include "dualpick/core/perception/dataset.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace dualpick::perception {
namespace {

std::string stem(const std::string& dir, int index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", index);
  return (std::filesystem::path(dir) / buf).string();
}

void write(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write '" + path + "'");
}

cv::Mat read(const std::string& path, int flags, int type, int width, int height) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error("cannot read image '" + path + "'");
  if (m.type() != type || m.cols != width || m.rows != height)
    throw std::runtime_error("image '" + path + "' is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                             " of type " + std::to_string(m.type()) + ", expected " + std::to_string(width) + "x" +
                             std::to_string(height) + " of type " + std::to_string(type));
  return m;
}

nlohmann::json pose(const Eigen::Isometry3d& T) {
  std::vector<double> v(T.matrix().data(), T.matrix().data() + 16);  // column-major 4x4
  return v;
}

Eigen::Isometry3d pose(const nlohmann::json& j) {
  const std::vector<double> v = j.get<std::vector<double>>();
  if (v.size() != 16) throw std::runtime_error("a pose needs 16 values");
  Eigen::Isometry3d T;
  T.matrix() = Eigen::Map<const Eigen::Matrix4d>(v.data());
  return T;
}

}  // namespace

void saveLabelledFrame(const LabelledFrame& s, const std::string& dir, int index) {
  const robot::RgbdFrame& f = s.frame;
  const int W = f.intrinsics.width, H = f.intrinsics.height;
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(H);
  if (W <= 0 || H <= 0 || f.rgb.size() != 3 * n || f.depth.size() != n || s.labels.width != W ||
      s.labels.height != H || s.labels.labels.size() != n)
    throw std::invalid_argument("saveLabelledFrame: frame " + std::to_string(index) + " has inconsistent sizes");
  const std::string base = stem(dir, index);
  cv::Mat bgr(H, W, CV_8UC3);
  for (size_t i = 0; i < n; ++i) {
    bgr.data[3 * i] = f.rgb[3 * i + 2];
    bgr.data[3 * i + 1] = f.rgb[3 * i + 1];
    bgr.data[3 * i + 2] = f.rgb[3 * i];
  }
  write(base + "_rgb.png", bgr);
  cv::Mat depth(H, W, CV_16UC1);
  for (size_t i = 0; i < n; ++i) {
    const float z = f.depth[i];
    depth.at<std::uint16_t>(static_cast<int>(i)) =
        z > 0.0f && std::isfinite(z) ? static_cast<std::uint16_t>(std::min(65535.0f, std::round(z * 1000.0f))) : 0;
  }
  write(base + "_depth.png", depth);
  cv::Mat labels(H, W, CV_8UC1, const_cast<std::uint8_t*>(s.labels.labels.data()));
  write(base + "_label.png", labels);

  const robot::CameraIntrinsics& in = f.intrinsics;
  nlohmann::json j;
  j["stamp"] = f.stamp;
  j["intrinsics"] = {{"width", in.width},   {"height", in.height},       {"fx", in.fx},
                     {"fy", in.fy},         {"cx", in.cx},               {"cy", in.cy},
                     {"min_depth", in.min_depth}, {"max_depth", in.max_depth}};
  j["T_base_camera"] = pose(f.T_base_camera);
  j["truth"] = {{"category", s.truth.category},
                {"instance", s.truth.instance},
                {"T_base_object", pose(s.truth.T_base_object)},
                {"distractors", s.truth.distractors},
                {"seed", s.truth.seed}};
  j["classes"] = classNames();
  const std::string path = base + ".json";
  std::ofstream out(path);
  out << j.dump(1) << "\n";
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

LabelledFrame loadLabelledFrame(const std::string& dir, int index) {
  const std::string base = stem(dir, index);
  const std::string path = base + ".json";
  LabelledFrame s;
  robot::CameraIntrinsics& in = s.frame.intrinsics;
  try {
    std::ifstream file(path);
    if (!file) throw std::runtime_error("cannot open it");
    const nlohmann::json j = nlohmann::json::parse(file);
    const nlohmann::json& i = j.at("intrinsics");
    in.width = i.at("width").get<int>();
    in.height = i.at("height").get<int>();
    in.fx = i.at("fx").get<double>();
    in.fy = i.at("fy").get<double>();
    in.cx = i.at("cx").get<double>();
    in.cy = i.at("cy").get<double>();
    in.min_depth = i.at("min_depth").get<double>();
    in.max_depth = i.at("max_depth").get<double>();
    s.frame.stamp = j.at("stamp").get<double>();
    s.frame.T_base_camera = pose(j.at("T_base_camera"));
    const nlohmann::json& t = j.at("truth");
    s.truth.category = t.at("category").get<std::string>();
    s.truth.instance = t.at("instance").get<std::string>();
    s.truth.T_base_object = pose(t.at("T_base_object"));
    s.truth.distractors = t.at("distractors").get<int>();
    s.truth.seed = t.at("seed").get<unsigned long long>();
    if (j.at("classes").get<std::vector<std::string>>() != classNames())
      throw std::runtime_error("its classes differ from this build's");
    if (in.width <= 0 || in.height <= 0) throw std::runtime_error("non-positive image size");
  } catch (const std::exception& e) {
    throw std::runtime_error("labelled frame '" + path + "': " + e.what());
  }
  const int W = in.width, H = in.height;
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(H);
  const cv::Mat bgr = read(base + "_rgb.png", cv::IMREAD_COLOR, CV_8UC3, W, H);
  s.frame.rgb.resize(3 * n);
  for (size_t i = 0; i < n; ++i) {
    s.frame.rgb[3 * i] = bgr.data[3 * i + 2];
    s.frame.rgb[3 * i + 1] = bgr.data[3 * i + 1];
    s.frame.rgb[3 * i + 2] = bgr.data[3 * i];
  }
  const cv::Mat depth = read(base + "_depth.png", cv::IMREAD_UNCHANGED, CV_16UC1, W, H);
  s.frame.depth.resize(n);
  for (size_t i = 0; i < n; ++i) s.frame.depth[i] = 0.001f * depth.at<std::uint16_t>(static_cast<int>(i));
  const cv::Mat labels = read(base + "_label.png", cv::IMREAD_UNCHANGED, CV_8UC1, W, H);
  s.labels.width = W;
  s.labels.height = H;
  s.labels.labels.assign(labels.data, labels.data + n);
  for (std::uint8_t l : s.labels.labels)
    if (l >= classNames().size())
      throw std::runtime_error("labelled frame '" + base + "_label.png': label " + std::to_string(l) + " is no class");
  return s;
}

std::vector<int> listLabelledFrames(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw std::runtime_error("'" + dir + "' is not a directory");
  std::vector<int> indices;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() == 11 && name.substr(6) == ".json" &&
        std::all_of(name.begin(), name.begin() + 6, [](char c) { return c >= '0' && c <= '9'; }))
      indices.push_back(std::stoi(name.substr(0, 6)));
  }
  std::sort(indices.begin(), indices.end());
  return indices;
}

}  // namespace dualpick::perception
