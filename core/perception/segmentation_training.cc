#include "dualpick/core/perception/segmentation_training.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "network_module.h"

namespace dualpick::perception {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr double kFinalLearningRateFraction = 0.05;

struct Prepared {
  torch::Tensor input;   // [5, h, w]
  torch::Tensor labels;  // [h, w] long
  int cx = -1, cy = -1;  // centre of the target's pixels (network resolution); -1: none
};

Prepared prepare(const LabelledFrame& f, const NetworkConfig& c) {
  Prepared p;
  p.input = frameInput(f.frame, c);
  p.labels = downscaleLabels(f.labels, c.input_downscale);
  const torch::Tensor object = (p.labels > 0).logical_and(p.labels < kDistractorLabel).nonzero();
  if (object.size(0) > 0) {
    const torch::Tensor mean = object.to(torch::kFloat32).mean(0);
    p.cy = static_cast<int>(mean[0].item<float>());
    p.cx = static_cast<int>(mean[1].item<float>());
  }
  return p;
}

}  // namespace

SegmentationTrainResult trainSegmenter(Segmenter& segmenter, const std::vector<LabelledFrame>& train,
                                       const std::vector<LabelledFrame>& validation,
                                       const SegmentationTrainOptions& o,
                                       const std::function<void(int, double)>& progress,
                                       const std::function<void(const TrainLogEntry&)>& on_log) {
  SegmentationTrainResult result;
  const auto start = Clock::now();
  if (train.empty()) {
    result.ok = false;
    result.reason = "the training set is empty";
    return result;
  }
  for (size_t i = 0; i < train.size(); ++i) {
    const std::string problem = frameProblem(train[i].frame);
    if (!problem.empty() || train[i].labels.width != train[0].frame.intrinsics.width ||
        train[i].labels.height != train[0].frame.intrinsics.height ||
        train[i].frame.intrinsics.width != train[0].frame.intrinsics.width ||
        train[i].frame.intrinsics.height != train[0].frame.intrinsics.height) {
      result.ok = false;
      result.reason = "training frame " + std::to_string(i) + " is inconsistent" + (problem.empty() ? "" : ": " + problem);
      return result;
    }
  }
  if (o.batch < 1 || o.crop < 16 || o.iterations < 0)
    throw std::invalid_argument("trainSegmenter: batch >= 1, crop >= 16 and iterations >= 0 needed");
  torch::set_num_threads(std::max(1, o.threads));
  torch::manual_seed(o.seed);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);

  Segmenter::Impl& impl = segmenter.impl();
  const NetworkConfig& config = impl.config;
  std::vector<Prepared> data;
  data.reserve(train.size());
  for (const auto& f : train) data.push_back(prepare(f, config));
  const int h = static_cast<int>(data[0].labels.size(0)), w = static_cast<int>(data[0].labels.size(1));
  const int ch = std::min(o.crop, h), cw = std::min(o.crop, w);

  std::vector<float> weights(static_cast<size_t>(config.classes), static_cast<float>(o.object_weight));
  weights[kBackgroundLabel] = 1.0f;
  const torch::Tensor class_weights = torch::tensor(weights);
  RefineNet& net = impl.net;
  net->train();
  torch::optim::Adam optimiser(net->parameters(),
                               torch::optim::AdamOptions(o.learning_rate).weight_decay(o.weight_decay));

  double loss_sum = 0.0;
  int loss_count = 0;
  for (int it = 0; it < o.iterations; ++it) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (elapsed > o.time_limit_s) break;
    // Cosine decay over the iterations or the time limit, whichever runs out first.
    const double progress_fraction =
        std::min(1.0, std::max(static_cast<double>(it) / std::max(1, o.iterations), elapsed / o.time_limit_s));
    const double lr = o.learning_rate * (kFinalLearningRateFraction + (1.0 - kFinalLearningRateFraction) * 0.5 *
                                                                          (1.0 + std::cos(kPi * progress_fraction)));
    for (auto& group : optimiser.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);

    std::vector<torch::Tensor> inputs, targets;
    for (int b = 0; b < o.batch; ++b) {
      const Prepared& p = data[std::uniform_int_distribution<size_t>(0, data.size() - 1)(rng)];
      int x0, y0;
      if (p.cx >= 0 && u(rng) < o.object_crop_fraction) {
        x0 = p.cx - cw / 2 + static_cast<int>((u(rng) - 0.5) * 0.8 * cw);
        y0 = p.cy - ch / 2 + static_cast<int>((u(rng) - 0.5) * 0.8 * ch);
      } else {
        x0 = static_cast<int>(u(rng) * (w - cw + 1));
        y0 = static_cast<int>(u(rng) * (h - ch + 1));
      }
      x0 = std::clamp(x0, 0, w - cw);
      y0 = std::clamp(y0, 0, h - ch);
      torch::Tensor in = p.input.slice(1, y0, y0 + ch).slice(2, x0, x0 + cw).clone();
      torch::Tensor lab = p.labels.slice(0, y0, y0 + ch).slice(1, x0, x0 + cw);
      if (u(rng) < 0.5) {
        in = in.flip({2});
        lab = lab.flip({1});
      }
      // Colour: per-channel gain and offset, one brightness for all (in normalised units).
      const double brightness = (u(rng) - 0.5) * 2.0 * o.colour_jitter / config.rgb_std[0];
      for (int c = 0; c < 3; ++c) {
        const double gain = 1.0 + (u(rng) - 0.5) * 2.0 * o.colour_jitter;
        const double offset = brightness + (u(rng) - 0.5) * o.colour_jitter / config.rgb_std[static_cast<size_t>(c)];
        in[c].mul_(gain).add_(offset);
      }
      const double dz = (u(rng) - 0.5) * 2.0 * o.depth_jitter / config.depth_std;
      in[3].add_(in[4].gt(0.0f).to(torch::kFloat32) * dz);
      inputs.push_back(in);
      targets.push_back(lab.contiguous());
    }
    const torch::Tensor x = torch::stack(inputs), y = torch::stack(targets);
    optimiser.zero_grad();
    const torch::Tensor logits = net->forward(x);
    const torch::Tensor loss = torch::nn::functional::cross_entropy(
        logits, y, torch::nn::functional::CrossEntropyFuncOptions().weight(class_weights));
    loss.backward();
    optimiser.step();
    const double l = loss.item<double>();
    loss_sum += l;
    ++loss_count;
    result.iterations_done = it + 1;
    if (progress) progress(it + 1, l);

    const bool last = it + 1 == o.iterations;
    if (o.log_every > 0 && ((it + 1) % o.log_every == 0 || last)) {
      TrainLogEntry e;
      e.iteration = it + 1;
      e.loss = loss_sum / loss_count;
      loss_sum = 0.0;
      loss_count = 0;
      if (!validation.empty()) {
        const size_t n = std::min(validation.size(), static_cast<size_t>(std::max(0, o.validation_frames)));
        net->eval();
        e.iou = evaluateIou(segmenter, std::vector<LabelledFrame>(validation.begin(), validation.begin() + static_cast<std::ptrdiff_t>(n)));
        net->train();
      }
      e.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      result.log.push_back(e);
      if (on_log) on_log(e);
    }
  }
  net->eval();
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

std::vector<double> evaluateIou(const Segmenter& segmenter, const std::vector<LabelledFrame>& frames) {
  // Per class: mean IoU over the frames whose truth has the class (a frame without the class
  // would score 0 for any stray pixel, which the dominant-object step removes anyway).
  std::vector<double> sum(static_cast<size_t>(classCount()), 0.0);
  std::vector<int> count(static_cast<size_t>(classCount()), 0);
  for (const auto& f : frames) {
    const SegmentationResult r = segmenter.segment(f.frame);
    if (!r.ok()) continue;
    for (int c = 0; c < classCount(); ++c) {
      const auto label = static_cast<std::uint8_t>(c);
      const bool present = std::find(f.labels.labels.begin(), f.labels.labels.end(), label) != f.labels.labels.end();
      if (!present) continue;
      sum[static_cast<size_t>(c)] += classIou(r.labels, f.labels, label);
      ++count[static_cast<size_t>(c)];
    }
  }
  std::vector<double> iou(sum.size(), 0.0);
  for (size_t c = 0; c < sum.size(); ++c) iou[c] = count[c] ? sum[c] / count[c] : 1.0;
  return iou;
}

void saveSegmenter(const Segmenter& segmenter, const std::string& path, const std::string& provenance) {
  const NetworkConfig& c = segmenter.config();
  nlohmann::json j;
  j["format"] = "dualpick-segmentation";
  j["version"] = kSegmentationFormatVersion;
  j["classes"] = classNames();
  j["architecture"] = {{"type", "refinenet-small"},
                       {"input_downscale", c.input_downscale},
                       {"in_channels", c.in_channels},
                       {"stem_width", c.stem_width},
                       {"block_widths", c.block_widths},
                       {"refine_width", c.refine_width},
                       {"classes", c.classes}};
  j["normalisation"] = {{"rgb_mean", c.rgb_mean},
                        {"rgb_std", c.rgb_std},
                        {"depth_mean", c.depth_mean},
                        {"depth_std", c.depth_std},
                        {"input", "R, G, B, depth, depth-valid fraction"}};
  j["provenance"] = provenance;
  std::ostringstream tensors;
  try {
    torch::serialize::OutputArchive archive;
    segmenter.impl().net->save(archive);
    archive.save_to(tensors);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot serialise the network for '" + path + "': " + e.what());
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << j.dump() << "\n" << tensors.str();
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

}  // namespace dualpick::perception
