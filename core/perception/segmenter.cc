#include "dualpick/core/perception/segmenter.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "network_module.h"

namespace dualpick::perception {

namespace F = torch::nn::functional;

const char* toString(SegmentationStatus status) {
  switch (status) {
    case SegmentationStatus::kOk: return "ok";
    case SegmentationStatus::kBadFrame: return "bad_frame";
  }
  return "unknown";
}

BasicBlockImpl::BasicBlockImpl(int in, int out, int stride) {
  conv1 = register_module("conv1", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).stride(stride).padding(1).bias(false)));
  bn1 = register_module("bn1", torch::nn::BatchNorm2d(out));
  conv2 = register_module("conv2", torch::nn::Conv2d(torch::nn::Conv2dOptions(out, out, 3).padding(1).bias(false)));
  bn2 = register_module("bn2", torch::nn::BatchNorm2d(out));
  if (in != out || stride != 1) {
    project = register_module("project", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1).stride(stride).bias(false)));
    bn_project = register_module("bn_project", torch::nn::BatchNorm2d(out));
  }
}

torch::Tensor BasicBlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = torch::relu(bn1(conv1(x)));
  y = bn2(conv2(y));
  return torch::relu(y + (project ? bn_project(project(x)) : x));
}

ResidualConvUnitImpl::ResidualConvUnitImpl(int width) {
  conv = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(width, width, 3).padding(1)));
}

torch::Tensor ResidualConvUnitImpl::forward(const torch::Tensor& x) { return x + conv(torch::relu(x)); }

RefineNetImpl::RefineNetImpl(const NetworkConfig& c) {
  stem = register_module("stem", torch::nn::Sequential(
                                     torch::nn::Conv2d(torch::nn::Conv2dOptions(c.in_channels, c.stem_width, 3).padding(1).bias(false)),
                                     torch::nn::BatchNorm2d(c.stem_width), torch::nn::ReLU()));
  int in = c.stem_width;
  for (int k = 0; k < 4; ++k) {
    const std::string i = std::to_string(k + 1);
    blocks.push_back(register_module("block" + i, BasicBlock(in, c.block_widths[static_cast<size_t>(k)], 2)));
    adapt.push_back(register_module(
        "adapt" + i, torch::nn::Conv2d(torch::nn::Conv2dOptions(c.block_widths[static_cast<size_t>(k)], c.refine_width, 1))));
    refine.push_back(register_module("refine" + i, ResidualConvUnit(c.refine_width)));
    in = c.block_widths[static_cast<size_t>(k)];
  }
  stem_adapt = register_module("stem_adapt", torch::nn::Conv2d(torch::nn::Conv2dOptions(c.stem_width, c.stem_width, 1)));
  fine_reduce = register_module("fine_reduce", torch::nn::Conv2d(torch::nn::Conv2dOptions(c.refine_width, c.stem_width, 1)));
  fine_refine = register_module("fine_refine", ResidualConvUnit(c.stem_width));
  classifier = register_module("classifier", torch::nn::Conv2d(torch::nn::Conv2dOptions(c.stem_width, c.classes, 1)));
}

namespace {
torch::Tensor upTo(const torch::Tensor& x, const torch::Tensor& like) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .size(std::vector<int64_t>{like.size(2), like.size(3)})
                               .mode(torch::kBilinear)
                               .align_corners(false));
}
}  // namespace

torch::Tensor RefineNetImpl::forward(const torch::Tensor& x) {
  const torch::Tensor s = stem->forward(x);
  std::vector<torch::Tensor> e;
  torch::Tensor h = s;
  for (auto& b : blocks) e.push_back(h = b->forward(h));
  torch::Tensor r = refine[3]->forward(adapt[3]->forward(e[3]));
  for (int k = 2; k >= 0; --k) r = refine[static_cast<size_t>(k)]->forward(adapt[static_cast<size_t>(k)]->forward(e[static_cast<size_t>(k)]) + upTo(r, e[static_cast<size_t>(k)]));
  r = fine_refine->forward(stem_adapt->forward(s) + upTo(fine_reduce->forward(r), s));
  return classifier->forward(torch::relu(r));
}

std::string frameProblem(const robot::RgbdFrame& f) {
  const long long w = f.intrinsics.width, h = f.intrinsics.height;
  if (w <= 0 || h <= 0) return "frame size " + std::to_string(w) + "x" + std::to_string(h) + " is not positive";
  if (static_cast<long long>(f.rgb.size()) != 3 * w * h)
    return "rgb has " + std::to_string(f.rgb.size()) + " bytes, expected " + std::to_string(3 * w * h);
  if (static_cast<long long>(f.depth.size()) != w * h)
    return "depth has " + std::to_string(f.depth.size()) + " pixels, expected " + std::to_string(w * h);
  return {};
}

torch::Tensor frameInput(const robot::RgbdFrame& f, const NetworkConfig& c) {
  const int W = f.intrinsics.width, k = c.input_downscale;
  const int w = inputSize(W, k), h = inputSize(f.intrinsics.height, k);
  torch::Tensor t = torch::zeros({5, h, w}, torch::kFloat32);
  float* p = t.data_ptr<float>();
  const size_t plane = static_cast<size_t>(w) * static_cast<size_t>(h);
  const double inv = 1.0 / (k * k);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double sum[3] = {0, 0, 0}, depth = 0.0;
      int valid = 0;
      for (int dy = 0; dy < k; ++dy) {
        for (int dx = 0; dx < k; ++dx) {
          const size_t i = static_cast<size_t>(y * k + dy) * static_cast<size_t>(W) + static_cast<size_t>(x * k + dx);
          for (int ch = 0; ch < 3; ++ch) sum[ch] += f.rgb[3 * i + static_cast<size_t>(ch)];
          const float z = f.depth[i];
          if (z > 0.0f && std::isfinite(z)) depth += z, ++valid;
        }
      }
      const size_t o = static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x);
      for (int ch = 0; ch < 3; ++ch)
        p[static_cast<size_t>(ch) * plane + o] =
            static_cast<float>((sum[ch] * inv / 255.0 - c.rgb_mean[static_cast<size_t>(ch)]) / c.rgb_std[static_cast<size_t>(ch)]);
      if (valid > 0) {
        p[3 * plane + o] = static_cast<float>((depth / valid - c.depth_mean) / c.depth_std);
        p[4 * plane + o] = static_cast<float>(valid * inv);
      }
    }
  }
  return t;
}

torch::Tensor downscaleLabels(const LabelImage& labels, int k) {
  const int w = inputSize(labels.width, k), h = inputSize(labels.height, k);
  torch::Tensor t = torch::zeros({h, w}, torch::kLong);
  int64_t* p = t.data_ptr<int64_t>();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int count[256] = {0};
      int best = 0;
      for (int dy = 0; dy < k; ++dy)
        for (int dx = 0; dx < k; ++dx) ++count[labels.at(x * k + dx, y * k + dy)];
      for (int l = 1; l < 256; ++l)
        if (count[l] >= count[best]) best = count[l] > 0 ? l : best;
      p[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)] = best;
    }
  }
  return t;
}

void setThreads(int threads) { torch::set_num_threads(std::max(1, threads)); }

Segmenter Segmenter::untrained(const NetworkConfig& config, unsigned long long seed) {
  torch::manual_seed(seed);
  auto impl = std::make_shared<Impl>();
  impl->config = config;
  impl->net = RefineNet(config);
  impl->net->eval();
  return Segmenter(impl);
}

const NetworkConfig& Segmenter::config() const { return impl_->config; }

namespace {

template <typename T, size_t N>
std::array<T, N> fixedArray(const nlohmann::json& j, const char* key) {
  const std::vector<T> v = j.at(key).get<std::vector<T>>();
  if (v.size() != N) throw std::runtime_error(std::string(key) + " needs " + std::to_string(N) + " values");
  std::array<T, N> a{};
  for (size_t i = 0; i < N; ++i) a[i] = v[i];
  return a;
}

}  // namespace

Segmenter Segmenter::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("segmentation weights '" + path + "': cannot open the file");
  std::string header_line;
  if (!std::getline(in, header_line) || header_line.empty() || header_line[0] != '{')
    throw std::runtime_error("segmentation weights '" + path + "': no JSON header line (not a weights file)");
  NetworkConfig c;
  try {
    const nlohmann::json j = nlohmann::json::parse(header_line);
    if (j.at("format").get<std::string>() != "dualpick-segmentation")
      throw std::runtime_error("format is '" + j.at("format").get<std::string>() + "'");
    const int version = j.at("version").get<int>();
    if (version != kSegmentationFormatVersion)
      throw std::runtime_error("format version " + std::to_string(version) + ", this build reads version " +
                               std::to_string(kSegmentationFormatVersion));
    if (j.at("classes").get<std::vector<std::string>>() != classNames())
      throw std::runtime_error("its classes differ from this build's (" + j.at("classes").dump() + ")");
    const nlohmann::json& a = j.at("architecture");
    c.input_downscale = a.at("input_downscale").get<int>();
    c.in_channels = a.at("in_channels").get<int>();
    c.stem_width = a.at("stem_width").get<int>();
    c.block_widths = fixedArray<int, 4>(a, "block_widths");
    c.refine_width = a.at("refine_width").get<int>();
    c.classes = a.at("classes").get<int>();
    const nlohmann::json& n = j.at("normalisation");
    c.rgb_mean = fixedArray<double, 3>(n, "rgb_mean");
    c.rgb_std = fixedArray<double, 3>(n, "rgb_std");
    c.depth_mean = n.at("depth_mean").get<double>();
    c.depth_std = n.at("depth_std").get<double>();
    if (c.input_downscale < 1 || c.in_channels != 5 || c.classes != classCount() || c.stem_width < 1 ||
        c.refine_width < 1)
      throw std::runtime_error("architecture out of range");
  } catch (const std::exception& e) {
    throw std::runtime_error("segmentation weights '" + path + "': bad header: " + e.what());
  }
  Segmenter s = untrained(c, 0);
  try {
    std::stringstream rest;
    rest << in.rdbuf();
    torch::serialize::InputArchive archive;
    archive.load_from(rest);
    s.impl_->net->load(archive);
  } catch (const std::exception& e) {
    std::string what = e.what();
    what = what.substr(0, what.find('\n'));
    throw std::runtime_error("segmentation weights '" + path + "': tensors unreadable or not matching the header: " + what);
  }
  s.impl_->net->eval();
  return s;
}

SegmentationResult Segmenter::segment(const robot::RgbdFrame& frame) const {
  const auto start = std::chrono::steady_clock::now();
  SegmentationResult r;
  const std::string problem = frameProblem(frame);
  if (!problem.empty()) {
    r.status = SegmentationStatus::kBadFrame;
    r.reason = problem;
    return r;
  }
  const int W = frame.intrinsics.width, H = frame.intrinsics.height;
  if (inputSize(W, impl_->config.input_downscale) < 16 || inputSize(H, impl_->config.input_downscale) < 16) {
    r.status = SegmentationStatus::kBadFrame;
    r.reason = "frame " + std::to_string(W) + "x" + std::to_string(H) + " is too small for the network";
    return r;
  }
  torch::InferenceMode guard;
  impl_->net->eval();
  const torch::Tensor logits = impl_->net->forward(frameInput(frame, impl_->config).unsqueeze(0));
  const torch::Tensor full = F::interpolate(
      logits, F::InterpolateFuncOptions().size(std::vector<int64_t>{H, W}).mode(torch::kBilinear).align_corners(false));
  // argmax of the logits = argmax of the pixel-wise softmax
  const torch::Tensor labels = full.argmax(1).squeeze(0).to(torch::kUInt8).contiguous();
  r.labels.width = W;
  r.labels.height = H;
  r.labels.labels.assign(labels.data_ptr<std::uint8_t>(), labels.data_ptr<std::uint8_t>() + static_cast<size_t>(W) * H);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace dualpick::perception
