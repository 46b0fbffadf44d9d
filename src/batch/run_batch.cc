#include "batch/run_batch.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>

#include "batch/output_folder.h"
#include "check/measure.h"
#include "core/emotion.h"
#include "core/error.h"
#include "core/fd_io.h"
#include "core/file_util.h"
#include "core/interrupt.h"
#include "core/json_util.h"
#include "pipeline/render_job.h"
#include "pipeline/render_resources.h"
#include "predictor/threads.h"
#include "render/renderer.h"

namespace gesture::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// An item of this shard that still has to be rendered, with its stage-1 result.
struct Pending {
  const BatchItem* item = nullptr;
  pipeline::RenderJob job;
  pipeline::PreparedInputs prepared;
  double prepare_s = 0.0;
};

}  // namespace

pipeline::RenderJob ItemJob(const BatchItem& item, const std::string& output_dir, bool verbose) {
  pipeline::RenderJob job;
  job.text = item.text;
  job.timings_path = item.timings;
  job.audio_path = item.audio;
  job.emotion = ParseEmotion(item.emotion);
  job.model = item.model;
  job.mapping = item.mapping;
  job.lead_ms = item.lead_ms;
  job.video = item.video;
  job.beats = item.beats;
  job.render.width = item.width;
  job.render.height = item.height;
  job.render.camera = item.camera;
  job.render.quality = render::ParseQuality(item.quality);
  job.fps = item.fps;
  job.progress = verbose;
  job.output_dir = (fs::path(output_dir) / item.id).string();
  return job;
}

namespace {

ItemResult ErrorResult(const BatchItem& item, const std::string& error, double wall_s) {
  ItemResult r;
  r.index = item.index;
  r.id = item.id;
  r.status = kError;
  r.error = error;
  r.wall_s = wall_s;
  return r;
}

std::string SignalName(int signo) { return signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : "a signal"; }

// An item the batch did not start because it was told to stop (a render that was running when the signal came
// reports "render: [gesture.run.interrupted] ..." itself).
ItemResult NotStartedResult(const BatchItem& item) {
  return ErrorResult(
      item, "interrupted: stopped by " + SignalName(InterruptSignal()) + " before this item was rendered", 0.0);
}

// Stage 2 of one item; every failure becomes an error result.
ItemResult RenderOne(const Pending& p) {
  const auto start = Clock::now();
  ItemResult r;
  r.index = p.item->index;
  r.id = p.item->id;
  try {
    // Not complete until the render committed and the record is rewritten (a killed render leaves no record).
    std::error_code ec;
    fs::remove(fs::path(p.job.output_dir) / kItemRecord, ec);
    const pipeline::RenderOutputs out = pipeline::RenderPrepared(p.job, p.prepared);
    WriteItemRecord(*p.item, p.job.output_dir, out.files);
    r.timing = report::TimingReportToJson(out.report)["summary"];
    r.pass = out.report.summary.pass;
    r.status = r.pass ? kPassed : kFailedTiming;
  } catch (const std::exception& e) {
    r.status = kError;
    r.pass = false;
    r.error = std::string("render: ") + e.what();
  } catch (...) {
    r.status = kError;
    r.pass = false;
    r.error = "render: unknown exception";
  }
  r.wall_s = p.prepare_s + SecondsSince(start);
  return r;
}

bool WriteAll(int fd, const void* data, size_t size) { return WriteAllToFd(fd, data, size) == 0; }

bool ReadAll(int fd, void* data, size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// A forked render process: reads pending indices (int32, -1 = stop) from `commands`, renders each and writes its
// result as one JSON line to `results`. Never returns.
[[noreturn]] void WorkerMain(const std::vector<Pending>& pending, int commands, int results) {
  // inherited from the parent; stated again because a worker must never start a libgomp pool (libgomp runs a
  // one-thread region without its pool)
  predictor::SetComputeThreads(1);
  int32_t k = -1;
  while (InterruptSignal() == 0 && ReadAll(commands, &k, sizeof k) && k >= 0 &&
         static_cast<size_t>(k) < pending.size()) {
    const std::string line = ItemResultToJson(RenderOne(pending[static_cast<size_t>(k)])).dump() + "\n";
    if (!WriteAll(results, line.data(), line.size())) break;
  }
  if (!pending.empty() && pending.front().job.progress && pending.front().job.resources) {
    std::fprintf(stderr, "[batch] render process %d: %s\n", static_cast<int>(::getpid()),
                 pipeline::DescribeResourcesStats(pending.front().job.resources->stats()).c_str());
  }
  std::fflush(stderr);
  // _exit: the parent's atexit handlers and static destructors (libgomp's pool among them) are not ours to run.
  ::_exit(0);
}

std::string DescribeWaitStatus(int status) {
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
           ")";
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended";
}

// Signals during the render stage. The main process: the first SIGINT/SIGTERM is recorded (the loop below
// forwards it to the render processes and waits for them); a second one kills the render processes (SIGKILL)
// before the main process ends with that signal, so none is left behind. A render process only records signals
// however many come (a Ctrl-C reaches the whole process group, and the main process forwards it again): its
// render unwinds at the next check, removing its staging folder; the main process decides when to give up.
constexpr int kMaxWorkers = 256;
std::atomic<pid_t> g_worker_pids[kMaxWorkers];
static_assert(std::atomic<pid_t>::is_always_lock_free);

void OnSignalWhileRendering(int signo) {
  if (InterruptSignal() != 0) {
    for (auto& pid : g_worker_pids) {
      if (const pid_t p = pid.load(); p > 0) ::kill(p, SIGKILL);
    }
    ::signal(signo, SIG_DFL);
    ::raise(signo);
    return;
  }
  RequestInterrupt(signo);
}

void OnSignalInWorker(int signo) {
  if (InterruptSignal() == 0) RequestInterrupt(signo);
}

void SetSignalHandler(void (*handler)(int), struct sigaction* previous_int, struct sigaction* previous_term) {
  struct sigaction action = {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART, as core/interrupt.cc
  sigaction(SIGINT, &action, previous_int);
  sigaction(SIGTERM, &action, previous_term);
}

// The main process's signal handling while it has render processes: SIGPIPE ignored (a dead worker's command
// pipe must not kill it) and OnSignalWhileRendering; restored however RenderInWorkers ends.
class RenderStageSignals {
 public:
  RenderStageSignals() {
    struct sigaction ignore = {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &previous_pipe_);
    SetSignalHandler(&OnSignalWhileRendering, &previous_int_, &previous_term_);
  }
  ~RenderStageSignals() {
    for (auto& pid : g_worker_pids) pid.store(0);
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
    sigaction(SIGPIPE, &previous_pipe_, nullptr);
  }
  RenderStageSignals(const RenderStageSignals&) = delete;
  RenderStageSignals& operator=(const RenderStageSignals&) = delete;

 private:
  struct sigaction previous_pipe_ = {}, previous_int_ = {}, previous_term_ = {};
};

// In a render process just forked (signals still blocked): its own handler, and SIGTERM when the main process
// dies (kill -9 of the main process must not leave render processes rendering for nobody).
void BecomeWorker(pid_t parent) {
  SetSignalHandler(&OnSignalInWorker, nullptr, nullptr);
  for (auto& pid : g_worker_pids) pid.store(0);
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(1);  // the main process died before prctl took effect
}

struct Worker {
  pid_t pid = -1;
  int commands = -1;   // parent writes
  int results = -1;    // parent reads
  int in_flight = -1;  // pending index being rendered
  std::string buffer;
  bool alive = true;
};

// Renders `pending` in `jobs` forked processes; calls on_result for each finished item (in completion order).
void RenderInWorkers(const std::vector<Pending>& pending, int jobs, const std::function<void(ItemResult)>& on_result) {
  std::fflush(stdout);
  std::fflush(stderr);
  const RenderStageSignals signals;
  sigset_t stop_signals, unblocked;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  const pid_t parent = ::getpid();

  std::vector<Worker> workers(static_cast<size_t>(std::min(jobs, kMaxWorkers)));
  std::vector<int> parent_fds;  // every pipe end the parent holds, closed in each child
  for (size_t i = 0; i < workers.size(); ++i) {
    Worker& w = workers[i];
    int cmd[2], res[2];
    if (::pipe2(cmd, O_CLOEXEC) != 0 || ::pipe2(res, O_CLOEXEC) != 0) {
      throw Error("batch.worker", std::string("cannot create a pipe: ") + std::strerror(errno));
    }
    // Blocked across fork, so a signal reaches the child only once it has its own handler, and the parent only
    // once the child's pid is known to its handler.
    sigprocmask(SIG_BLOCK, &stop_signals, &unblocked);
    const pid_t pid = ::fork();
    if (pid < 0) {
      sigprocmask(SIG_SETMASK, &unblocked, nullptr);
      throw Error("batch.worker", std::string("cannot fork a render process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      BecomeWorker(parent);
      sigprocmask(SIG_SETMASK, &unblocked, nullptr);
      for (const int fd : parent_fds) ::close(fd);
      ::close(cmd[1]);
      ::close(res[0]);
      WorkerMain(pending, cmd[0], res[1]);
    }
    g_worker_pids[i].store(pid);
    sigprocmask(SIG_SETMASK, &unblocked, nullptr);
    ::close(cmd[0]);
    ::close(res[1]);
    w.pid = pid;
    w.commands = cmd[1];
    w.results = res[0];
    parent_fds.push_back(cmd[1]);
    parent_fds.push_back(res[0]);
  }

  std::deque<int> queue;
  for (size_t i = 0; i < pending.size(); ++i) queue.push_back(static_cast<int>(i));
  auto dispatch = [&](Worker& w) {
    int32_t k = -1;
    if (!queue.empty()) {
      k = queue.front();
      queue.pop_front();
    }
    w.in_flight = k;
    if (!WriteAll(w.commands, &k, sizeof k) && k >= 0) {
      queue.push_front(k);  // the worker is gone; its EOF is handled below
      w.in_flight = -1;
    }
  };
  for (Worker& w : workers) dispatch(w);

  // The first signal: no more items go out (the queued ones are recorded as not started), idle processes are
  // told to stop, busy ones get the signal (their render unwinds and reports "interrupted"), and the loop goes on
  // until every process has ended.
  bool stopping = false;
  auto stop = [&] {
    stopping = true;
    while (!queue.empty()) {
      on_result(NotStartedResult(*pending[static_cast<size_t>(queue.front())].item));
      queue.pop_front();
    }
    for (Worker& w : workers) {
      if (w.alive && w.in_flight >= 0) ::kill(w.pid, InterruptSignal());
    }
  };

  for (;;) {
    if (!stopping && InterruptSignal() != 0) stop();
    std::vector<pollfd> fds;
    std::vector<Worker*> of_fd;
    for (Worker& w : workers) {
      if (!w.alive) continue;
      fds.push_back({w.results, POLLIN, 0});
      of_fd.push_back(&w);
    }
    if (fds.empty()) break;
    // a timeout, so a signal that arrives just before poll is still seen within that time
    if (::poll(fds.data(), fds.size(), 200) < 0) {
      if (errno == EINTR) continue;
      throw Error("batch.worker", std::string("poll failed: ") + std::strerror(errno));
    }
    for (size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      Worker& w = *of_fd[i];
      char chunk[4096];
      const ssize_t n = ::read(w.results, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        w.buffer.append(chunk, static_cast<size_t>(n));
        size_t newline;
        while ((newline = w.buffer.find('\n')) != std::string::npos) {
          const std::string line = w.buffer.substr(0, newline);
          w.buffer.erase(0, newline + 1);
          if (w.in_flight < 0) continue;  // a line nothing was asked for: not ours to record
          const BatchItem& item = *pending[static_cast<size_t>(w.in_flight)].item;
          const std::string source = "result pipe of render process " + std::to_string(w.pid);
          ItemResult r;
          try {
            r = ItemResultFromJson(ParseJsonText(line, source, "batch.worker"), source);
            if (r.index != item.index || r.id != item.id) {
              throw Error("batch.worker", "result for item " + std::to_string(r.index) + " '" + r.id + "'",
                          {.file = source});
            }
          } catch (const Error& e) {
            r = ErrorResult(item, std::string("worker: unreadable result: ") + e.what(), 0.0);
          }
          w.in_flight = -1;
          on_result(std::move(r));
          dispatch(w);  // stopping: the queue is empty, so this tells the process to end
        }
        continue;
      }
      // EOF (or a read error): the worker ended.
      int status = 0;
      while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
      w.alive = false;
      for (auto& pid : g_worker_pids) {
        if (pid.load() == w.pid) pid.store(0);
      }
      ::close(w.results);
      ::close(w.commands);
      if (w.in_flight >= 0 && InterruptSignal() != 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        // told to stop before it read its next item: that item never started
        on_result(NotStartedResult(*pending[static_cast<size_t>(w.in_flight)].item));
        w.in_flight = -1;
      } else if (w.in_flight >= 0) {
        const Pending& p = pending[static_cast<size_t>(w.in_flight)];
        on_result(ErrorResult(*p.item,
                              "worker: render process " + std::to_string(w.pid) + " " + DescribeWaitStatus(status) +
                                  " while rendering this item",
                              p.prepare_s));
        w.in_flight = -1;
      }
    }
    // Items still queued when no worker is left (every worker died).
    bool any_alive = false;
    for (const Worker& w : workers) any_alive = any_alive || w.alive;
    if (!any_alive) {
      while (!queue.empty()) {
        const Pending& p = pending[static_cast<size_t>(queue.front())];
        queue.pop_front();
        on_result(ErrorResult(*p.item, "worker: no render process left to render this item", p.prepare_s));
      }
    }
  }
}

}  // namespace

BatchReport RunBatch(const BatchParams& params) {
  if (params.jobs < 1) {
    throw Error("batch.params", "render processes must be at least 1, got " + std::to_string(params.jobs),
                {.field = "jobs"});
  }
  if (params.output_dir.empty()) throw Error("batch.params", "no output folder given", {.field = "output_dir"});
  const Manifest manifest = ReadManifest(params.manifest_path);
  std::error_code ec;
  fs::create_directories(params.output_dir, ec);
  if (ec) throw Error("io.write", "cannot create output folder: " + ec.message(), {.file = params.output_dir});
  // One batch at a time per folder; then whatever killed runs left there (staging folders, temporaries) is
  // nobody's and goes before anything is read or rendered.
  const OutputFolderLock lock(params.output_dir);
  std::vector<std::string> ids;
  for (const BatchItem& item : manifest.items) ids.push_back(item.id);
  RemoveLeftovers(params.output_dir, ids);

  BatchReport report;
  report.manifest = manifest.path;
  report.manifest_fingerprint = manifest.fingerprint;
  report.manifest_items = static_cast<int>(manifest.items.size());
  report.shard = params.shard;

  std::vector<const BatchItem*> mine;
  for (const BatchItem& item : manifest.items) {
    if (params.shard.Owns(item.index)) mine.push_back(&item);
  }
  std::vector<std::optional<ItemResult>> results(manifest.items.size());
  size_t done = 0;
  auto record = [&](ItemResult r) {
    ++done;
    if (params.progress) {
      std::fprintf(stderr, "[batch %zu/%zu] %s\n", done, mine.size(), DescribeResult(r).c_str());
    }
    const size_t k = static_cast<size_t>(r.index);
    results[k] = std::move(r);
  };
  if (params.progress) {
    std::fprintf(stderr, "[batch] %s: %zu of %zu items in shard %s\n", manifest.path.c_str(), mine.size(),
                 manifest.items.size(), params.shard.Name().c_str());
  }

  // The batch runs items in parallel, not the predictor: with Eigen's default (one OpenMP thread per core) the
  // first prediction leaves a libgomp pool thread in this process, and fork() would copy its state into every
  // render process. One thread means libgomp never starts that pool, so the workers are forked from a process
  // with a single thread (checked: 2 threads in the parent at fork time before this, 1 after).
  predictor::SetComputeThreads(1);

  // 1. resume, 2. prepare (speech + predictions), all before any GL context exists. One predictor and library for
  // every item; the render processes inherit them and share a scene and the clips' lags among their own items.
  const auto resources = std::make_shared<pipeline::RenderResources>();
  const auto prepare_start = Clock::now();
  std::vector<Pending> pending;
  for (const BatchItem* item : mine) {
    if (InterruptSignal() != 0) {
      record(NotStartedResult(*item));
      continue;
    }
    const std::string dir = (fs::path(params.output_dir) / item->id).string();
    if (params.resume) {
      if (std::optional<ItemResult> complete = CompleteResult(*item, dir)) {
        record(std::move(*complete));
        continue;
      }
    }
    const auto start = Clock::now();
    Pending p;
    p.item = item;
    try {
      p.job = ItemJob(*item, params.output_dir, params.verbose);
      p.job.resources = resources;
      p.prepared = pipeline::PrepareSpeechAndPrediction(p.job);
    } catch (const std::exception& e) {
      record(InterruptSignal() != 0 ? NotStartedResult(*item)
                                    : ErrorResult(*item, std::string("prepare: ") + e.what(), SecondsSince(start)));
      continue;
    }
    p.prepare_s = SecondsSince(start);
    pending.push_back(std::move(p));
  }
  const int jobs = static_cast<int>(std::min<size_t>(static_cast<size_t>(params.jobs), pending.size()));
  if (params.progress && !pending.empty()) {
    std::fprintf(stderr, "[batch] prepared %zu items in %.1f s; rendering with %d process%s\n", pending.size(),
                 SecondsSince(prepare_start), jobs, jobs == 1 ? "" : "es");
  }

  // 3. render.
  if (jobs <= 1 || InterruptSignal() != 0) {
    for (const Pending& p : pending) record(InterruptSignal() != 0 ? NotStartedResult(*p.item) : RenderOne(p));
  } else {
    RenderInWorkers(pending, jobs, record);
  }
  if (params.verbose)
    std::fprintf(stderr, "[batch] %s\n", pipeline::DescribeResourcesStats(resources->stats()).c_str());

  for (const BatchItem* item : mine) {
    const size_t k = static_cast<size_t>(item->index);
    report.items.push_back(results[k] ? std::move(*results[k]) : ErrorResult(*item, "batch: no result", 0.0));
  }
  WriteFileAtomic((fs::path(params.output_dir) / "batch.json").string(), ReportToJson(report).dump(2) + "\n");
  return report;
}

}  // namespace gesture::batch
