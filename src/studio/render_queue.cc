#include "studio/render_queue.h"

#include <chrono>

#include "core/error.h"

namespace gesture::studio {

namespace {

double NowS() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

const char* JobStatusName(JobStatus status) {
  switch (status) {
    case JobStatus::kQueued: return "queued";
    case JobStatus::kRunning: return "running";
    case JobStatus::kDone: return "done";
    case JobStatus::kFailed: return "failed";
  }
  return "failed";
}

nlohmann::json JobRecord::ToJson() const {
  nlohmann::json j = {{"id", id},
                      {"kind", JobKindName(request.kind)},
                      {"status", JobStatusName(status)},
                      {"request", RenderRequestToJson(request)},
                      {"trigger", trigger},
                      {"files", files},
                      {"files_url", "/api/render/" + std::to_string(id) + "/"},
                      {"wait_s", wait_s},
                      {"wall_s", wall_s},
                      {"timing", nullptr},
                      {"error", nullptr}};
  for (const auto& [key, value] : result.items()) j[key] = value;
  if (status == JobStatus::kFailed) {
    j["error"] = {{"id", "gesture." + error_id}, {"message", error_message}};
    if (!error_field.empty()) j["error"]["field"] = error_field;
  }
  return j;
}

RenderQueue::RenderQueue(RenderQueueParams params, Runner runner, OnUpdate on_update)
    : params_(std::move(params)),
      runner_(std::move(runner)),
      on_update_(std::move(on_update)),
      start_s_(NowS()),
      next_id_(params_.first_id) {
  for (int i = 0; i < std::max(1, params_.workers); ++i) workers_.emplace_back([this] { Work(); });
}

RenderQueue::~RenderQueue() { Shutdown(); }

std::optional<int> RenderQueue::Submit(RenderRequest request, std::string trigger) {
  JobRecord snapshot;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || waiting_.size() >= params_.max_queued) return std::nullopt;
    JobRecord record;
    record.id = next_id_++;
    record.request = std::move(request);
    record.trigger = std::move(trigger);
    record.folder = params_.output_dir + "/" + std::to_string(record.id);
    record.queued_at_s = NowS() - start_s_;
    snapshot = record;
    records_[record.id] = std::move(record);
    waiting_.push_back(snapshot.id);
    while (records_.size() > params_.history_limit) {
      const auto oldest = records_.begin();
      if (oldest->second.status == JobStatus::kQueued || oldest->second.status == JobStatus::kRunning) break;
      records_.erase(oldest);
    }
  }
  work_cv_.notify_one();
  if (on_update_) on_update_(snapshot);
  return snapshot.id;
}

std::optional<JobRecord> RenderQueue::Find(int id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = records_.find(id);
  if (it == records_.end()) return std::nullopt;
  return it->second;
}

std::vector<JobRecord> RenderQueue::Recent(size_t count) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<JobRecord> out;
  for (auto it = records_.rbegin(); it != records_.rend() && out.size() < count; ++it) out.push_back(it->second);
  return out;
}

bool RenderQueue::HasQueued(const std::string& trigger_prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const int id : waiting_)
    if (records_.at(id).trigger.rfind(trigger_prefix, 0) == 0) return true;
  return false;
}

size_t RenderQueue::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return waiting_.size();
}

size_t RenderQueue::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_;
}

void RenderQueue::Update(int id, const std::function<void(JobRecord&)>& change) {
  JobRecord snapshot;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    JobRecord& record = records_.at(id);
    change(record);
    snapshot = record;
  }
  if (on_update_) on_update_(snapshot);
}

void RenderQueue::Work() {
  for (;;) {
    int id = 0;
    JobRecord job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_cv_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
      if (stopping_) return;
      id = waiting_.front();
      waiting_.pop_front();
      ++running_;
    }
    const double started = NowS();
    Update(id, [&](JobRecord& r) {
      r.status = JobStatus::kRunning;
      r.wait_s = started - start_s_ - r.queued_at_s;
      job = r;
    });
    try {
      runner_(job);
      job.status = JobStatus::kDone;
    } catch (const Error& e) {
      job.status = JobStatus::kFailed;
      job.error_id = e.id();
      job.error_message = e.message();
      job.error_field = e.where().field;
      if (!e.where().file.empty()) job.error_message = FormatLocation(e.where()) + ": " + e.message();
    } catch (const std::exception& e) {
      job.status = JobStatus::kFailed;
      job.error_id = "studio.render";
      job.error_message = e.what();
    }
    job.wall_s = NowS() - started;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
    }
    Update(id, [&](JobRecord& r) { r = job; });
  }
}

void RenderQueue::Shutdown() {
  std::vector<int> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    dropped.assign(waiting_.begin(), waiting_.end());
    waiting_.clear();
  }
  work_cv_.notify_all();
  for (const int id : dropped) {
    Update(id, [](JobRecord& r) {
      r.status = JobStatus::kFailed;
      r.error_id = "studio.shutdown";
      r.error_message = "the studio stopped before this render started";
    });
  }
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
  std::lock_guard<std::mutex> lock(mutex_);
  workers_.clear();
}

}  // namespace gesture::studio
