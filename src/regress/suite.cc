#include "regress/suite.h"

#include <filesystem>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"

namespace gesture::regress {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Reader {
  std::string path;

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw Error("regress.manifest", message, {.file = path, .field = field});
  }
  void Allow(const json& object, const std::set<std::string>& keys, const std::string& prefix) const {
    for (const auto& [k, v] : object.items()) {
      if (!keys.count(k)) Fail(prefix + k, "unknown field");
    }
  }
  std::string String(const json& object, const std::string& key, const std::string& field, bool required) const {
    auto it = object.find(key);
    if (it == object.end()) {
      if (required) Fail(field, "required field is missing");
      return "";
    }
    if (!it->is_string()) Fail(field, "expected a string, got " + std::string(it->type_name()));
    return it->get<std::string>();
  }
  std::optional<double> Number(const json& object, const std::string& key, const std::string& field) const {
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return std::nullopt;
    if (!it->is_number()) Fail(field, "expected a number, got " + std::string(it->type_name()));
    return it->get<double>();
  }
};

}  // namespace

Suite LoadSuite(const std::string& dir) {
  Suite suite;
  suite.dir = dir;
  suite.manifest_path = (fs::path(dir) / kManifestName).string();
  const Reader r{suite.manifest_path};
  const std::string text = ReadFile(suite.manifest_path);
  const json doc = ParseJsonText(text, suite.manifest_path, "regress.manifest");
  if (!doc.is_object()) r.Fail("", "expected an object");
  r.Allow(doc, {"format", "name", "notes", "render", "tolerance_ms", "frames", "cases"}, "");
  if (r.String(doc, "format", "format", true) != kSuiteFormat) {
    r.Fail("format", std::string("expected \"") + kSuiteFormat + "\"");
  }
  suite.name = r.String(doc, "name", "name", false);
  suite.notes = r.String(doc, "notes", "notes", false);

  if (auto it = doc.find("render"); it != doc.end()) {
    const json& rj = *it;
    if (!rj.is_object()) r.Fail("render", "expected an object");
    r.Allow(rj, {"model", "size", "quality", "camera", "fps", "voice", "rate_wpm"}, "render.");
    SuiteRender& rs = suite.render;
    if (rj.contains("model")) rs.model = r.String(rj, "model", "render.model", true);
    if (rj.contains("size")) {
      const std::string size = r.String(rj, "size", "render.size", true);
      static const std::regex kSize(R"((\d{1,4})x(\d{1,4}))");
      std::smatch m;
      if (!std::regex_match(size, m, kSize)) r.Fail("render.size", "expected WIDTHxHEIGHT such as 160x120");
      rs.params.width = std::stoi(m[1]);
      rs.params.height = std::stoi(m[2]);
      if (rs.params.width < 16 || rs.params.height < 16 || rs.params.width % 2 || rs.params.height % 2)
        r.Fail("render.size", "width and height must be even and at least 16");
    }
    if (rj.contains("quality")) {
      const std::string q = r.String(rj, "quality", "render.quality", true);
      if (q != "draft" && q != "review") r.Fail("render.quality", "expected \"draft\" or \"review\"");
      rs.params.quality = render::ParseQuality(q);
    }
    if (rj.contains("camera")) rs.params.camera = r.String(rj, "camera", "render.camera", true);
    if (auto fps = r.Number(rj, "fps", "render.fps")) {
      if (!(*fps >= 1.0 && *fps <= 240.0)) r.Fail("render.fps", "expected 1..240");
      rs.fps = *fps;
    }
    if (rj.contains("voice")) rs.voice = r.String(rj, "voice", "render.voice", true);
    if (auto rate = r.Number(rj, "rate_wpm", "render.rate_wpm")) rs.rate_wpm = static_cast<int>(*rate);
  }
  suite.tolerance_ms = r.Number(doc, "tolerance_ms", "tolerance_ms");
  if (suite.tolerance_ms && !(*suite.tolerance_ms >= 0.0)) r.Fail("tolerance_ms", "expected a number of ms >= 0");
  if (auto it = doc.find("frames"); it != doc.end()) {
    if (!it->is_object()) r.Fail("frames", "expected an object");
    r.Allow(*it, {"pixel_threshold", "max_fraction_over"}, "frames.");
    if (auto t = r.Number(*it, "pixel_threshold", "frames.pixel_threshold")) {
      if (!(*t >= 0 && *t <= 255)) r.Fail("frames.pixel_threshold", "expected 0..255");
      suite.frames.pixel_threshold = static_cast<int>(*t);
    }
    if (auto f = r.Number(*it, "max_fraction_over", "frames.max_fraction_over")) {
      if (!(*f >= 0 && *f <= 1)) r.Fail("frames.max_fraction_over", "expected 0..1");
      suite.frames.max_fraction_over = *f;
    }
  }

  auto cases = doc.find("cases");
  if (cases == doc.end()) r.Fail("cases", "required field is missing");
  if (!cases->is_array() || cases->empty()) r.Fail("cases", "expected a non-empty array of cases");
  static const std::regex kId("[a-z0-9_-]+");
  std::set<std::string> ids;
  for (size_t i = 0; i < cases->size(); ++i) {
    const std::string prefix = "cases[" + std::to_string(i) + "].";
    const json& cj = (*cases)[i];
    if (!cj.is_object()) r.Fail("cases[" + std::to_string(i) + "]", "expected an object");
    r.Allow(cj, {"id", "emotion", "text", "timings", "audio", "model", "intensity", "beats", "notes"}, prefix);
    SuiteCase c;
    c.id = r.String(cj, "id", prefix + "id", true);
    if (!std::regex_match(c.id, kId)) r.Fail(prefix + "id", "expected lowercase letters, digits, '_' or '-'");
    if (!ids.insert(c.id).second) r.Fail(prefix + "id", "duplicate case id '" + c.id + "'");
    const std::string emotion = r.String(cj, "emotion", prefix + "emotion", true);
    try {
      c.emotion = ParseEmotion(emotion);
    } catch (const Error& e) {
      r.Fail(prefix + "emotion", e.message());
    }
    c.text = r.String(cj, "text", prefix + "text", false);
    const std::string timings = r.String(cj, "timings", prefix + "timings", false);
    const std::string audio = r.String(cj, "audio", prefix + "audio", false);
    if (c.text.empty() && timings.empty()) r.Fail(prefix + "text", "a case needs \"text\" or \"timings\"");
    if (!audio.empty() && timings.empty()) r.Fail(prefix + "audio", "\"audio\" needs \"timings\"");
    auto resolve = [&](const std::string& rel, const std::string& field) {
      if (rel.empty()) return std::string();
      const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(dir) / rel;
      if (!fs::is_regular_file(p)) r.Fail(field, "no such file: " + p.string());
      return p.string();
    };
    c.timings_path = resolve(timings, prefix + "timings");
    c.audio_path = resolve(audio, prefix + "audio");
    c.model = r.String(cj, "model", prefix + "model", false);
    c.notes = r.String(cj, "notes", prefix + "notes", false);
    if (auto it = cj.find("intensity"); it != cj.end()) {
      const json values = it->is_array() ? *it : json::array({*it});
      if (values.empty()) r.Fail(prefix + "intensity", "expected a number or a non-empty array of numbers");
      for (size_t k = 0; k < values.size(); ++k) {
        const std::string field = prefix + "intensity" + (it->is_array() ? "[" + std::to_string(k) + "]" : "");
        if (!values[k].is_number()) r.Fail(field, "expected a number in [0, 1]");
        const double v = values[k].get<double>();
        if (!(v >= 0.0 && v <= 1.0)) r.Fail(field, "expected a number in [0, 1]");
        c.intensity.push_back(v);
      }
    }
    if (auto it = cj.find("beats"); it != cj.end()) {
      if (!it->is_boolean()) r.Fail(prefix + "beats", "expected true or false, got " + std::string(it->type_name()));
      c.beats = it->get<bool>();
    }
    suite.cases.push_back(std::move(c));
  }
  return suite;
}

}  // namespace gesture::regress
