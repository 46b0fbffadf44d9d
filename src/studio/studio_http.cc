#include "studio/studio_http.h"

#include <httplib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "studio/clip_editor.h"
#include "studio/web_assets.h"

namespace gesture::studio {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void SendError(httplib::Response& res, int status, const std::string& id, const std::string& message,
               const std::string& field = "") {
  json error = {{"id", "gesture." + id}, {"message", message}};
  if (!field.empty()) error["field"] = field;
  res.status = status;
  res.set_content(ClientJson({{"error", error}}) + "\n", "application/json");
}

json IssuesJson(const std::vector<Error>& issues) {
  json out = json::array();
  for (const Error& issue : issues)
    out.push_back({{"id", "gesture." + issue.id()}, {"field", issue.where().field}, {"message", issue.message()}});
  return out;
}

void SendError(httplib::Response& res, const Error& e) {
  json error = {{"id", "gesture." + e.id()}, {"message", e.message()}};
  if (!e.where().field.empty()) error["field"] = e.where().field;
  if (!e.where().file.empty()) error["file"] = e.where().file;
  if (e.where().line > 0) error["line"] = e.where().line;
  if (const auto* rejected = dynamic_cast<const ClipRejected*>(&e)) error["issues"] = IssuesJson(rejected->issues());
  res.status = HttpStatusFor(e.id());
  res.set_content(ClientJson({{"error", error}}) + "\n", "application/json");
}

void SendJson(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(ClientJson(body) + "\n", "application/json");
}

std::string ContentTypeOf(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".mp4") return "video/mp4";
  if (ext == ".wav") return "audio/wav";
  if (ext == ".vtt") return "text/vtt; charset=utf-8";
  if (ext == ".bml") return "application/xml";
  return "text/plain; charset=utf-8";  // csv, bvh, md: shown, never run
}

json ParseBody(const httplib::Request& req) { return ParseJsonText(req.body, "request body", "studio.json"); }

// Runs a handler, turning every gesture::Error into its JSON answer.
template <typename F>
void Guarded(httplib::Response& res, F&& handler) {
  try {
    handler();
  } catch (const Error& e) {
    SendError(res, e);
  } catch (const json::exception&) {
    // Only a field of an unexpected type gets here; nlohmann's own text would name none of ours.
    SendError(res, 400, "studio.request", "a field of the request has the wrong type (docs/studio.md, \"API\")");
  } catch (const std::exception& e) {
    SendError(res, 500, "studio.internal", e.what());
  }
}

// Host names a page may use to reach a server bound to a local address.
bool HostAllowed(const std::string& host_header, const std::string& bound_host) {
  if (bound_host == "0.0.0.0" || bound_host == "::") return true;  // deliberately served to the network
  if (host_header.empty()) return true;                            // HTTP/1.0 clients; no browser omits it
  std::string host = host_header;
  if (host.front() == '[') {
    host = host.substr(0, host.find(']') + 1);
  } else if (const size_t colon = host.rfind(':'); colon != std::string::npos) {
    host = host.substr(0, colon);
  }
  return host == "127.0.0.1" || host == "localhost" || host == "[::1]" || host == bound_host ||
         "[" + bound_host + "]" == host;
}

std::optional<JobRecord> FindJob(const RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  const std::string id_text = req.matches[1];
  std::optional<JobRecord> record;
  if (id_text.size() < 9) record = c.queue.Find(std::stoi(id_text));
  if (!record) SendError(res, 404, "studio.not_found", "no render " + id_text + " in this studio session", "id");
  return record;
}

void ServeRenderFile(const RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  const std::optional<JobRecord> record = FindJob(c, req, res);
  if (!record) return;
  const std::string canonical = ResolveInsideFolder(record->folder, req.matches[2]);
  std::error_code ec;
  if (!fs::is_regular_file(canonical, ec)) {
    SendError(res, 404, "studio.not_found",
              "render " + std::to_string(record->id) + " has no file '" + std::string(req.matches[2]) + "'", "path");
    return;
  }
  res.set_header("Cache-Control", "no-store");
  res.set_content(ReadFile(canonical), ContentTypeOf(canonical));
}

void PostRender(const RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  json body = ParseBody(req);
  if (body.is_object()) {
    if (!body.contains("mapping") && !c.default_mapping.empty()) body["mapping"] = c.default_mapping;
    if (!body.contains("model") && !c.default_model.empty()) body["model"] = c.default_model;
  }
  RenderRequest request = ParseRenderRequest(body, c.paths);
  const std::optional<int> id = c.queue.Submit(std::move(request), "request");
  if (!id) {
    res.set_header("Retry-After", "2");
    SendError(res, 503, "studio.queue_full",
              "the render queue is full (" + std::to_string(c.queue.params().max_queued) +
                  " waiting); try again when one finishes");
    return;
  }
  SendJson(res, 202, {{"id", *id}, {"status_url", "/api/render/" + std::to_string(*id)}});
}

// The body of PUT /api/clip and POST /api/clip/preview: {name, clip, mapping?, stroke_follows_peak?}.
struct ClipEdit {
  std::shared_ptr<const animation::Library> library;
  std::string name;
  json clip;
  ClipSaveParams params;
};

ClipEdit ParseClipEdit(const RouteContext& c, const httplib::Request& req) {
  const json body = ParseBody(req);
  if (!body.is_object() || !body.contains("name") || !body["name"].is_string() || !body.contains("clip"))
    throw Error("studio.request", "expected {\"name\": CLIP, \"clip\": {...}, \"mapping\"?: PATH}", {.field = "name"});
  for (const auto& [key, value] : body.items())
    if (key != "name" && key != "clip" && key != "mapping" && key != "stroke_follows_peak")
      throw Error("studio.request", "unknown field (known: name, clip, mapping, stroke_follows_peak)", {.field = key});
  if (body.contains("mapping") && !body["mapping"].is_string())
    throw Error("studio.request", "expected the mapping's path as a string", {.field = "mapping"});
  if (body.contains("stroke_follows_peak") && !body["stroke_follows_peak"].is_boolean())
    throw Error("studio.request", "expected true or false", {.field = "stroke_follows_peak"});
  return {.library = c.load_mapping(body.value("mapping", std::string())),
          .name = body["name"],
          .clip = body["clip"],
          .params = {.stroke_follows_peak = body.value("stroke_follows_peak", false)}};
}

void PutClip(const RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  const ClipEdit edit = ParseClipEdit(c, req);
  const SavedClip saved = SaveEditedClip(*edit.library, edit.name, edit.clip, edit.params, c.paths);
  c.hub.Publish("clip_saved", {{"name", edit.name}, {"file", saved.file}});
  SendJson(res, 200, {{"saved", edit.name}, {"file", saved.file}, {"sync", {{"stroke", saved.clip.sync().stroke}}}});
}

// What a save would check, without writing: the edited clip's curves as the player samples them and lint's issues.
void PreviewClip(const RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  const ClipEdit edit = ParseClipEdit(c, req);
  const EditedClip checked = CheckEditedClip(*edit.library, edit.name, edit.clip, edit.params);
  json out = ClipCurves(checked.clip, edit.library->robot());
  out["issues"] = IssuesJson(checked.issues);
  out["valid"] = checked.issues.empty();
  SendJson(res, 200, out);
}

void StreamEvents(const RouteContext& c, const httplib::Request& req, httplib::Response& res) {
  if (c.event_streams.fetch_add(1) >= c.params.max_event_streams) {
    --c.event_streams;
    SendError(res, 503, "studio.busy",
              "too many open event streams (" + std::to_string(c.params.max_event_streams) + "); close another page");
    return;
  }
  auto after = std::make_shared<uint64_t>(0);
  const std::string last = req.has_header("Last-Event-ID") ? req.get_header_value("Last-Event-ID")
                                                           : req.get_param_value("after");
  if (!last.empty() && last.size() < 19 && last.find_first_not_of("0123456789") == std::string::npos)
    *after = std::stoull(last);
  else *after = c.hub.last_seq();  // a new page wants what happens from now on
  auto greeted = std::make_shared<bool>(false);
  EventHub* hub = &c.hub;
  std::atomic<int>* streams = &c.event_streams;
  res.set_header("Cache-Control", "no-store");
  res.set_chunked_content_provider(
      "text/event-stream",
      [hub, after, greeted](size_t, httplib::DataSink& sink) {
        if (!*greeted) {
          *greeted = true;
          const std::string hello = "retry: 1000\n: connected\n\n";
          return sink.write(hello.data(), hello.size());
        }
        const std::vector<StudioEvent> events = hub->WaitAfter(*after, std::chrono::seconds(10));
        if (hub->closed()) {
          sink.done();
          return true;
        }
        if (events.empty()) {
          const std::string ping = ": keep-alive\n\n";
          return sink.write(ping.data(), ping.size());
        }
        for (const StudioEvent& e : events) {
          const std::string text = e.ToSse();
          if (!sink.write(text.data(), text.size())) return false;
          *after = e.seq;
        }
        return true;
      },
      [streams](bool) { --*streams; });
}

}  // namespace

int HttpStatusFor(const std::string& id) {
  if (id == "studio.request" || id == "studio.json") return 400;
  if (id == "studio.path" || id == "studio.host") return 403;
  if (id == "studio.not_found" || id == "studio.clip") return 404;
  if (id == "studio.method") return 405;
  if (id == "studio.too_large") return 413;
  if (id == "studio.content_type") return 415;
  if (id == "studio.queue_full" || id == "studio.busy") return 503;
  return 422;
}

void RegisterRoutes(httplib::Server& http, const RouteContext& context) {
  const RouteContext& c = context;  // owned by StudioServer, which outlives the server's handlers
  http.set_payload_max_length(c.params.max_body_bytes);
  http.set_pre_routing_handler([&c](const httplib::Request& req, httplib::Response& res) {
    if (!HostAllowed(req.get_header_value("Host"), c.params.host)) {
      SendError(
          res, 403, "studio.host",
          "Host '" + req.get_header_value("Host") + "' is not this machine (the studio answers local pages only)");
      return httplib::Server::HandlerResponse::Handled;
    }
    if ((req.method == "POST" || req.method == "PUT") &&
        req.get_header_value("Content-Type").rfind("application/json", 0) != 0) {
      SendError(res, 415, "studio.content_type", "send the body as Content-Type: application/json", "Content-Type");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413)
      SendError(res, 413, "studio.too_large", "the request body is larger than the studio accepts", "body");
    else if (res.status == 404)
      SendError(res, 404, "studio.not_found", "no such page or API route: " + req.method + " " + req.path);
    else SendError(res, res.status, "studio.http", "HTTP " + std::to_string(res.status));
  });
  if (c.params.log_requests) {
    http.set_logger([](const httplib::Request& req, const httplib::Response& res) {
      std::fprintf(stderr, "[studio] %s %s %s %d %zu B\n", req.remote_addr.c_str(), req.method.c_str(),
                   req.path.c_str(), res.status, res.body.size());
    });
  }

  http.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(kStudioHtml), "text/html; charset=utf-8");
  });
  http.Get("/studio.js", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(kStudioJs), "text/javascript; charset=utf-8");
  });
  http.Get("/api/status", [&c](const httplib::Request&, httplib::Response& res) {
    Guarded(res, [&] { SendJson(res, 200, c.status()); });
  });
  http.Get("/api/renders", [&c](const httplib::Request&, httplib::Response& res) {
    json list = json::array();
    for (const JobRecord& r : c.queue.Recent(50)) {
      json j = r.ToJson();
      for (const char* heavy : {"timing", "timing_b", "changes", "grid"}) j.erase(heavy);
      list.push_back(j);
    }
    SendJson(res, 200, {{"renders", list}});
  });
  http.Post("/api/render", [&c](const httplib::Request& req, httplib::Response& res) {
    Guarded(res, [&] { PostRender(c, req, res); });
  });
  http.Get(R"(/api/render/(\d+))", [&c](const httplib::Request& req, httplib::Response& res) {
    Guarded(res, [&] {
      if (const std::optional<JobRecord> record = FindJob(c, req, res)) SendJson(res, 200, record->ToJson());
    });
  });
  http.Get(R"(/api/render/(\d+)/(.+))", [&c](const httplib::Request& req, httplib::Response& res) {
    Guarded(res, [&] { ServeRenderFile(c, req, res); });
  });
  http.Get("/api/events", [&c](const httplib::Request& req, httplib::Response& res) { StreamEvents(c, req, res); });
  http.Get("/api/mapping", [&c](const httplib::Request& req, httplib::Response& res) {
    Guarded(res, [&] { SendJson(res, 200, MappingForEditor(*c.load_mapping(req.get_param_value("mapping")))); });
  });
  http.Get("/api/clip", [&c](const httplib::Request& req, httplib::Response& res) {
    Guarded(res, [&] {
      if (!req.has_param("name"))
        throw Error("studio.request", "give the clip's name: /api/clip?name=joy_high", {.field = "name"});
      SendJson(res, 200, ClipForEditor(*c.load_mapping(req.get_param_value("mapping")), req.get_param_value("name")));
    });
  });
  http.Put("/api/clip",
           [&c](const httplib::Request& req, httplib::Response& res) { Guarded(res, [&] { PutClip(c, req, res); }); });
  http.Post("/api/clip/preview", [&c](const httplib::Request& req, httplib::Response& res) {
    Guarded(res, [&] { PreviewClip(c, req, res); });
  });
  const auto not_allowed = [](const httplib::Request& req, httplib::Response& res) {
    SendError(res, 405, "studio.method",
              req.method + " is not used by the studio (GET, POST /api/render and /api/clip/preview, PUT /api/clip)");
  };
  http.Delete(".*", not_allowed);
  http.Patch(".*", not_allowed);
  http.Options(".*", not_allowed);  // no CORS preflight is ever granted
}

}  // namespace gesture::studio
