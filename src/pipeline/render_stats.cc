#include "pipeline/render_stats.h"

#include <cmath>
#include <cstdio>

#include "core/file_util.h"

namespace gesture::pipeline {
namespace {

double Round(double seconds, double unit) { return std::round(seconds / unit) * unit; }

}  // namespace

RenderStats StatsOf(const RenderJob& job, const RenderOutputs& outputs, double wall_seconds) {
  return {.quality = render::QualityName(job.render.quality),
          .width = job.render.width,
          .height = job.render.height,
          .fps = job.fps,
          .video = job.video,
          .audio_seconds = outputs.audio_seconds,
          .wall_seconds = wall_seconds > 0.0 ? wall_seconds : outputs.total_seconds,
          .frames = outputs.frames,
          .stages = outputs.stages};
}

std::vector<std::pair<std::string, double>> StageList(const StageSeconds& s) {
  return {{"speech", s.speech},       {"predict", s.predict},   {"setup", s.setup},
          {"calibrate", s.calibrate}, {"schedule", s.schedule}, {"simulate", s.simulate},
          {"render", s.render},       {"readback", s.readback}, {"encode_wait", s.encode_wait},
          {"measure", s.measure},     {"output", s.output},     {"other", s.other},
          {"encode", s.encode}};
}

std::string StagesLine(const RenderStats& stats) {
  const double wall = std::max(1e-9, stats.wall_seconds);
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "[stages] wall %.2f s for %.2f s audio (%.2f), %d frames:", stats.wall_seconds,
                stats.audio_seconds, stats.wall_seconds / std::max(1e-9, stats.audio_seconds), stats.frames);
  std::string line = buffer;
  for (const auto& [name, seconds] : StageList(stats.stages)) {
    if (name == "encode") {
      std::snprintf(buffer, sizeof buffer, " | encode %.2f (ffmpeg CPU, parallel)", seconds);
    } else {
      std::snprintf(buffer, sizeof buffer, " %s %.2f (%.0f%%)", name.c_str(), seconds, 100.0 * seconds / wall);
    }
    line += buffer;
  }
  return line;
}

nlohmann::ordered_json RenderStatsToJson(const RenderStats& stats) {
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  nlohmann::ordered_json shares = nlohmann::ordered_json::object();
  const double wall = std::max(1e-9, stats.wall_seconds);
  for (const auto& [name, seconds] : StageList(stats.stages)) {
    stages[name] = Round(seconds, 1e-4);
    shares[name] = Round(seconds / wall, 1e-4);
  }
  nlohmann::ordered_json j;
  j["format"] = "gesture-render-stats";
  j["version"] = 1;
  j["quality"] = stats.quality;
  j["width"] = stats.width;
  j["height"] = stats.height;
  j["fps"] = stats.fps;
  j["video"] = stats.video;
  j["audio_seconds"] = Round(stats.audio_seconds, 1e-4);
  j["wall_seconds"] = Round(stats.wall_seconds, 1e-4);
  j["wall_per_audio"] = Round(stats.wall_seconds / std::max(1e-9, stats.audio_seconds), 1e-4);
  j["frames"] = stats.frames;
  j["stages_seconds"] = stages;
  j["stage_shares"] = shares;
  return j;
}

void WriteRenderStats(const std::string& path, const RenderStats& stats) {
  WriteFileAtomic(path, RenderStatsToJson(stats).dump(2) + "\n");
}

}  // namespace gesture::pipeline
