#include "studio/render_request.h"

#include <regex>
#include <set>

#include "core/error.h"
#include "render/renderer.h"

namespace gesture::studio {

namespace {

using nlohmann::json;

[[noreturn]] void Bad(const std::string& field, const std::string& message) {
  throw Error("studio.request", message, {.field = field});
}

std::string String(const json& body, const char* field) {
  const json& v = body.at(field);
  if (!v.is_string()) Bad(field, "expected a string");
  return v.get<std::string>();
}

}  // namespace

const char* JobKindName(JobKind kind) {
  switch (kind) {
    case JobKind::kRender: return "render";
    case JobKind::kCompare: return "compare";
    case JobKind::kGrid: return "grid";
  }
  return "render";
}

RenderRequest ParseRenderRequest(const json& body, const PathPolicy& paths) {
  if (!body.is_object()) Bad("", "expected a JSON object such as {\"text\": \"...\", \"emotion\": \"joy\"}");
  static const std::set<std::string> kFields = {"kind",      "text",    "emotion", "intensity", "model", "mapping",
                                                "mapping_b", "quality", "size",    "video",     "beats", "emotions"};
  for (const auto& [key, value] : body.items())
    if (!kFields.count(key))
      Bad(key,
          "unknown field (known: kind, text, emotion, intensity, model, mapping, "
          "mapping_b, quality, size, video, beats, emotions)");
  RenderRequest r;
  if (body.contains("kind")) {
    const std::string kind = String(body, "kind");
    if (kind == "render") r.kind = JobKind::kRender;
    else if (kind == "compare") r.kind = JobKind::kCompare;
    else if (kind == "grid") r.kind = JobKind::kGrid;
    else Bad("kind", "expected render, compare or grid, got '" + kind + "'");
  }
  if (!body.contains("text")) Bad("text", "missing: the sentence to say (gesture marks allowed)");
  r.text = String(body, "text");
  if (r.text.find_first_not_of(" \t\r\n") == std::string::npos) Bad("text", "empty: give a sentence to say");
  if (r.text.size() > kMaxTextBytes)
    Bad("text", "too long: " + std::to_string(r.text.size()) + " bytes, at most " + std::to_string(kMaxTextBytes));
  if (body.contains("emotion")) {
    try {
      r.emotion = ParseEmotion(String(body, "emotion"));
    } catch (const Error& e) {
      Bad("emotion", e.message());
    }
  }
  if (body.contains("intensity") && !body.at("intensity").is_null()) {
    const json& v = body.at("intensity");
    if (!v.is_number() || !(v.get<double>() >= 0.0 && v.get<double>() <= 1.0))
      Bad("intensity", "expected a number in [0, 1] or null");
    r.intensity = v.get<double>();
  }
  if (body.contains("model")) {
    r.model = String(body, "model");
    if (!r.model.empty() && r.model != "baseline") r.model = paths.Resolve(r.model, "model");
  }
  if (body.contains("mapping") && !String(body, "mapping").empty())
    r.mapping = paths.Resolve(String(body, "mapping"), "mapping");
  if (body.contains("mapping_b") && !String(body, "mapping_b").empty())
    r.mapping_b = paths.Resolve(String(body, "mapping_b"), "mapping_b");
  if (r.kind == JobKind::kCompare && r.mapping_b.empty())
    Bad("mapping_b", "a comparison needs the second mapping (side B)");
  if (body.contains("quality")) {
    r.quality = String(body, "quality");
    if (r.quality != "draft" && r.quality != "review" && r.quality != "final")
      Bad("quality", "expected draft, review or final, got '" + r.quality + "'");
  }
  if (body.contains("size")) {
    static const std::regex kSize(R"((\d{2,4})x(\d{2,4}))");
    const std::string size = String(body, "size");
    std::smatch m;
    if (!std::regex_match(size, m, kSize)) Bad("size", "expected WIDTHxHEIGHT such as 320x240, got '" + size + "'");
    r.width = std::stoi(m[1]);
    r.height = std::stoi(m[2]);
    if (r.width % 2 || r.height % 2 || r.width < 16 || r.height < 16 || r.width > 1920 || r.height > 1080)
      Bad("size", "width and height must be even, 16..1920 x 16..1080, got '" + size + "'");
  }
  for (const char* flag : {"video", "beats"}) {
    if (!body.contains(flag)) continue;
    if (!body.at(flag).is_boolean()) Bad(flag, "expected true or false");
    (std::string(flag) == "video" ? r.video : r.beats) = body.at(flag).get<bool>();
  }
  if (body.contains("emotions")) {
    const json& list = body.at("emotions");
    if (r.kind != JobKind::kGrid) Bad("emotions", "only a grid has rows of emotions");
    if (!list.is_array() || list.empty() || list.size() > kAllEmotions.size())
      Bad("emotions", "expected a list of 1 to 8 emotion names");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string field = "emotions[" + std::to_string(i) + "]";
      if (!list[i].is_string()) Bad(field, "expected an emotion name");
      try {
        r.grid_emotions.push_back(ParseEmotion(list[i].get<std::string>()));
      } catch (const Error& e) {
        Bad(field, e.message());
      }
    }
  }
  if (r.kind != JobKind::kRender && !r.video) Bad("video", "a comparison or a grid always renders video");
  return r;
}

json RenderRequestToJson(const RenderRequest& r) {
  json j = {{"kind", JobKindName(r.kind)},
            {"text", r.text},
            {"emotion", std::string(EmotionName(r.emotion))},
            {"intensity", r.intensity ? json(*r.intensity) : json(nullptr)},
            {"model", r.model},
            {"mapping", r.mapping},
            {"quality", r.quality},
            {"size", std::to_string(r.width) + "x" + std::to_string(r.height)},
            {"video", r.video},
            {"beats", r.beats}};
  if (r.kind == JobKind::kCompare) j["mapping_b"] = r.mapping_b;
  if (!r.grid_emotions.empty()) {
    j["emotions"] = json::array();
    for (const Emotion e : r.grid_emotions) j["emotions"].push_back(std::string(EmotionName(e)));
  }
  return j;
}

pipeline::RenderJob ToRenderJob(const RenderRequest& r, const std::string& output_dir) {
  pipeline::RenderJob job;
  job.text = r.text;
  job.emotion = r.emotion;
  job.model = r.model;
  job.mapping = r.mapping;
  job.render.width = r.width;
  job.render.height = r.height;
  job.render.quality = render::ParseQuality(r.quality);
  job.video = r.video;
  job.beats = r.beats;
  job.progress = false;  // the studio logs one line per render instead
  job.output_dir = output_dir;
  return job;
}

}  // namespace gesture::studio
