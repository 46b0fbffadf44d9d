// Test helper every module's tests may use: the stable id of the gesture::Error a call throws.
#pragma once

#include <functional>
#include <string>

#include "core/error.h"

namespace gesture::testing {

// e.id() of the gesture::Error that fn throws, or "(no error)".
inline std::string ErrorId(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.id();
  }
  return "(no error)";
}

}  // namespace gesture::testing
