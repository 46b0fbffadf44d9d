// SIGINT / SIGTERM as a clean stop: the handler only records the signal; long loops (playback, batch) call
// ThrowIfInterrupted() at safe points, so the exception unwinds through the RAII owners (the ffmpeg child is
// killed and its temporary removed, the staging folder is deleted) and main() exits with 128 + signal
// (130 for SIGINT, 143 for SIGTERM). A second signal while the first is being handled ends the process at once.
// The flag is one per process: a signal stops every job that is running.
//
//   int main() { gesture::InstallInterruptHandlers(); ... catch (const gesture::Error& e) {
//     if (e.id() == "run.interrupted") return 128 + gesture::InterruptSignal(); }
#pragma once

namespace gesture {

void InstallInterruptHandlers();
// The signal received (SIGINT or SIGTERM), 0 when none.
int InterruptSignal();
// Throws Error "run.interrupted" ("interrupted by SIGINT") when a signal was received.
void ThrowIfInterrupted();

// For a host that keeps its own signal handling (the Python module leaves SIGINT to the interpreter): records
// `signo` as if it had been received, so the running job stops at its next check and unwinds as on that signal.
// Callable from any thread.
void RequestInterrupt(int signo);
// Forgets the recorded signal once the interrupted job has unwound, so the host's next job runs.
void ClearInterrupt();

}  // namespace gesture
