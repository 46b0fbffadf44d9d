#include "core/paths.h"

#include <cstdlib>

namespace gesture {

std::string DataRoot() {
  if (const char* env = std::getenv("GESTURE_ROOT"); env != nullptr && env[0] != '\0') return env;
  return GESTURE_SOURCE_ROOT;
}

std::string DataPath(const std::string& relative) { return DataRoot() + "/" + relative; }

}  // namespace gesture
