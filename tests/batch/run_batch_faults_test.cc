// gesture batch under faults, over the real binary: SIGINT/SIGTERM with --jobs 2 stop every render process and
// exit 130/143; kill -9 of a render process, of the main process and of the whole process group; a second batch
// into a folder that one is running into; leftovers of killed runs. After each, a resume must give the outputs
// of a clean run byte for byte (and the same report but wall times). Each case takes a few seconds; the seeded
// random loop is run_batch_fault_loop_test.cc (label slow).
#include <gtest/gtest.h>

#include "batch_faults.h"
#include "core/subprocess.h"
#include "support/gesture_cli.h"

namespace gesture {
namespace {

using namespace gesture::testing;

// One clean run of the fault manifest, shared by the test processes that ctest starts (one per case): kept in a
// folder named by the binary's size and time and the manifest, so a rebuild makes a new one. Two processes that
// both find none render it both; the first rename wins and the other uses that.
struct CleanRun {
  std::string dir, manifest, out;
};
const CleanRun& Clean() {
  static const CleanRun clean = [] {
    const std::string manifest_text = FaultManifest();
    const auto stamp = fs::last_write_time(GESTURE_BINARY).time_since_epoch().count();
    const std::string key = std::to_string(fs::file_size(GESTURE_BINARY)) + "_" + std::to_string(stamp) + "_" +
                            std::to_string(std::hash<std::string>{}(manifest_text));
    CleanRun c;
    c.dir = (fs::temp_directory_path() / ("gesture_batch_faults_clean_" + key)).string();
    c.manifest = c.dir + "/faults.jsonl";
    c.out = c.dir + "/clean-out";
    std::error_code ec;
    if (fs::is_regular_file(c.out + "/batch.json", ec)) return c;
    const std::string making = c.dir + ".tmp-" + std::to_string(::getpid());
    fs::remove_all(making);
    fs::create_directories(making);
    WriteBytes(making + "/faults.jsonl", manifest_text);
    // the report names the manifest: render with the path it will have
    fs::create_directories(c.dir, ec);
    if (!fs::exists(c.manifest, ec)) WriteBytes(c.manifest, manifest_text);
    const ProcessResult run = Gesture({"batch", c.manifest, "-o", making + "/clean-out", "--jobs", "2"});
    EXPECT_EQ(run.exit_code, 0) << run.output;
    fs::rename(making + "/clean-out", c.out, ec);  // fails when another process got there first: use theirs
    fs::remove_all(making, ec);
    return c;
  }();
  return clean;
}

// A test's own folder with the same manifest bytes (the report names the manifest, items compare by content).
struct FaultRun {
  std::string dir, manifest, out, log;
};
FaultRun NewRun(const std::string& name) {
  FaultRun r;
  r.dir = TempDir("batch_faults");
  r.manifest = Clean().manifest;
  r.out = r.dir + "/" + name + "-out";
  r.log = r.dir + "/" + name + ".log";
  return r;
}

std::string Log(const FaultRun& r) {
  std::error_code ec;
  return fs::exists(r.log, ec) ? ReadFile(r.log) : std::string();
}

// Starts the batch and waits until its first render has begun (a staging folder exists).
pid_t StartAndWaitForARender(const FaultRun& r, int jobs = 2) {
  const pid_t pid = StartBatch(r.manifest, r.out, jobs, r.log);
  EXPECT_TRUE(WaitUntil([&] { return !StagingFolders(r.out).empty(); }, 60)) << Log(r);
  return pid;
}

void ExpectNoProcessLeft(const FaultRun& r, double within_s = 10) {
  EXPECT_TRUE(WaitUntil([&] { return ProcessesMentioning(r.out).empty(); }, within_s))
      << "still running: " << ProcessesMentioning(r.out).size() << " processes\n"
      << Log(r);
}

void ExpectGroupGone(pid_t pgid, double within_s = 10) {
  EXPECT_TRUE(WaitUntil([&] { return ::kill(-pgid, 0) != 0 && errno == ESRCH; }, within_s))
      << "process group " << pgid << " still has members";
}

void ResumeAndCompare(const FaultRun& r, const std::string& context) {
  const ProcessResult resume = Gesture({"batch", r.manifest, "-o", r.out, "--jobs", "2"});
  ASSERT_EQ(resume.exit_code, 0) << context << "\n" << resume.output;
  EXPECT_TRUE(StagingFolders(r.out).empty()) << context;
  ExpectSameAsClean(r.out, Clean().out, context);
}

// The interrupted run's report: every item listed; the ones not complete say why, and have no record.
void ExpectInterruptedReport(const FaultRun& r, const std::string& signal_name) {
  const nlohmann::json report = nlohmann::json::parse(ReadFile(r.out + "/batch.json"));
  ASSERT_EQ(report["items"].size(), kFaultIds.size());
  int interrupted = 0;
  for (const auto& item : report["items"]) {
    if (item["status"] == "passed") continue;
    ASSERT_EQ(item["status"], "error") << item.dump();
    const std::string error = item["error"];
    EXPECT_NE(error.find(signal_name), std::string::npos) << error;
    EXPECT_NE(error.find("interrupted"), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(r.out + "/" + item["id"].get<std::string>() + "/batch_item.json")) << item.dump();
    ++interrupted;
  }
  EXPECT_GT(interrupted, 0) << report.dump(1);
}

TEST(BatchFaultsTest, SigintWithTwoJobsStopsTheRenderProcessesAndExits130) {
  const FaultRun r = NewRun("sigint");
  const pid_t pid = StartAndWaitForARender(r);
  const auto sent = FaultClock::now();
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const int status = WaitExit(pid, 30);
  const double stop_s = std::chrono::duration<double>(FaultClock::now() - sent).count();
  ASSERT_EQ(status, 130) << Log(r);
  EXPECT_LT(stop_s, 30.0);
  ExpectGroupGone(pid);
  ExpectNoProcessLeft(r);
  EXPECT_TRUE(StagingFolders(r.out).empty());
  EXPECT_NE(Log(r).find("stopped by SIGINT"), std::string::npos) << Log(r);
  ExpectInterruptedReport(r, "SIGINT");
  ResumeAndCompare(r, "after SIGINT");
}

TEST(BatchFaultsTest, SigtermToTheWholeGroupExits143) {
  const FaultRun r = NewRun("sigterm");
  const pid_t pid = StartAndWaitForARender(r);
  ASSERT_EQ(::kill(-pid, SIGTERM), 0);  // as a scheduler does: every process of the job at once
  ASSERT_EQ(WaitExit(pid, 30), 143) << Log(r);
  ExpectGroupGone(pid);
  EXPECT_TRUE(StagingFolders(r.out).empty());
  ExpectInterruptedReport(r, "SIGTERM");
  ResumeAndCompare(r, "after SIGTERM");
}

// --jobs 1 behaves the same: the render in the main process unwinds, the rest is not started.
TEST(BatchFaultsTest, SigintWithOneJobExits130) {
  const FaultRun r = NewRun("sigint1");
  const pid_t pid = StartAndWaitForARender(r, /*jobs=*/1);
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  ASSERT_EQ(WaitExit(pid, 30), 130) << Log(r);
  ExpectGroupGone(pid);
  EXPECT_TRUE(StagingFolders(r.out).empty());
  ExpectInterruptedReport(r, "SIGINT");
  ResumeAndCompare(r, "after SIGINT with --jobs 1");
}

// A second signal while the batch stops ends it at once, and takes the render processes with it.
TEST(BatchFaultsTest, ASecondSignalLeavesNoRenderProcess) {
  const FaultRun r = NewRun("twice");
  const pid_t pid = StartAndWaitForARender(r);
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGINT);
  const int status = WaitExit(pid, 30);
  EXPECT_EQ(status, 130) << Log(r);  // killed by SIGINT, or (if the first had already stopped it) exit 130
  ExpectGroupGone(pid, 5);
  ResumeAndCompare(r, "after two SIGINTs");
}

TEST(BatchFaultsTest, KillingARenderProcessFailsItsItemAndTheRestGoOn) {
  const FaultRun r = NewRun("kill-worker");
  const pid_t pid = StartAndWaitForARender(r);
  const std::vector<pid_t> workers = ChildrenOf(pid, r.out);
  ASSERT_FALSE(workers.empty()) << Log(r);
  ASSERT_EQ(::kill(workers.front(), SIGKILL), 0);
  ASSERT_EQ(WaitExit(pid, 60), 1) << Log(r);
  ExpectGroupGone(pid);
  const nlohmann::json report = nlohmann::json::parse(ReadFile(r.out + "/batch.json"));
  EXPECT_NE(report.dump().find("killed by signal 9"), std::string::npos) << report.dump(1);
  ResumeAndCompare(r, "after kill -9 of a render process");
}

TEST(BatchFaultsTest, KillingTheMainProcessStopsItsRenderProcesses) {
  const FaultRun r = NewRun("kill-parent");
  const pid_t pid = StartAndWaitForARender(r);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  ASSERT_EQ(WaitExit(pid, 10), 128 + SIGKILL);
  ExpectGroupGone(pid);  // the render processes got SIGTERM when their parent died
  ResumeAndCompare(r, "after kill -9 of the main process");
}

TEST(BatchFaultsTest, KillingTheGroupLeavesStagingThatTheResumeRemoves) {
  const FaultRun r = NewRun("kill-group");
  const pid_t pid = StartAndWaitForARender(r);
  const std::vector<std::string> staging = StagingFolders(r.out);
  ASSERT_EQ(::kill(-pid, SIGKILL), 0);
  ASSERT_EQ(WaitExit(pid, 10), 128 + SIGKILL);
  ExpectGroupGone(pid);
  EXPECT_FALSE(StagingFolders(r.out).empty()) << "kill -9 runs no clean-up";
  ResumeAndCompare(r, "after kill -9 of the process group");
}

// What a killed run leaves beside complete outputs (a staging folder whose pid now belongs to a live process,
// temporaries of atomic writes) is removed by the next run, even when every item is complete.
TEST(BatchFaultsTest, AResumeRemovesLeftoversBesideCompleteOutputs) {
  const FaultRun r = NewRun("leftovers");
  fs::copy(Clean().out, r.out, fs::copy_options::recursive);
  const std::string live_pid = std::to_string(::getpid());  // alive: the pid check alone would keep it
  fs::create_directories(r.out + "/wave/.staging-" + live_pid);
  WriteBytes(r.out + "/wave/.staging-" + live_pid + "/timing.json", "{\"gest");
  fs::create_directories(r.out + "/calm/.staging-4000000");
  WriteBytes(r.out + "/calm/batch_item.json.tmp-4000000", "{");
  WriteBytes(r.out + "/batch.json.tmp-4000000", "{");
  const ProcessResult resume = Gesture({"batch", r.manifest, "-o", r.out, "--jobs", "2"});
  ASSERT_EQ(resume.exit_code, 0) << resume.output;
  EXPECT_EQ(nlohmann::json::parse(ReadFile(r.out + "/batch.json"))["totals"]["skipped_complete"], 4);
  ExpectSameAsClean(r.out, Clean().out, "leftovers");
}

// Two batches into one folder: the second is refused while the first runs (exit 2, naming the folder).
TEST(BatchFaultsTest, ASecondBatchIntoTheSameFolderIsRefused) {
  const FaultRun r = NewRun("locked");
  const pid_t pid = StartAndWaitForARender(r);
  const ProcessResult second = Gesture({"batch", r.manifest, "-o", r.out});
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("error: [gesture.batch.locked] " + r.out +
                               ": another gesture batch is running into this folder"),
            std::string::npos)
      << second.output;
  ASSERT_EQ(WaitExit(pid, 120), 0) << Log(r);
  ExpectSameAsClean(r.out, Clean().out, "the first batch, undisturbed");
}

}  // namespace
}  // namespace gesture
