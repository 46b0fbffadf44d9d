// Helpers shared by the tensor tests: temporary directories and error ids.
#pragma once

#include "support/temp_dir.h"

#include <functional>
#include <string>

#include "core/error.h"

namespace gesture::tensor::testing {

inline std::string TempDir() { return gesture::testing::TempDir("tensor"); }
using gesture::testing::WriteBytes;

inline std::string ErrorId(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.id();
  }
  return "(no error)";
}

}  // namespace gesture::tensor::testing
