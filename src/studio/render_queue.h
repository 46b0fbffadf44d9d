// The studio's renders: a bounded queue in front of a fixed set of worker threads (one per core by default).
// Submit() answers at once with an id, or refuses when the queue is full (the API answers 503); each job's record
// goes queued -> running -> done | failed, and every change is reported through `on_update` (the event hub).
//
//   RenderQueue queue({.workers = 2, .max_queued = 8}, run_job, publish);
//   std::optional<int> id = queue.Submit(request, "request");  // nullopt: full
//   std::optional<JobRecord> record = queue.Find(*id);
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "studio/render_request.h"

namespace gesture::studio {

enum class JobStatus { kQueued, kRunning, kDone, kFailed };
const char* JobStatusName(JobStatus status);

struct JobRecord {
  int id = 0;
  RenderRequest request;
  std::string trigger;  // "request", or "file change: animations/joy_high.json"
  JobStatus status = JobStatus::kQueued;
  std::string folder;              // the render folder (absolute)
  nlohmann::json result;           // filled by the runner: {"timing": ...} and what the kind adds
  std::vector<std::string> files;  // relative to folder
  std::string error_id, error_message, error_field;
  double queued_at_s = 0.0;  // seconds since the queue started
  double wait_s = 0.0;       // queued -> running
  double wall_s = 0.0;       // running -> done/failed

  // The API's view (docs/studio.md): id, kind, status, request, trigger, files, error, timing, ...
  nlohmann::json ToJson() const;
};

struct RenderQueueParams {
  int workers = 2;        // renders at once
  size_t max_queued = 8;  // waiting renders beyond the running ones; one more is refused
  int first_id = 1;
  std::string output_dir;      // each job renders into <output_dir>/<id>
  size_t history_limit = 500;  // records kept in memory (the folders stay on disk)
};

class RenderQueue {
 public:
  // Runs one job: fills record.result and record.files; throws gesture::Error (or anything) on failure.
  using Runner = std::function<void(JobRecord& record)>;
  using OnUpdate = std::function<void(const JobRecord& record)>;

  RenderQueue(RenderQueueParams params, Runner runner, OnUpdate on_update);
  ~RenderQueue();  // Shutdown()
  RenderQueue(const RenderQueue&) = delete;
  RenderQueue& operator=(const RenderQueue&) = delete;

  // nullopt when max_queued jobs are already waiting, or after Shutdown().
  std::optional<int> Submit(RenderRequest request, std::string trigger);
  std::optional<JobRecord> Find(int id) const;
  // The newest `count` records, newest first.
  std::vector<JobRecord> Recent(size_t count) const;
  // Whether a job with this trigger prefix is still waiting (so a burst of file changes queues one re-render).
  bool HasQueued(const std::string& trigger_prefix) const;
  size_t queued() const;
  size_t running() const;
  const RenderQueueParams& params() const { return params_; }
  // Refuses new jobs, drops the waiting ones (failed, "studio.shutdown") and waits for the running ones.
  void Shutdown();

 private:
  void Work();
  void Update(int id, const std::function<void(JobRecord&)>& change);

  const RenderQueueParams params_;
  const Runner runner_;
  const OnUpdate on_update_;
  const double start_s_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;
  std::deque<int> waiting_;
  std::map<int, JobRecord> records_;
  int next_id_;
  size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace gesture::studio
