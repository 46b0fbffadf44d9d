// Where the shipped data folders (robots/, animations/, models/) are found.
#pragma once

#include <string>

namespace gesture {

// The data root: $GESTURE_ROOT if set, else the one compiled in (CMake GESTURE_DATA_ROOT: the source root the
// binary was built from, or an installed copy such as the container image's /opt/gesture).
std::string DataRoot();

// DataRoot() + "/" + relative.
std::string DataPath(const std::string& relative);

// `path` relative to DataRoot() when it lies inside it ("animations/library.json"), else `path` unchanged, so
// files that name their inputs are the same on every machine.
std::string DataRelativePath(const std::string& path);

// A robot folder's URDF, by the menagerie-style layout robots/<name>/<name>.urdf.
std::string RobotUrdfPath(const std::string& robot_folder);

}  // namespace gesture
