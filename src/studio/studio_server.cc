#include "studio/studio_server.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "animation/library.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "pipeline/render_job.h"
#include "pipeline/render_resources.h"
#include "studio/clip_editor.h"
#include "studio/event_hub.h"
#include "studio/file_watch.h"
#include "studio/job_runner.h"
#include "studio/path_policy.h"
#include "studio/render_queue.h"
#include "studio/studio_http.h"

// Last: httplib.h includes <resolv.h>, whose `_res` macro breaks Eigen's headers (a parameter of that name) when
// they come after it.
#include <httplib.h>

namespace gesture::studio {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The first render id: one past the highest numbered folder already in the output folder, so a restarted studio
// never writes over an earlier session's renders.
int FirstFreeId(const std::string& output_dir) {
  int highest = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(output_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.empty() && name.size() < 9 && name.find_first_not_of("0123456789") == std::string::npos)
      highest = std::max(highest, std::stoi(name));
  }
  return highest + 1;
}

int DefaultWorkers() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

}  // namespace

struct StudioServer::Impl {
  explicit Impl(StudioParams p)
      : params(std::move(p)),
        output_dir(params.output_dir.empty() ? DataPath("renders/studio") : params.output_dir),
        paths(Roots(params, output_dir)),
        queue(
            {.workers = params.workers > 0 ? params.workers : DefaultWorkers(),
             .max_queued = params.max_queued,
             .first_id = FirstFreeId(paths.Resolve(output_dir, "output")),
             .output_dir = paths.Resolve(output_dir, "output")},
            [this](JobRecord& record) { Run(record); }, [this](const JobRecord& record) { OnUpdate(record); }),
        watcher({.poll_ms = params.watch_poll_ms},
                [this](const std::vector<std::string>& changed) { OnFilesChanged(changed); }) {
    default_mapping = params.mapping.empty() ? "" : paths.Resolve(params.mapping, "mapping");
    default_model = params.model.empty() || params.model == "baseline" ? params.model
                                                                       : paths.Resolve(params.model, "model");
  }

  static std::vector<std::string> Roots(const StudioParams& params, const std::string& output_dir) {
    std::vector<std::string> roots = {DataRoot(), output_dir};
    if (!params.mapping.empty()) roots.push_back(fs::absolute(params.mapping).parent_path().string());
    roots.insert(roots.end(), params.roots.begin(), params.roots.end());
    return roots;
  }

  void Run(JobRecord& record) {
    RunStudioJob(record, resources);
    if (params.log_requests) {
      std::fprintf(stderr, "[studio] %s %d done: %s\n", JobKindName(record.request.kind), record.id,
                   record.trigger.c_str());
    }
  }

  void OnUpdate(const JobRecord& record) {
    json event = {{"id", record.id},
                  {"kind", JobKindName(record.request.kind)},
                  {"status", JobStatusName(record.status)},
                  {"trigger", record.trigger},
                  {"wall_s", record.wall_s}};
    if (record.status == JobStatus::kFailed) event["error"] = record.ToJson()["error"];
    hub.Publish("render", event);
    if (record.status == JobStatus::kDone && record.request.kind == JobKind::kRender) {
      // The last finished render is the one a file change renders again.
      std::vector<std::string> files;
      try {
        files = WatchedFilesOf(record.request, *resources);
      } catch (const Error&) {
        return;  // the render just loaded this mapping; a failure here means it changed since, and will show
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        last_request = record.request;
      }
      watcher.Watch(files);
    }
  }

  void OnFilesChanged(const std::vector<std::string>& changed) {
    json names = json::array();
    for (const std::string& f : changed) names.push_back(DataRelativePath(f));
    hub.Publish("files_changed", {{"files", names}});
    std::optional<RenderRequest> request;
    {
      std::lock_guard<std::mutex> lock(mutex);
      request = last_request;
    }
    // One re-render waits at a time: it reads the files when it starts, so it sees every change before it.
    if (!request || queue.HasQueued("file change")) return;
    const std::optional<int> id = queue.Submit(*request, "file change: " + names.front().get<std::string>());
    if (!id) hub.Publish("queue_full", {{"trigger", "file change"}});
  }

  std::shared_ptr<const animation::Library> LoadMapping(const std::string& requested) const {
    pipeline::RenderJob job;
    job.mapping = requested.empty() ? default_mapping : paths.Resolve(requested, "mapping");
    job.resources = resources;
    return pipeline::JobLibrary(job);
  }

  json Status() const {
    json watched = json::array();
    for (const std::string& f : watcher.watched()) watched.push_back(DataRelativePath(f));
    return {{"version", params.version},
            {"roots", paths.roots()},
            {"output", DataRelativePath(queue.params().output_dir)},
            {"workers", queue.params().workers},
            {"queue", {{"queued", queue.queued()}, {"running", queue.running()}, {"limit", queue.params().max_queued}}},
            {"defaults",
             {{"mapping",
               DataRelativePath(default_mapping.empty() ? DataPath("animations/library.json") : default_mapping)},
              {"model", default_model}}},
            {"watching", watched},
            {"event_streams", {{"open", event_streams.load()}, {"limit", params.max_event_streams}}},
            {"resources", pipeline::DescribeResourcesStats(resources->stats())},
            {"limits", {{"text_bytes", kMaxTextBytes}, {"body_bytes", params.max_body_bytes}}}};
  }

  StudioParams params;
  // Loaded once for every render, the clip panel and the file watcher; reloaded when their files change.
  std::shared_ptr<pipeline::RenderResources> resources = std::make_shared<pipeline::RenderResources>();
  std::string output_dir;
  PathPolicy paths;
  std::string default_mapping, default_model;
  EventHub hub;
  RenderQueue queue;
  FileWatcher watcher;
  std::mutex mutex;
  std::optional<RenderRequest> last_request;
  std::atomic<int> event_streams{0};
  std::unique_ptr<RouteContext> routes;  // the handlers hold a reference to it
  httplib::Server http;
  int bound_port = 0;
};

StudioServer::StudioServer(StudioParams params) : impl_(std::make_unique<Impl>(std::move(params))) {
  Impl& s = *impl_;
  s.routes = std::make_unique<RouteContext>(
      RouteContext{.params = s.params,
                   .paths = s.paths,
                   .hub = s.hub,
                   .queue = s.queue,
                   .event_streams = s.event_streams,
                   .default_mapping = s.default_mapping,
                   .default_model = s.default_model,
                   .load_mapping = [&s](const std::string& m) { return s.LoadMapping(m); },
                   .status = [&s] { return s.Status(); }});
  RegisterRoutes(s.http, *s.routes);
  // Each open event stream holds a connection thread; these many more answer the API while every stream is open.
  const size_t threads = static_cast<size_t>(std::max(1, s.params.max_event_streams)) + 8;
  s.http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
}

StudioServer::~StudioServer() {
  Stop();
  impl_->queue.Shutdown();
}

int StudioServer::Bind() {
  Impl& s = *impl_;
  if (s.params.port < 0 || s.params.port > 65535)
    throw Error("studio.bind", "port must be in [0, 65535], got " + std::to_string(s.params.port), {.field = "port"});
  s.bound_port = s.params.port == 0 ? s.http.bind_to_any_port(s.params.host)
                                    : (s.http.bind_to_port(s.params.host, s.params.port) ? s.params.port : -1);
  if (s.bound_port <= 0) {
    throw Error("studio.bind",
                "cannot listen on " + s.params.host + ":" + std::to_string(s.params.port) +
                    " (in use, or not an address of this machine); try --port 0 for any free port",
                {.field = "port"});
  }
  return s.bound_port;
}

void StudioServer::Serve() {
  impl_->http.listen_after_bind();
  impl_->hub.Close();
  impl_->queue.Shutdown();
}

void StudioServer::Stop() {
  impl_->hub.Close();  // ends the event streams, which would otherwise hold their connections open
  impl_->http.stop();
}

std::string StudioServer::url() const {
  const std::string& host = impl_->params.host;
  return "http://" + (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" +
         std::to_string(impl_->bound_port) + "/";
}

}  // namespace gesture::studio
