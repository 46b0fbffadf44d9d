// Running helper programs (ffmpeg, ffprobe) without a shell, so paths need no quoting.
#pragma once

#include <string>
#include <vector>

namespace gesture {

struct ProcessResult {
  int exit_code = -1;  // -1 when the program could not be started or was killed by a signal
  std::string output;  // stdout (and stderr when requested)
};

// Runs argv[0] (looked up in PATH) with the arguments, waits, captures stdout (+stderr if merge_stderr).
ProcessResult RunProcess(const std::vector<std::string>& argv, bool merge_stderr = false);

// True when `program` is found in PATH.
bool ProgramExists(const std::string& program);

}  // namespace gesture
