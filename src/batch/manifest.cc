#include "batch/manifest.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "core/emotion.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "speech/limits.h"

namespace gesture::batch {
namespace {

namespace fs = std::filesystem;

const std::set<std::string> kKeys = {"id",      "text", "timings", "audio", "emotion", "mapping", "model",
                                     "quality", "size", "camera",  "fps",   "lead_ms", "video",   "beats"};

std::string KeyList() {
  std::string out;
  for (const std::string& k : kKeys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

struct LineContext {
  const std::string& file;
  int line;
  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw Error("batch.manifest", message, {.file = file, .line = line, .field = field});
  }
};

std::string GetString(const nlohmann::json& obj, const char* key, const LineContext& at) {
  const auto& v = obj.at(key);
  if (!v.is_string()) at.Fail(key, std::string("expected a string, got ") + v.type_name());
  return v.get<std::string>();
}

double GetNumber(const nlohmann::json& obj, const char* key, const LineContext& at) {
  const auto& v = obj.at(key);
  if (!v.is_number()) at.Fail(key, std::string("expected a number, got ") + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) at.Fail(key, "expected a finite number");
  return d;
}

std::string Resolve(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? p : (base / path).lexically_normal().string();
}

std::string ExistingFile(const fs::path& base, const nlohmann::json& obj, const char* key, const LineContext& at) {
  const std::string given = GetString(obj, key, at);
  if (given.empty()) at.Fail(key, "expected a file path, got an empty string");
  const std::string path = Resolve(base, given);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    at.Fail(key, "file not found: " + path + " (relative paths resolve against the manifest's folder)");
  }
  return path;
}

BatchItem ParseItem(const nlohmann::json& obj, const fs::path& base, const LineContext& at) {
  for (const auto& [key, value] : obj.items()) {
    if (!kKeys.count(key)) at.Fail(key, "unknown field; expected one of " + KeyList());
  }
  BatchItem item;
  item.line = at.line;
  if (!obj.contains("id")) at.Fail("id", "missing; every item needs a unique id (its output folder name)");
  item.id = GetString(obj, "id", at);
  if (!IsSafeId(item.id)) {
    at.Fail("id", "'" + item.id +
                      "' is not safe as a folder name: use 1-100 characters of A-Z a-z 0-9 . _ - "
                      "starting with a letter or digit");
  }
  if (obj.contains("text")) {
    item.text = GetString(obj, "text", at);
    if (item.text.empty()) at.Fail("text", "empty text");
    // here, before any item is prepared: a 200,000-word item used to take 4.5 GB before its render refused it
    speech::CheckTextLimits(item.text, "batch.manifest", {.file = at.file, .line = at.line, .field = "text"});
  }
  if (obj.contains("timings")) item.timings = ExistingFile(base, obj, "timings", at);
  if (obj.contains("audio")) {
    if (!obj.contains("timings")) at.Fail("audio", "audio needs \"timings\" (the word timings of that recording)");
    item.audio = ExistingFile(base, obj, "audio", at);
  }
  if (item.text.empty() && item.timings.empty()) at.Fail("text", "give \"text\" or \"timings\"");
  if (!obj.contains("emotion")) at.Fail("emotion", "missing; expected one of " + ValidEmotionList());
  try {
    item.emotion = std::string(EmotionName(ParseEmotion(GetString(obj, "emotion", at))));
  } catch (const Error& e) {
    if (e.id() == "batch.manifest") throw;
    at.Fail("emotion", e.message());
  }
  if (obj.contains("mapping")) item.mapping = ExistingFile(base, obj, "mapping", at);
  if (obj.contains("model")) {
    const std::string model = GetString(obj, "model", at);
    if (model == "baseline" || model == "lexical") {
      item.model = "baseline";
    } else if (!model.empty()) {
      item.model = Resolve(base, model);
      std::error_code ec;
      if (!fs::is_directory(item.model, ec)) {
        at.Fail("model", "model directory not found: " + item.model + " (or use \"baseline\")");
      }
    }
  }
  if (obj.contains("quality")) {
    item.quality = GetString(obj, "quality", at);
    if (item.quality != "draft" && item.quality != "review") {
      at.Fail("quality", "expected \"draft\" or \"review\", got \"" + item.quality + "\"");
    }
  }
  if (obj.contains("size")) {
    static const std::regex kSize(R"((\d{1,4})x(\d{1,4}))");
    const std::string size = GetString(obj, "size", at);
    std::smatch match;
    if (!std::regex_match(size, match, kSize))
      at.Fail("size", "expected WIDTHxHEIGHT such as 640x480, got '" + size + "'");
    item.width = std::stoi(match[1]);
    item.height = std::stoi(match[2]);
    if (item.width < 16 || item.height < 16 || item.width % 2 || item.height % 2) {
      at.Fail("size", "width and height must be even and at least 16, got '" + size + "'");
    }
  }
  if (obj.contains("camera")) {
    item.camera = GetString(obj, "camera", at);
    if (item.camera.empty()) at.Fail("camera", "empty camera name");
  }
  if (obj.contains("fps")) {
    item.fps = GetNumber(obj, "fps", at);
    if (item.fps < 1.0 || item.fps > 240.0) at.Fail("fps", "expected a frame rate in [1, 240]");
  }
  if (obj.contains("lead_ms")) item.lead_ms = GetNumber(obj, "lead_ms", at);
  if (obj.contains("video")) {
    if (!obj.at("video").is_boolean())
      at.Fail("video", std::string("expected true or false, got ") + obj.at("video").type_name());
    item.video = obj.at("video").get<bool>();
  }
  if (obj.contains("beats")) {
    if (!obj.at("beats").is_boolean())
      at.Fail("beats", std::string("expected true or false, got ") + obj.at("beats").type_name());
    item.beats = obj.at("beats").get<bool>();
  }
  return item;
}

}  // namespace

nlohmann::json BatchItem::Spec() const {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  nlohmann::json spec = {{"id", id},           {"text", text},       {"timings", timings}, {"audio", audio},
                         {"emotion", emotion}, {"mapping", mapping}, {"model", model},     {"quality", quality},
                         {"size", size},       {"camera", camera},   {"fps", fps},         {"lead_ms", lead_ms},
                         {"video", video}};
  if (!beats) spec["beats"] = false;
  return spec;
}

bool IsSafeId(const std::string& id) {
  if (id.empty() || id.size() > 100) return false;  // before the regex: its cost must not grow with a huge id
  static const std::regex kId(R"([A-Za-z0-9][A-Za-z0-9._-]{0,99})");
  return std::regex_match(id, kId);
}

std::string Fingerprint(const std::string& bytes) {
  uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex;
}

Manifest ParseManifest(const std::string& text, const std::string& path) {
  Manifest manifest;
  manifest.path = path;
  manifest.fingerprint = Fingerprint(text);
  const fs::path base = fs::path(path).parent_path();
  std::map<std::string, int> line_of_id;
  size_t start = 0;
  for (int line = 1; start < text.size(); ++line) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string content = text.substr(start, end - start);
    start = end + 1;
    if (!content.empty() && content.back() == '\r') content.pop_back();
    const size_t first = content.find_first_not_of(" \t");
    if (first == std::string::npos || content[first] == '#') continue;
    const LineContext at{path, line};
    nlohmann::json obj;
    try {
      obj = ParseJsonText(content, path, "batch.manifest");
    } catch (const Error& e) {
      // ParseJsonText saw one line: its column is the manifest's, its line is always 1
      std::string reason = e.message();
      // a syntax error; a duplicate key is valid syntax and keeps its own message and field
      if (reason.rfind("invalid JSON: ", 0) == 0) {
        reason = "not valid JSON (one object per line expected): " +
                 reason.substr(std::string("invalid JSON: ").size());
      }
      throw Error("batch.manifest", reason,
                  {.file = path, .line = line, .column = e.where().column, .field = e.where().field});
    }
    if (!obj.is_object()) {
      throw Error("batch.manifest", std::string("expected a JSON object, got ") + obj.type_name(),
                  {.file = path, .line = line});
    }
    if (manifest.items.size() >= static_cast<size_t>(kMaxManifestItems)) {
      at.Fail("", "more than " + std::to_string(kMaxManifestItems) + " items; split the manifest");
    }
    BatchItem item = ParseItem(obj, base, at);
    if (const auto it = line_of_id.find(item.id); it != line_of_id.end()) {
      at.Fail("id", "duplicate id '" + item.id + "' (first used on line " + std::to_string(it->second) + ")");
    }
    line_of_id[item.id] = line;
    item.index = static_cast<int>(manifest.items.size());
    manifest.items.push_back(std::move(item));
  }
  if (manifest.items.empty()) {
    throw Error("batch.manifest", "no items (one JSON object per line; blank lines and # comments are skipped)",
                {.file = path});
  }
  return manifest;
}

Manifest ReadManifest(const std::string& path) { return ParseManifest(ReadFile(path), path); }

}  // namespace gesture::batch
