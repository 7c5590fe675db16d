#include "dualpick/sim/video_recorder.h"

#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dualpick::sim {
namespace {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

// The executable ffmpeg would run as, or "" when there is none.
std::string findExecutable(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* env = std::getenv("PATH");
  std::stringstream dirs(env ? env : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

std::string logTail(const std::string& log_path, size_t max_chars = 800) {
  std::ifstream in(log_path);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (text.size() > max_chars) text = "..." + text.substr(text.size() - max_chars);
  return text;
}

// Writes to the pipe with SIGPIPE blocked, so a dead ffmpeg gives EPIPE rather than killing us.
bool writeNoSigpipe(FILE* pipe, const void* data, size_t size) {
  sigset_t block, old, pending;
  sigemptyset(&block);
  sigaddset(&block, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE) == 1;
  const bool ok = std::fwrite(data, 1, size, pipe) == size && std::fflush(pipe) == 0;
  if (!ok && !was_pending) {
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) == 1) {
      const timespec zero{0, 0};
      sigtimedwait(&block, nullptr, &zero);  // consume the SIGPIPE we caused
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

bool VideoRecorder::ffmpegAvailable(const std::string& ffmpeg) { return !findExecutable(ffmpeg).empty(); }

VideoRecorder::VideoRecorder(const std::string& path, int width, int height, double fps, const std::string& ffmpeg)
    : path_(path), width_(width), height_(height) {
  if (path.empty()) throw std::invalid_argument("VideoRecorder: empty output path");
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    throw std::invalid_argument("VideoRecorder '" + path + "': size " + std::to_string(width) + "x" +
                                std::to_string(height) + " must be positive and even (yuv420p)");
  if (!(fps > 0) || !std::isfinite(fps))
    throw std::invalid_argument("VideoRecorder '" + path + "': fps " + std::to_string(fps) + " must be > 0");
  const std::string exe = findExecutable(ffmpeg);
  if (exe.empty())
    throw std::runtime_error("VideoRecorder '" + path + "': ffmpeg executable '" + ffmpeg +
                             "' not found (install ffmpeg or pass its path)");

  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  const std::string ext = dot == std::string::npos || dot == 0 ? ".mp4" : name.substr(dot);
  temp_path_ = dir + "." + name + ".tmp" + ext;
  log_path_ = temp_path_ + ".log";

  std::ostringstream fps_text;
  fps_text.precision(10);
  fps_text << fps;
  const std::string command = shellQuote(exe) + " -nostdin -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                              std::to_string(width) + "x" + std::to_string(height) + " -r " + fps_text.str() +
                              " -i - -c:v libx264 -pix_fmt yuv420p -movflags +faststart " + shellQuote(temp_path_) +
                              " > " + shellQuote(log_path_) + " 2>&1";
  pipe_ = popen(command.c_str(), "w");
  if (!pipe_)
    throw std::runtime_error("VideoRecorder '" + path + "': cannot start ffmpeg: " + std::strerror(errno));
}

VideoRecorder::~VideoRecorder() { abandon(); }

void VideoRecorder::abandon() {
  if (pipe_) {
    pclose(pipe_);
    pipe_ = nullptr;
    std::remove(temp_path_.c_str());
  }
  if (!log_path_.empty()) std::remove(log_path_.c_str());
}

void VideoRecorder::addFrame(const std::vector<std::uint8_t>& rgb) {
  if (!pipe_) throw std::runtime_error("VideoRecorder '" + path_ + "': addFrame after finish()");
  const size_t expected = static_cast<size_t>(width_) * static_cast<size_t>(height_) * 3;
  if (rgb.size() != expected)
    throw std::invalid_argument("VideoRecorder '" + path_ + "': frame has " + std::to_string(rgb.size()) +
                                " bytes, " + std::to_string(width_) + "x" + std::to_string(height_) + " RGB needs " +
                                std::to_string(expected));
  if (!writeNoSigpipe(pipe_, rgb.data(), rgb.size())) {
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    const std::string log = logTail(log_path_);
    std::remove(temp_path_.c_str());
    std::remove(log_path_.c_str());
    throw std::runtime_error("VideoRecorder '" + path_ + "': ffmpeg stopped reading frames (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "): " + log);
  }
  ++frames_;
}

void VideoRecorder::finish() {
  if (!pipe_) throw std::runtime_error("VideoRecorder '" + path_ + "': finish() called twice or after a failure");
  if (frames_ == 0) {
    abandon();
    throw std::runtime_error("VideoRecorder '" + path_ + "': no frames were added");
  }
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  const bool ok = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) {
    const std::string log = logTail(log_path_);
    std::remove(temp_path_.c_str());
    std::remove(log_path_.c_str());
    const std::string code = status == -1 ? "unknown"
                             : WIFEXITED(status) ? std::to_string(WEXITSTATUS(status))
                                                 : "signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error("VideoRecorder '" + path_ + "': ffmpeg failed (exit code " + code + "): " + log);
  }
  std::remove(log_path_.c_str());
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_path_.c_str());
    throw std::runtime_error("VideoRecorder '" + path_ + "': cannot move '" + temp_path_ + "' into place: " + why);
  }
}

}  // namespace dualpick::sim
