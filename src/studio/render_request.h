// The body of POST /api/render (docs/studio.md, "API"): what to render and how, checked field by field. Paths
// are resolved through the studio's PathPolicy; every problem is Error "studio.request" (or "studio.path")
// naming the field, answered 400 (403).
//
//   RenderRequest r = ParseRenderRequest(nlohmann::json::parse(body), paths);
//   pipeline::RenderJob job = ToRenderJob(r, "renders/studio/7");
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/emotion.h"
#include "pipeline/render_job.h"
#include "studio/path_policy.h"

namespace gesture::studio {

enum class JobKind { kRender, kCompare, kGrid };
const char* JobKindName(JobKind kind);

// Limits of a request (docs/studio.md): a text longer than this is a paragraph, not a prototype.
inline constexpr size_t kMaxTextBytes = 2000;

struct RenderRequest {
  JobKind kind = JobKind::kRender;  // "render" | "compare" (A/B against mapping_b) | "grid" (emotion x bin)
  std::string text;                 // with gesture marks (docs/markup.md)
  Emotion emotion = Emotion::kNeutral;
  std::optional<double> intensity;     // in [0, 1]: every placed word's intensity (picks the bin)
  std::string model;                   // "" the default, "baseline", or a model folder (a path inside the roots)
  std::string mapping;                 // "" the shipped animations/library.json; else a resolved path
  std::string mapping_b;               // compare only: side B
  std::vector<Emotion> grid_emotions;  // grid only: its rows; empty = all 8
  std::string quality = "draft";       // draft | review | final
  int width = 320, height = 240;       // "size": "WIDTHxHEIGHT", even, 16..1920 x 16..1080
  bool video = true;
  bool beats = true;
};

// Throws Error "studio.request" (unknown field, wrong type, out of range; field named) or "studio.path".
RenderRequest ParseRenderRequest(const nlohmann::json& body, const PathPolicy& paths);
nlohmann::json RenderRequestToJson(const RenderRequest& request);

// The pipeline job for a request, rendering into `output_dir`.
pipeline::RenderJob ToRenderJob(const RenderRequest& request, const std::string& output_dir);

}  // namespace gesture::studio
