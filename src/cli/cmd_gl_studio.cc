// gesture studio: the local web app for prototyping mappings (studio/studio_server.h, docs/studio.md).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/usage_error.h"
#include "core/interrupt.h"
#include "studio/studio_server.h"

namespace gesture::cli {
namespace {

struct StudioOptions {
  studio::StudioParams params;
  bool quiet = false;
};

void RunStudio(const StudioOptions& o) {
  studio::StudioParams params = o.params;
  params.log_requests = !o.quiet;
  params.version = GESTURE_VERSION;
  studio::StudioServer server(params);
  server.Bind();
  std::fprintf(stderr, "[studio] serving %s (renders in %s); Ctrl-C stops\n", server.url().c_str(),
               params.output_dir.empty() ? "renders/studio" : params.output_dir.c_str());
  // SIGINT/SIGTERM only record the signal (core/interrupt.h): this thread turns it into a stop; the running
  // renders see the same signal and discard their staging folders.
  std::atomic<bool> served{false};
  std::thread stopper([&] {
    while (!served && InterruptSignal() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.Stop();
  });
  server.Serve();
  served = true;
  stopper.join();
  if (InterruptSignal() != 0) {
    throw ExitCode{128 + InterruptSignal(), "[studio] stopped by signal " + std::to_string(InterruptSignal())};
  }
}

void AddStudioOptions(CLI::App& command, StudioOptions& o) {
  command.description(
      "Serve the gesture studio, a local web app for prototyping emotion-to-animation mappings: type a sentence,\n"
      "render it, see the video, timeline and stroke offsets; A/B two mappings; render the emotion x bin grid;\n"
      "edit a clip's keyframes and save it (checked with lint's rules first). When the mapping, a clip or the\n"
      "URDF changes on disk, the last render runs again and the page updates itself. The page and its JSON API\n"
      "are described in docs/studio.md. Binds to 127.0.0.1 by default and serves only its roots.");
  command.add_option("--host", o.params.host, "Address to listen on (0.0.0.0 exposes it to the network)")
      ->capture_default_str();
  AddNumber(command, "--port", o.params.port, "Port (0: any free port, printed at start)", {0, 65535});
  RequireExistingFile(command.add_option("--mapping", o.params.mapping,
                                         "The page's default mapping (default animations/library.json)"));
  command.add_option("--model", o.params.model, "The page's default model: a model folder or 'baseline'");
  command.add_option("-o,--output", o.params.output_dir,
                     "Folder for the renders, one sub-folder each "
                     "(default renders/studio)");
  command.add_option("--root", o.params.roots,
                     "Another folder requests may read and write (repeatable; the data root, the output folder and "
                     "the --mapping folder always are)");
  AddNumber(command, "--workers", o.params.workers, "Renders at once (default: one per core)", {0, 64});
  AddNumber(command, "--queue", o.params.max_queued, "Waiting renders before the API answers 503", {1, 1000});
  command.add_flag("--quiet", o.quiet, "No request log on stderr");
}

const Registrar kRegistrar("studio", "local web app: live re-render, A/B, grid and clip editing", &AddStudioOptions,
                           &RunStudio);

}  // namespace
}  // namespace gesture::cli
