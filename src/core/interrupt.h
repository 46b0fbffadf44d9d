// SIGINT / SIGTERM as a clean stop: the handler only records the signal; long loops (playback, batch) call
// ThrowIfInterrupted() at safe points, so the exception unwinds through the RAII owners (the ffmpeg child is
// killed and its temporary removed, the staging folder is deleted) and main() exits with 128 + signal
// (130 for SIGINT, 143 for SIGTERM). A second signal while the first is being handled ends the process at once.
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

}  // namespace gesture
