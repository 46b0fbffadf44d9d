#include "sim/mujoco_error.h"

#include <mujoco/mujoco.h>

#include <mutex>

#include "core/error.h"

namespace gesture::sim {
namespace {

thread_local std::vector<std::string> tls_warnings;

// Throwing through MuJoCo's C frames is safe here: Debian builds it with unwind tables, and MuJoCo leaves no
// locks held when it reports an error.
void ThrowingErrorHandler(const char* message) {
  throw Error("sim.mujoco_error", std::string("MuJoCo error: ") + message);
}

void CollectingWarningHandler(const char* message) { tls_warnings.emplace_back(message); }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &ThrowingErrorHandler;
    mju_user_warning = &CollectingWarningHandler;
  });
}

std::vector<std::string> TakeMujocoWarnings() {
  std::vector<std::string> out;
  out.swap(tls_warnings);
  return out;
}

}  // namespace gesture::sim
