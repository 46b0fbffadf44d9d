#include "pipeline/bench_pipeline.h"

#include <unistd.h>

#include <filesystem>

namespace gesture::pipeline {

PipelineBenchResult BenchPipeline(const PipelineBenchParams& params) {
  namespace fs = std::filesystem;
  const bool own_dir = params.work_dir.empty();
  const fs::path dir = own_dir ? fs::temp_directory_path() / ("gesture_bench_pipeline_" + std::to_string(::getpid()))
                               : fs::path(params.work_dir);
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    bool active;
    ~Cleanup() {
      std::error_code ec;
      if (active) fs::remove_all(dir, ec);
    }
  } cleanup{dir, own_dir};

  RenderJob job;
  job.text = params.text;
  job.emotion = params.emotion;
  job.model = params.model;
  job.render.width = params.width;
  job.render.height = params.height;
  job.fps = params.fps;
  job.progress = params.progress;
  job.keep_stroke_frames = false;
  const PreparedInputs prepared = PrepareSpeechAndPrediction(job);

  PipelineBenchResult result;
  for (render::Quality quality : params.qualities) {
    job.render.quality = quality;
    job.output_dir = (dir / render::QualityName(quality)).string();
    const RenderOutputs out = RenderPrepared(job, prepared);
    result.runs.push_back({StatsOf(job, out)});
  }
  return result;
}

}  // namespace gesture::pipeline
