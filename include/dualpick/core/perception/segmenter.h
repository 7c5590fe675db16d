// Segmenter: the trained RefineNet-style network (libtorch, CPU) that labels every pixel of an
// RGB-D frame. Owns its network; segment() is const but libtorch modules are not re-entrant:
// use one Segmenter per thread. Copies share the network (cheap).
#pragma once

#include <memory>
#include <string>

#include "dualpick/core/perception/labels.h"
#include "dualpick/core/perception/segmentation_network.h"
#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::perception {

enum class SegmentationStatus { kOk, kBadFrame };
const char* toString(SegmentationStatus status);

struct SegmentationResult {
  SegmentationStatus status = SegmentationStatus::kOk;
  std::string reason;  // empty when ok
  LabelImage labels;   // frame size; empty unless ok
  double seconds = 0.0;  // network + pre/post-processing
  bool ok() const { return status == SegmentationStatus::kOk; }
};

// libtorch's intra-op CPU threads, process-wide (benchmarks: 1).
void setThreads(int threads);

class Segmenter {
 public:
  // Reads a weights file written by saveSegmenter (segmentation_training.h). Throws
  // std::runtime_error naming the file when it is missing, corrupt, of another format version,
  // or its architecture does not match its tensors.
  static Segmenter load(const std::string& weights_path);
  // A network with freshly initialised weights (tests, training).
  static Segmenter untrained(const NetworkConfig& config, unsigned long long seed);

  // kBadFrame: empty or inconsistent rgb/depth buffers (the reason says which). A frame whose
  // depth is all invalid is still segmented (colour alone), the depth channels being zero.
  SegmentationResult segment(const robot::RgbdFrame& frame) const;

  const NetworkConfig& config() const;
  // The libtorch module (for training); opaque here so that this header needs no torch.
  struct Impl;
  Impl& impl() const { return *impl_; }

 private:
  explicit Segmenter(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace dualpick::perception
