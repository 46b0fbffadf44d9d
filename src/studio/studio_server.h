// Module studio: `gesture studio`, a local web app for prototyping mappings: JSON API, render queue, live re-render.
// The studio server (docs/studio.md): the page, a JSON API under it, a bounded render queue, server-sent events,
// and a file watcher that renders the last render again when its mapping, a clip or the URDF changes on disk.
//
//   StudioParams params;                       // 127.0.0.1, port 8765, output renders/studio
//   StudioServer server(params);
//   int port = server.Bind();                  // throws Error "studio.bind"
//   server.Serve();                            // until Stop() (another thread, or SIGINT through the CLI)
//
// Security defaults: it binds to 127.0.0.1; answers only requests whose Host header names a local address (a web
// page elsewhere cannot reach it through DNS rebinding); POST and PUT must be application/json (a cross-site
// form cannot send that without a preflight, which is never granted); request paths and files stay inside the
// roots (PathPolicy); bodies over max_body_bytes get 413. Every error answer is JSON with the error id.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gesture::studio {

struct StudioParams {
  std::string host = "127.0.0.1";
  int port = 8765;                  // 0: any free port (Bind() returns it)
  std::string output_dir;           // "" = renders/studio under the data root
  std::string mapping;              // the page's default mapping ("" = animations/library.json)
  std::string model;                // the page's default model ("" = the default model)
  std::vector<std::string> roots;   // folders beyond the data root and output_dir that requests may name
  int workers = 0;                  // renders at once; 0 = one per core
  size_t max_queued = 8;            // waiting renders; one more is answered 503
  size_t max_body_bytes = 1 << 20;  // larger request bodies are answered 413
  int max_event_streams = 8;        // open /api/events connections; one more is answered 503
  int watch_poll_ms = 250;          // file watcher; 0 = off
  bool log_requests = true;         // one line per request on stderr
  std::string version;              // for GET /api/status
};

class StudioServer {
 public:
  explicit StudioServer(StudioParams params);
  ~StudioServer();
  StudioServer(const StudioServer&) = delete;
  StudioServer& operator=(const StudioServer&) = delete;

  // Binds host:port and returns the port. Throws Error "studio.bind" (in use, bad host).
  int Bind();
  // Serves until Stop(); then drops waiting renders and waits for the running ones.
  void Serve();
  // Thread-safe; Serve() returns soon after.
  void Stop();
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gesture::studio
