#include "core/interrupt.h"

#include <signal.h>

#include <string>

#include "core/error.h"

namespace gesture {
namespace {

volatile sig_atomic_t g_signal = 0;

void OnSignal(int signo) {
  if (g_signal != 0) {
    // Second signal: the user insists; stop now with the conventional status.
    ::signal(signo, SIG_DFL);
    ::raise(signo);
    return;
  }
  g_signal = signo;
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action = {};
  action.sa_handler = &OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking reads and waits return EINTR and reach a check
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int InterruptSignal() { return static_cast<int>(g_signal); }

void ThrowIfInterrupted() {
  if (g_signal == 0) return;
  throw Error("run.interrupted", std::string("interrupted by ") + (g_signal == SIGINT ? "SIGINT" : "SIGTERM") +
                                     "; outputs of this run were discarded");
}

}  // namespace gesture
