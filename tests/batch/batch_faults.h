// Shared by the batch fault tests (run_batch_faults_test.cc, run_batch_fault_loop_test.cc): the real gesture
// binary started in its own process group, signals and kill -9 at chosen moments, and the comparison of an
// output folder with a clean run's.
#pragma once

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/file_util.h"
#include "support/temp_dir.h"

namespace gesture::testing {

namespace fs = std::filesystem;
using FaultClock = std::chrono::steady_clock;

// Four quick items (no video: simulate and measure only) at the test size with the lexical baseline.
inline std::string FaultManifest() {
  const char* items[][3] = {{"wave", "The huge wave crashed on the tiny boat.", "surprise"},
                            {"calm", "I never saw such a huge calm sea.", "neutral"},
                            {"storm", "Then the storm broke!", "anger"},
                            {"rain", "I hate this cold rain.", "disgust"}};
  std::string m;
  for (const auto& item : items) {
    m += std::string("{\"id\": \"") + item[0] + "\", \"text\": \"" + item[1] + "\", \"emotion\": \"" + item[2] +
         "\", \"model\": \"baseline\", \"quality\": \"draft\", \"size\": \"160x120\", \"video\": false}\n";
  }
  return m;
}
inline const std::vector<std::string> kFaultIds = {"wave", "calm", "storm", "rain"};

// `gesture batch MANIFEST -o OUT --jobs J` in a new process group (pgid = its pid), output into LOG.
inline pid_t StartBatch(const std::string& manifest, const std::string& out, int jobs, const std::string& log) {
  const std::vector<std::string> args = {GESTURE_BINARY, "batch", manifest, "-o", out, "--jobs", std::to_string(jobs)};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so the group exists before the caller signals it
  return pid;
}

// How a process ended: exit status, or 128 + signal when killed; -1 when it still ran after `timeout_s`.
inline int WaitExit(pid_t pid, double timeout_s) {
  const auto end = FaultClock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (r < 0 || FaultClock::now() > end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Polls `ready` every 10 ms for at most `timeout_s`.
inline bool WaitUntil(const std::function<bool()>& ready, double timeout_s) {
  const auto end = FaultClock::now() + std::chrono::duration<double>(timeout_s);
  while (!ready()) {
    if (FaultClock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// Live processes (not zombies) whose command line mentions `text` (the run's unique output folder: the batch's
// main and render processes, and any helper writing there).
inline std::vector<pid_t> ProcessesMentioning(const std::string& text) {
  std::vector<pid_t> found;
  DIR* proc = ::opendir("/proc");
  if (proc == nullptr) return found;
  while (const dirent* e = ::readdir(proc)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0 || pid == ::getpid()) continue;
    std::ifstream cmdline("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
    std::string args((std::istreambuf_iterator<char>(cmdline)), std::istreambuf_iterator<char>());
    if (args.find(text) == std::string::npos) continue;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const size_t close = line.rfind(')');
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') continue;
    found.push_back(pid);
  }
  ::closedir(proc);
  return found;
}

// The render processes of a batch: its children that run the gesture binary (forks of it).
inline std::vector<pid_t> ChildrenOf(pid_t parent, const std::string& mentioning) {
  std::vector<pid_t> children;
  for (const pid_t pid : ProcessesMentioning(mentioning)) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) children.push_back(pid);
  }
  return children;
}

// Staging folders under OUT/<id>/.
inline std::vector<std::string> StagingFolders(const std::string& out) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const std::string& id : kFaultIds) {
    for (const auto& e : fs::directory_iterator(out + "/" + id, ec)) {
      if (e.path().filename().string().rfind(".staging-", 0) == 0) found.push_back(e.path().string());
    }
  }
  return found;
}

// Every file under OUT with its bytes, but the report (compared with StableReport) and the lock file.
inline std::map<std::string, std::string> OutputFiles(const std::string& out) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), out).string();
    if (rel == "batch.json" || rel == ".batch.lock") continue;
    files[rel] = ReadFile(e.path().string());
  }
  return files;
}

// batch.json without what differs between a clean run and a resumed one of the same work: wall times, and
// "skipped_complete" for an item the resume found complete (the clean run says "passed"; both pass).
inline nlohmann::json StableReport(const std::string& out) {
  nlohmann::json r = nlohmann::json::parse(ReadFile(out + "/batch.json"));
  for (auto& item : r["items"]) {
    item.erase("wall_s");
    if (item["status"] == "skipped_complete" && item["pass"] == true) item["status"] = "passed";
  }
  auto& totals = r["totals"];
  totals.erase("wall_s");
  totals["passed"] = totals["passed"].get<int>() + totals["skipped_complete"].get<int>();
  totals.erase("skipped_complete");
  return r;
}

// The output folder equals the clean run's: the same files with the same bytes, and the same stable report.
inline void ExpectSameAsClean(const std::string& out, const std::string& clean, const std::string& context) {
  const auto files = OutputFiles(out), expected = OutputFiles(clean);
  std::vector<std::string> names, expected_names;
  for (const auto& [name, bytes] : files) names.push_back(name);
  for (const auto& [name, bytes] : expected) expected_names.push_back(name);
  ASSERT_EQ(names, expected_names) << context;
  for (const auto& [name, bytes] : expected) EXPECT_TRUE(files.at(name) == bytes) << context << ": " << name;
  EXPECT_EQ(StableReport(out)["items"], StableReport(clean)["items"]) << context;
  EXPECT_EQ(StableReport(out)["totals"], StableReport(clean)["totals"]) << context;
}

}  // namespace gesture::testing
