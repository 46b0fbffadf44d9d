// Where the shipped data folders (robots/, animations/, models/) are found.
#pragma once

#include <string>

namespace gesture {

// The repository root: $GESTURE_ROOT if set, else the source root the binary was built from.
std::string DataRoot();

// DataRoot() + "/" + relative.
std::string DataPath(const std::string& relative);

}  // namespace gesture
