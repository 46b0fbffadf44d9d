// The handlers change process state for good (and a second signal ends the process), so every case that
// installs them or raises a signal runs in a child process (a gtest death test).
#include "core/interrupt.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <thread>

#include "core/error.h"

namespace gesture {
namespace {

// In the child: raises `signo` once, then exits with 128 + InterruptSignal() after printing what
// ThrowIfInterrupted threw ("id: message"), or with 1 when it threw nothing.
[[noreturn]] void RaiseAndReport(int signo) {
  InstallInterruptHandlers();
  ::raise(signo);
  try {
    ThrowIfInterrupted();
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", e.id().c_str(), e.message().c_str());
    std::fflush(stderr);
    _exit(128 + InterruptSignal());
  }
  _exit(1);
}

TEST(InterruptTest, NothingIsRecordedWithoutASignal) {
  EXPECT_EQ(InterruptSignal(), 0);
  EXPECT_NO_THROW(ThrowIfInterrupted());
}

TEST(InterruptDeathTest, SigintIsRecordedAndThrownAtTheNextCheck) {
  EXPECT_EXIT(RaiseAndReport(SIGINT), ::testing::ExitedWithCode(130),
              "run[.]interrupted: interrupted by SIGINT; outputs of this run were discarded");
}

TEST(InterruptDeathTest, SigtermIsRecordedAndThrownAtTheNextCheck) {
  EXPECT_EXIT(RaiseAndReport(SIGTERM), ::testing::ExitedWithCode(143),
              "run[.]interrupted: interrupted by SIGTERM; outputs of this run were discarded");
}

// The handler only records: the process goes on until it reaches a check.
TEST(InterruptDeathTest, TheFirstSignalDoesNotStopTheProcess) {
  EXPECT_EXIT(
      {
        InstallInterruptHandlers();
        ::raise(SIGINT);
        std::fprintf(stderr, "still running, signal %d\n", InterruptSignal());
        _exit(0);
      },
      ::testing::ExitedWithCode(0), "still running, signal 2");
}

TEST(InterruptDeathTest, ASecondSignalEndsTheProcessAtOnce) {
  EXPECT_EXIT(
      {
        InstallInterruptHandlers();
        ::raise(SIGTERM);
        ::raise(SIGTERM);
        _exit(0);
      },
      ::testing::KilledBySignal(SIGTERM), "");
  EXPECT_EXIT(
      {
        InstallInterruptHandlers();
        ::raise(SIGINT);
        ::raise(SIGINT);
        _exit(0);
      },
      ::testing::KilledBySignal(SIGINT), "");
}

// A host with its own signal handling (the Python module) requests the stop from another thread, and clears it
// after the job unwound; no handler is installed.
TEST(InterruptTest, ARequestFromAnotherThreadIsThrownUntilCleared) {
  std::thread([] { RequestInterrupt(SIGINT); }).join();
  EXPECT_EQ(InterruptSignal(), SIGINT);
  try {
    ThrowIfInterrupted();
    ADD_FAILURE() << "nothing thrown";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "run.interrupted");
    EXPECT_EQ(e.message(), "interrupted by SIGINT; outputs of this run were discarded");
  }
  ClearInterrupt();
  EXPECT_EQ(InterruptSignal(), 0);
  EXPECT_NO_THROW(ThrowIfInterrupted());
}

}  // namespace
}  // namespace gesture
