// The pipeline's speed on a fixed utterance, for `gesture bench`: the main job run once per quality (draft, review,
// final) on the same speech and predictions, each into a folder under a temporary directory that is removed after,
// returning wall, audio and stage seconds (docs/rendering.md, "Stage times").
//
//   PipelineBenchResult r = BenchPipeline({});            // ~10 s utterance, 640x480, 30 fps, default model
//   for (const PipelineBenchRun& run : r.runs) std::printf("%s %.2f\n", run.stats.quality.c_str(),
//                                                            run.stats.wall_seconds / run.stats.audio_seconds);
#pragma once

#include <string>
#include <vector>

#include "core/emotion.h"
#include "pipeline/render_stats.h"
#include "render/renderer.h"

namespace gesture::pipeline {

// About 10 s of espeak-ng speech at 160 words per minute (the lead's 8.6 s sentence and one more clause).
inline constexpr const char* kBenchText =
    "When I was young, we climbed a huge mountain, and the view from the top was absolutely wonderful. We stayed "
    "there until the sun went down, and then we walked home.";

struct PipelineBenchParams {
  std::string text = kBenchText;
  Emotion emotion = Emotion::kJoy;
  std::string model;  // predictor: "" the default model
  std::vector<render::Quality> qualities = {render::Quality::kDraft, render::Quality::kReview, render::Quality::kFinal};
  int width = 640;
  int height = 480;
  double fps = 30.0;
  std::string work_dir;   // "" a fresh folder under the system's temporary directory, removed afterwards
  bool progress = false;  // the job's progress lines on stderr
};

struct PipelineBenchRun {
  // wall_seconds: speech and predict (measured once, before any rendering: espeak-ng forks, which must happen
  // before GL contexts and render threads exist) + this quality's RenderPrepared.
  RenderStats stats;
};

struct PipelineBenchResult {
  std::vector<PipelineBenchRun> runs;  // one per PipelineBenchParams::qualities, in that order
};

// Throws the job's errors (speech, predictor, render, video).
PipelineBenchResult BenchPipeline(const PipelineBenchParams& params);

}  // namespace gesture::pipeline
