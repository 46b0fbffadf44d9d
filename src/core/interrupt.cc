#include "core/interrupt.h"

#include <signal.h>

#include <atomic>
#include <string>

#include "core/error.h"

namespace gesture {
namespace {

// Set by the handler or by RequestInterrupt on another thread; lock-free, so the handler may touch it.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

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

int InterruptSignal() { return g_signal.load(); }

void ThrowIfInterrupted() {
  const int signo = g_signal.load();
  if (signo == 0) return;
  throw Error("run.interrupted", std::string("interrupted by ") + (signo == SIGINT ? "SIGINT" : "SIGTERM") +
                                     "; outputs of this run were discarded");
}

void RequestInterrupt(int signo) { g_signal.store(signo); }

void ClearInterrupt() { g_signal.store(0); }

}  // namespace gesture
