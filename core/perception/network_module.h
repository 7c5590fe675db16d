// Internal: the libtorch module of the RefineNet-style network, the input tensor of a frame and
// the Segmenter's implementation (shared by segmenter.cc and segmentation_training.cc).
#pragma once

#include <torch/torch.h>

#include <vector>

#include "dualpick/core/perception/segmenter.h"

namespace dualpick::perception {

// conv3x3 - BN - ReLU - conv3x3 - BN, plus the (projected) input, ReLU: a ResNet basic block.
struct BasicBlockImpl : torch::nn::Module {
  BasicBlockImpl(int in, int out, int stride);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr}, project{nullptr};
  torch::nn::BatchNorm2d bn1{nullptr}, bn2{nullptr}, bn_project{nullptr};
};
TORCH_MODULE(BasicBlock);

// RefineNet's residual conv unit (one conv, for speed): x + conv3x3(relu(x)).
struct ResidualConvUnitImpl : torch::nn::Module {
  explicit ResidualConvUnitImpl(int width);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d conv{nullptr};
};
TORCH_MODULE(ResidualConvUnit);

// Stem at input resolution, four encoder blocks (each /2), refinement from the coarsest level
// up: adapt (1x1) + bilinear upsampling of the coarser level, summed, a residual conv unit;
// the stem level last; a 1x1 linear classifier. Returns logits at input resolution.
struct RefineNetImpl : torch::nn::Module {
  explicit RefineNetImpl(const NetworkConfig& config);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Sequential stem{nullptr};
  std::vector<BasicBlock> blocks;
  std::vector<torch::nn::Conv2d> adapt;
  std::vector<ResidualConvUnit> refine;
  torch::nn::Conv2d stem_adapt{nullptr}, fine_reduce{nullptr}, classifier{nullptr};
  ResidualConvUnit fine_refine{nullptr};
};
TORCH_MODULE(RefineNet);

struct Segmenter::Impl {
  NetworkConfig config;
  RefineNet net{nullptr};
};

// Network input of a frame: [5, h, w] float (downscaled by config.input_downscale; RGB and depth
// normalised, depth-valid fraction). The frame must be consistent (checked by the caller).
torch::Tensor frameInput(const robot::RgbdFrame& frame, const NetworkConfig& config);
// Labels at network resolution: per block the most frequent label, ties to the higher label.
torch::Tensor downscaleLabels(const LabelImage& labels, int factor);
// Network input size of a frame size.
inline int inputSize(int full, int factor) { return full / factor; }
// Empty string when the frame is consistent, else why not.
std::string frameProblem(const robot::RgbdFrame& frame);

}  // namespace dualpick::perception
