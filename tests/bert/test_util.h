// Helpers shared by the bert tests: temporary directories, error ids, the committed tiny model.
#pragma once

#include "support/temp_dir.h"

#include <functional>
#include <string>

#include "core/error.h"

namespace gesture::bert::testing {

inline std::string TempDir() { return gesture::testing::TempDir("bert"); }
using gesture::testing::WriteBytes;

// tests/data/bert-tiny: the random 2-layer MiniLM-shaped folder written by tests/bert/bert_reference.py.
inline std::string TinyFolder() { return std::string(GESTURE_TEST_DATA) + "/bert-tiny"; }

inline Error CaughtError(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e;
  }
  return Error("(no error)", "");
}

inline std::string ErrorId(const std::function<void()>& fn) { return CaughtError(fn).id(); }

}  // namespace gesture::bert::testing
