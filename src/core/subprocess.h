// Running helper programs (ffmpeg, ffprobe) without a shell, so paths need no quoting.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace gesture {

struct ProcessResult {
  int exit_code = -1;  // -1 when the program could not be started or was killed by a signal
  std::string output;  // stdout (and stderr when requested)
};

// Runs argv[0] (looked up in PATH) with the arguments, waits, captures stdout (+stderr if merge_stderr).
ProcessResult RunProcess(const std::vector<std::string>& argv, bool merge_stderr = false);

// A program started now and finished later, so that its start-up (loading its libraries: 0.12 s for ffmpeg here)
// overlaps the caller's work; it waits on its stdin, which Finish writes. stdout and stderr are captured together.
// It runs in its own process group, so a Ctrl-C at the terminal reaches only the caller, whose unwinding stops it.
//
//   StartedProcess decoder({"ffmpeg", ..., "-i", "pipe:0", ...});   // before the input exists
//   ...                                                             // make it
//   ProcessResult r = decoder.Finish(input_text);
class StartedProcess {
 public:
  explicit StartedProcess(const std::vector<std::string>& argv);
  ~StartedProcess();  // a program not finished is killed and reaped
  StartedProcess(const StartedProcess&) = delete;
  StartedProcess& operator=(const StartedProcess&) = delete;

  // Writes `input` to its stdin and closes it, reads its output to the end and waits for it (once). exit_code is
  // -1 when it could not be started, was killed by a signal, or Finish was called before.
  ProcessResult Finish(const std::string& input = "");

 private:
  void Stop();
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int output_fd_ = -1;
};

// True when `program` is found in PATH.
bool ProgramExists(const std::string& program);

}  // namespace gesture
