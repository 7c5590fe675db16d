// MuJoCo's fatal errors as C++ exceptions. By default mju_error prints and calls exit(): one bad
// step would end a batch of hundreds of trials. With the handlers installed it throws
// MujocoError in the thread that called MuJoCo; the robot that stepped fails its command with the
// message, and the batch goes on. Warnings go to the log instead of MUJOCO_LOG.TXT.
#pragma once

#include <stdexcept>
#include <string>

namespace dualpick::sim {

class MujocoError : public std::runtime_error {
 public:
  explicit MujocoError(const std::string& what) : std::runtime_error("MuJoCo: " + what) {}
};

// Installs mju_user_error and mju_user_warning once per process (every model load and data
// allocation calls it); idempotent and thread-safe. A model and data that saw a MujocoError are
// in an unknown state: the caller stops stepping them.
void installMujocoErrorHandlers();

}  // namespace dualpick::sim
