// Test helper for the CLI tests: runs the gesture executable this tree built (the test target defines
// GESTURE_BINARY as its path), without a shell, with stderr merged into the output.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/subprocess.h"

namespace gesture::testing {

inline ProcessResult Gesture(std::vector<std::string> args) {
  args.insert(args.begin(), GESTURE_BINARY);
  return RunProcess(args, /*merge_stderr=*/true);
}

}  // namespace gesture::testing
