// A render's speed figures: audio and wall seconds, frames and the stage times of RenderOutputs, as the one
// `[stages]` line `gesture render` prints and as the JSON file of `gesture render --stats-json FILE`
// (docs/rendering.md, "Stage times").
//
//   RenderStats stats = StatsOf(job, outputs, wall_seconds);
//   std::fprintf(stderr, "%s\n", StagesLine(stats).c_str());
//   WriteRenderStats("stats.json", stats);   // atomic
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "pipeline/render_job.h"

namespace gesture::pipeline {

struct RenderStats {
  std::string quality;  // draft, review, final
  int width = 0;
  int height = 0;
  double fps = 0.0;
  bool video = true;
  double audio_seconds = 0.0;
  double wall_seconds = 0.0;  // the whole job (speech to commit), or what the caller measured around it
  int frames = 0;
  StageSeconds stages;
};

// wall_seconds <= 0: the job's own total (RenderOutputs::total_seconds).
RenderStats StatsOf(const RenderJob& job, const RenderOutputs& outputs, double wall_seconds = 0.0);

// The stages in the order they run, then encode (parallel): (name, seconds). The names are the JSON keys.
std::vector<std::pair<std::string, double>> StageList(const StageSeconds& stages);

// "[stages] wall 2.95 s for 8.62 s audio (0.34): speech 0.21 (7%), predict ..., encode 1.10 (parallel)"
std::string StagesLine(const RenderStats& stats);

// The --stats-json layout (format "gesture-render-stats", version 1).
nlohmann::ordered_json RenderStatsToJson(const RenderStats& stats);
// Throws Error "io.write".
void WriteRenderStats(const std::string& path, const RenderStats& stats);

}  // namespace gesture::pipeline
