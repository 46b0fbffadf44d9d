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

// e.what() of the gesture::Error that fn throws ("[gesture.id] file:line: field: message"), "(no error)", or
// "(not a gesture::Error) ..." with the text of any other exception, so a bare library message fails the test.
inline std::string ErrorWhat(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("(not a gesture::Error) ") + e.what();
  }
  return "(no error)";
}

}  // namespace gesture::testing
