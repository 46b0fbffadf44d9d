// The studio's HTTP surface (docs/studio.md, "API" and "Security"): the routes, the checks every request passes
// before them (Host, Content-Type), the error answers (JSON with the error id, a 4xx status per id) and the
// request log. StudioServer owns the state; this file only maps requests onto it.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "animation/library.h"
#include "studio/event_hub.h"
#include "studio/path_policy.h"
#include "studio/render_queue.h"
#include "studio/studio_server.h"

namespace httplib {
class Server;
}

namespace gesture::studio {

struct RouteContext {
  const StudioParams& params;
  const PathPolicy& paths;
  EventHub& hub;
  RenderQueue& queue;
  std::atomic<int>& event_streams;
  const std::string& default_mapping;
  const std::string& default_model;
  std::function<std::shared_ptr<const animation::Library>(const std::string& mapping)> load_mapping;  // "" = default
  std::function<nlohmann::json()> status;
};

void RegisterRoutes(httplib::Server& http, const RouteContext& context);

// The HTTP status for an error id: studio.request/json 400, studio.path/host 403, studio.not_found/clip 404,
// studio.method 405, studio.content_type 415, studio.too_large 413, studio.queue_full/busy 503, every data error
// (library.*, clip.*, studio.clip_invalid,
// ...) 422.
int HttpStatusFor(const std::string& error_id);

}  // namespace gesture::studio
