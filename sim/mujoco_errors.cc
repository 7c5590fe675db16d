#include "dualpick/sim/mujoco_errors.h"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <mutex>

namespace dualpick::sim {
namespace {

// MuJoCo's C frames carry unwind tables on the platforms Debian builds it for, so the exception
// crosses them; MuJoCo holds no lock or allocation of ours at the point it reports.
void throwError(const char* message) { throw MujocoError(message ? message : "(no message)"); }
void logWarning(const char* message) { spdlog::warn("MuJoCo: {}", message ? message : "(no message)"); }

}  // namespace

void installMujocoErrorHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throwError;
    mju_user_warning = logWarning;
  });
}

}  // namespace dualpick::sim
