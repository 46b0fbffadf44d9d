// The output folder of a command (speak, play): created with its parents before anything is written into it.
#pragma once

#include <string>

namespace gesture::cli {

// Creates DIR (and parents); throws Error "io.write" naming it.
void EnsureDirectory(const std::string& dir);

}  // namespace gesture::cli
