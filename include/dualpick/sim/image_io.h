// PNG output (and input, for round trips and captured backgrounds) of RGB and depth images.
// Free functions on caller-owned values; thread-safe for distinct paths.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dualpick/robot/rgbd_frame.h"

namespace dualpick::sim {

// All writers write `path + ".tmp"` and rename it onto `path` only when the whole file has been
// written, so a failed write never destroys an existing file. They throw std::runtime_error
// naming the path when the file cannot be written and std::invalid_argument when the buffer
// size does not match width x height.

// 8-bit RGB, row-major, row 0 at the top, 3 bytes a pixel.
void writePngRgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);
// 16-bit grey in millimetres (rounded; 0 = invalid; depths beyond 65.535 m saturate).
void writePngDepth16(const std::string& path, int width, int height, const std::vector<float>& depth_m);
void writePngDepth16(const std::string& path, const robot::RgbdFrame& frame);
// Colour beside colourised depth, one PNG of (2 width) x height. frame.rgb may be empty (grey).
void writePngSideBySide(const std::string& path, const robot::RgbdFrame& frame);

// A turbo-like colour map for people: near = blue ... far = red over [min_m, max_m];
// invalid (0, non-finite) pixels are black. Returns 3 bytes a pixel.
std::vector<std::uint8_t> colourizeDepth(const std::vector<float>& depth_m, double min_m, double max_m);

// Readers (8-bit RGB/RGBA/grey PNG -> RGB; 16-bit grey PNG -> metres). Throw std::runtime_error
// naming the path when it is missing, not a PNG, or of another format.
std::vector<std::uint8_t> readPngRgb(const std::string& path, int& width, int& height);
std::vector<float> readPngDepth16(const std::string& path, int& width, int& height);

}  // namespace dualpick::sim
