// Architecture parameters and input normalisation of the segmentation network: what a weights
// file's header records. Plain values; copy freely.
#pragma once

#include <array>
#include <string>

namespace dualpick::perception {

struct NetworkConfig {
  // Network input: the frame downscaled by this factor (area average); logits are upsampled
  // bilinearly back to the frame size.
  int input_downscale = 2;
  int in_channels = 5;  // R, G, B, depth, depth-valid
  // Stem (input resolution) and the four encoder blocks (each halves the resolution).
  int stem_width = 8;
  std::array<int, 4> block_widths{16, 32, 48, 64};
  int refine_width = 24;  // refinement channels at the four block levels
  int classes = 4;        // = classCount()
  // Input normalisation: (rgb / 255 - mean) / std per channel; depth: (z - depth_mean) / depth_std
  // for valid pixels, 0 for invalid ones (then channel 5 is 0).
  std::array<double, 3> rgb_mean{0.5, 0.5, 0.5};
  std::array<double, 3> rgb_std{0.25, 0.25, 0.25};
  double depth_mean = 1.1;  // m
  double depth_std = 0.4;   // m
};

// The format version of weights files this build reads and writes.
inline constexpr int kSegmentationFormatVersion = 1;

}  // namespace dualpick::perception
