// Training of the segmentation network on labelled frames (pixel-wise cross-entropy, Adam,
// random crops, flips and colour/depth jitter) and the weights file format. Pure functions of
// their inputs and seed apart from timing; libtorch runs on options.threads CPU threads.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dualpick/core/perception/dataset.h"
#include "dualpick/core/perception/segmenter.h"

namespace dualpick::perception {

struct SegmentationTrainOptions {
  int iterations = 3000;
  int batch = 8;
  int crop = 128;            // px of the network input (after downscaling), square crops
  double learning_rate = 3e-3;  // Adam; cosine decay to 5 % over the iterations (or the time limit)
  double weight_decay = 1e-4;
  double object_weight = 3.0;   // cross-entropy weight of the non-background classes
  // Crops centred near the target object, else anywhere: with a larger fraction the network
  // seldom sees the frame's bottom rows and marks the table's front edge and the hands there as
  // drill (bench perception; docs/experiments/segmentation.md).
  double object_crop_fraction = 0.5;
  double colour_jitter = 0.15;  // max relative brightness/contrast change per channel
  double depth_jitter = 0.02;   // m, max global depth offset
  double time_limit_s = 1080.0;  // stop early (18 min) so training stays within 20 minutes
  int threads = 2;
  int log_every = 50;           // iterations between log entries (with validation IoU)
  int validation_frames = 24;   // of the validation set, evaluated at each log entry
  unsigned long long seed = 1;
};

struct TrainLogEntry {
  int iteration = 0;
  double seconds = 0.0;
  double loss = 0.0;  // mean training loss since the previous entry
  std::vector<double> iou;  // validation IoU per class (classNames order); empty when no validation
};

struct SegmentationTrainResult {
  bool ok = true;
  std::string reason;
  int iterations_done = 0;
  double seconds = 0.0;
  std::vector<TrainLogEntry> log;
};

// Trains `segmenter` in place. Progress is called after every iteration (for a bar) with the
// iteration and its loss, and `on_log` at each log entry. ok = false (reason given) when the
// training set is empty or a frame's size does not match the first one.
SegmentationTrainResult trainSegmenter(Segmenter& segmenter, const std::vector<LabelledFrame>& train,
                                       const std::vector<LabelledFrame>& validation,
                                       const SegmentationTrainOptions& options,
                                       const std::function<void(int, double)>& progress = {},
                                       const std::function<void(const TrainLogEntry&)>& on_log = {});

// Writes the weights file: a JSON header line (format, version, architecture, classes,
// normalisation, `provenance`), then the tensors. Throws std::runtime_error naming the file.
void saveSegmenter(const Segmenter& segmenter, const std::string& path, const std::string& provenance = "");

// Mean IoU per class over the frames whose truth has the class (1 when no frame has it).
std::vector<double> evaluateIou(const Segmenter& segmenter, const std::vector<LabelledFrame>& frames);

}  // namespace dualpick::perception
