// MuJoCo's default error handler prints "Press Enter to exit", writes MUJOCO_LOG.TXT and calls exit().
// InstallMujocoHandlers() replaces it so that errors become gesture::Error exceptions ("sim.mujoco_error") and
// warnings are collected per thread instead of printed. Every sim entry point calls it; calling it again is free.
#pragma once

#include <string>
#include <vector>

namespace gesture::sim {

void InstallMujocoHandlers();

// Warnings MuJoCo reported through mju_warning on this thread since the last call; clears the list.
std::vector<std::string> TakeMujocoWarnings();

}  // namespace gesture::sim
