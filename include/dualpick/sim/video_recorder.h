// H.264 MP4 writer that pipes raw RGB frames into an ffmpeg child process. One recorder owns
// one ffmpeg process; use it from one thread. Not copyable.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace dualpick::sim {

class VideoRecorder {
 public:
  // Starts `ffmpeg -y -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -c:v libx264 -pix_fmt yuv420p
  // -movflags +faststart TEMP`, TEMP being a hidden file beside `path` with the same extension;
  // finish() renames it onto `path`, so a failed recording never replaces an existing video.
  // Throws std::invalid_argument for odd or non-positive sizes (yuv420p needs even ones) or
  // fps <= 0, std::runtime_error when ffmpeg is not found on PATH (or at `ffmpeg`, when it
  // contains a '/') or cannot be started. ffmpeg's messages go to TEMP + ".log".
  VideoRecorder(const std::string& path, int width, int height, double fps, const std::string& ffmpeg = "ffmpeg");
  // Abandons an unfinished recording: stops ffmpeg and removes the temporary files.
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  // One frame, row 0 at the top, 3 bytes a pixel. Throws std::invalid_argument for a wrong
  // size and std::runtime_error when ffmpeg has gone away or after finish().
  void addFrame(const std::vector<std::uint8_t>& rgb);
  // Closes the pipe, waits for ffmpeg and moves the video into place. Throws std::runtime_error
  // with ffmpeg's exit code and the end of its log when it failed, or when no frame was added.
  void finish();

  int frames() const { return frames_; }
  const std::string& path() const { return path_; }
  // Whether an ffmpeg executable is found (as the constructor looks for it).
  static bool ffmpegAvailable(const std::string& ffmpeg = "ffmpeg");

 private:
  void abandon();

  std::string path_;
  std::string temp_path_;
  std::string log_path_;
  int width_ = 0;
  int height_ = 0;
  int frames_ = 0;
  FILE* pipe_ = nullptr;
};

}  // namespace dualpick::sim
