// gesture batch killed at random moments (label slow): each round starts the fault manifest with --jobs 2, waits
// a random time after the first render began, then kill -9s a render process, the main process or the whole
// process group (or sends SIGINT), and sometimes does it again during the resume; the last resume must give the
// outputs of a clean run byte for byte. The seed is printed; GESTURE_FAULT_SEED=N repeats a run,
// GESTURE_FAULT_ROUNDS=N sets the number of rounds (default 12).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "batch_faults.h"
#include "core/subprocess.h"
#include "support/gesture_cli.h"

namespace gesture {
namespace {

using namespace gesture::testing;

unsigned EnvOr(const char* name, unsigned fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? static_cast<unsigned>(std::strtoul(v, nullptr, 10)) : fallback;
}

enum class Fault { kKillWorker, kKillParent, kKillGroup, kSigint };
const char* FaultName(Fault f) {
  switch (f) {
    case Fault::kKillWorker: return "kill -9 a render process";
    case Fault::kKillParent: return "kill -9 the main process";
    case Fault::kKillGroup: return "kill -9 the process group";
    case Fault::kSigint: return "SIGINT";
  }
  return "?";
}

TEST(BatchFaultLoopTest, RandomKillsThenResumeGiveTheCleanOutputs) {
  const unsigned seed = EnvOr("GESTURE_FAULT_SEED", std::random_device{}());
  const unsigned rounds = EnvOr("GESTURE_FAULT_ROUNDS", 12);
  std::printf("fault loop: seed %u, %u rounds (GESTURE_FAULT_SEED=%u repeats it)\n", seed, rounds, seed);
  std::fflush(stdout);
  std::mt19937 rng(seed);

  const std::string dir = TempDir("batch_fault_loop");
  const std::string manifest = dir + "/faults.jsonl";
  WriteBytes(manifest, FaultManifest());
  const std::string clean = dir + "/clean-out";
  const ProcessResult clean_run = Gesture({"batch", manifest, "-o", clean, "--jobs", "2"});
  ASSERT_EQ(clean_run.exit_code, 0) << clean_run.output;

  for (unsigned round = 0; round < rounds; ++round) {
    const std::string out = dir + "/round" + std::to_string(round) + "-out";
    const std::string log = dir + "/round" + std::to_string(round) + ".log";
    std::string context = "seed " + std::to_string(seed) + " round " + std::to_string(round) + ":";
    // one fault in the first run, and with probability 1/2 another one in the resume that follows
    const int faults = 1 + static_cast<int>(rng() % 2);
    for (int f = 0; f < faults; ++f) {
      const Fault fault = static_cast<Fault>(rng() % 4);
      const int delay_ms = static_cast<int>(rng() % 1500);
      context += std::string(" ") + FaultName(fault) + " after " + std::to_string(delay_ms) + " ms;";
      const pid_t pid = StartBatch(manifest, out, 2, log);
      const bool rendering = WaitUntil([&] { return !StagingFolders(out).empty(); }, 60);
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      if (!rendering) context += " (no render seen);";
      switch (fault) {
        case Fault::kKillWorker: {
          const std::vector<pid_t> workers = ChildrenOf(pid, out);
          if (!workers.empty()) ::kill(workers[rng() % workers.size()], SIGKILL);
          break;
        }
        case Fault::kKillParent: ::kill(pid, SIGKILL); break;
        case Fault::kKillGroup: ::kill(-pid, SIGKILL); break;
        case Fault::kSigint: ::kill(pid, SIGINT); break;
      }
      const int status = WaitExit(pid, 60);
      ASSERT_NE(status, -1) << context << " the batch did not end";
      EXPECT_TRUE(WaitUntil([&] { return ::kill(-pid, 0) != 0 && errno == ESRCH; }, 10))
          << context << " processes left in group " << pid;
    }
    const ProcessResult resume = Gesture({"batch", manifest, "-o", out, "--jobs", "2"});
    ASSERT_EQ(resume.exit_code, 0) << context << "\n" << resume.output << "\n" << ReadFile(log);
    EXPECT_TRUE(StagingFolders(out).empty()) << context;
    ExpectSameAsClean(out, clean, context);
    std::printf("%s resumed to the clean outputs\n", context.c_str());
    std::fflush(stdout);
    if (HasFailure()) break;
  }
}

}  // namespace
}  // namespace gesture
