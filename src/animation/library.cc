#include "animation/library.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "animation/validate.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "core/paths.h"

namespace gesture::animation {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kLibraryFormat = "gesture-library/1";

size_t Library::BinIndexFor(double intensity) const {
  const double x = std::clamp(intensity, 0.0, 1.0);
  for (size_t i = 0; i < bins_.size(); ++i)
    if (x >= bins_[i].min && x < bins_[i].max) return i;
  return bins_.size() - 1;  // x == 1.0
}

const std::vector<ClipPtr>& Library::ClipsFor(Emotion emotion, const std::string& bin) const {
  for (size_t b = 0; b < bins_.size(); ++b)
    if (bins_[b].name == bin) return entries_[static_cast<size_t>(emotion)][b];
  throw Error("library.value", "unknown intensity bin '" + bin + "'", {.file = source_, .field = "bins"});
}

const ClipPtr& Library::ChooseVariant(Emotion emotion, const std::string& bin, int word_index,
                                      const std::string& previous_clip) const {
  const std::vector<ClipPtr>& clips = ClipsFor(emotion, bin);
  if (clips.empty())
    throw Error("library.missing_entry", "no clip for this emotion and bin",
                {.file = source_, .field = "clips." + std::string(EmotionName(emotion)) + "." + bin});
  const long n = static_cast<long>(clips.size());
  const long first = ((static_cast<long>(word_index) % n) + n) % n;  // word_index mod n, also for negative ones
  if (n > 1 && clips[static_cast<size_t>(first)]->name() == previous_clip)
    return clips[static_cast<size_t>((first + 1) % n)];
  return clips[static_cast<size_t>(first)];
}

const ClipRemap* Library::RemapOf(Emotion emotion, const std::string& bin, const std::string& clip) const {
  for (const ClipRemap& r : remaps_)
    if (r.emotion == emotion && r.bin == bin && r.clip == clip) return &r;
  return nullptr;
}

const BeatStyle* Library::BeatStyleFor(Emotion emotion) const {
  const size_t e = static_cast<size_t>(emotion);
  return e < beat_styles_.size() && beat_styles_[e] ? &*beat_styles_[e] : nullptr;
}

double AmplitudeScale(const Clip& clip, const IntensityBin& bin, double intensity) {
  const auto& amplitude = clip.amplitude();
  if (!amplitude) return 1.0;
  const double x = std::clamp(intensity, 0.0, 1.0);
  const double width = bin.max - bin.min;
  const double s = width > 0.0 ? std::clamp((x - bin.min) / width, 0.0, 1.0) : 1.0;
  return amplitude->at_bin_min + (amplitude->at_bin_max - amplitude->at_bin_min) * s;
}

namespace {

// "start < ready = stroke < relax < end": how a clip's sync points follow each other (the order variants share).
std::string SyncOrder(const SyncPoints& s) {
  const double t[5] = {s.start, s.ready, s.stroke, s.relax, s.end};
  const char* names[5] = {"start", "ready", "stroke", "relax", "end"};
  std::string out = names[0];
  for (int i = 1; i < 5; ++i) out.append(std::abs(t[i] - t[i - 1]) < 1e-9 ? " = " : " < ").append(names[i]);
  return out;
}

}  // namespace

bool IsLibraryIndex(const std::string& json_text) {
  json doc = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  return doc.is_object() && doc.contains("format") && doc["format"] == kLibraryFormat;
}

// Reads an index, collecting issues; stops only where nothing sensible can follow.
struct LibraryBuilder {
  const RobotLimits& robot;
  std::vector<Error>& issues;
  std::vector<Error>& notes;
  std::vector<Error>& warnings;
  std::string index_path;
  Library lib;
  std::map<std::string, ClipPtr> by_path;  // each file is read once
  std::map<std::string, std::string> path_of_name;

  void Add(const char* id, const std::string& field, const std::string& message) {
    issues.emplace_back(id, message, Location{.file = index_path, .field = field});
  }

  ClipPtr ReadClip(const std::string& relative, const std::string& field) {
    // A JSON string may hold "\u0000"; the operating system would read the path only up to it, another file.
    if (relative.find('\0') != std::string::npos) {
      Add("library.value", field, "the clip path contains a NUL byte (\\u0000); a path must not");
      return nullptr;
    }
    const fs::path path = fs::path(index_path).parent_path() / relative;
    const std::string key = path.lexically_normal().string();
    if (auto it = by_path.find(key); it != by_path.end()) return it->second;
    lib.files_.push_back(key);
    ClipPtr clip;
    try {
      clip = std::make_shared<const Clip>(LoadClip(key));
    } catch (const Error& e) {
      issues.push_back(e);
      by_path[key] = nullptr;
      return nullptr;
    }
    auto clip_issues = ValidateClip(*clip, robot);
    issues.insert(issues.end(), clip_issues.begin(), clip_issues.end());
    if (auto it = path_of_name.find(clip->name()); it != path_of_name.end() && it->second != key)
      Add("library.duplicate_clip", field,
          "clip name '" + clip->name() + "' is used by both " + it->second + " and " + key);
    path_of_name[clip->name()] = key;
    by_path[key] = clip;
    lib.all_clips_.push_back(clip);
    return clip_issues.empty() ? clip : nullptr;
  }

  bool ReadBins(const json& doc) {
    auto it = doc.find("bins");
    if (it == doc.end()) return Add("library.missing_field", "bins", "required field is missing"), false;
    if (!it->is_array() || it->empty())
      return Add("library.type", "bins", "expected a non-empty array of {name, min, max}"), false;
    for (size_t i = 0; i < it->size(); ++i) {
      const json& b = (*it)[i];
      const std::string f = "bins[" + std::to_string(i) + "]";
      if (!b.is_object() || !b.contains("name") || !b["name"].is_string() || !b.contains("min") ||
          !b["min"].is_number() || !b.contains("max") || !b["max"].is_number())
        return Add("library.type", f, "expected {\"name\": string, \"min\": number, \"max\": number}"), false;
      IntensityBin bin{b["name"].get<std::string>(), b["min"].get<double>(), b["max"].get<double>()};
      if (!(bin.min < bin.max)) return Add("library.bins", f, "min must be below max"), false;
      const double expected_min = lib.bins_.empty() ? 0.0 : lib.bins_.back().max;
      if (bin.min != expected_min)
        return Add("library.bins", f + ".min",
                   "bins must tile [0, 1] in order; expected min " + std::to_string(expected_min).substr(0, 4)),
               false;
      for (const auto& other : lib.bins_)
        if (other.name == bin.name) return Add("library.bins", f + ".name", "duplicate bin '" + bin.name + "'"), false;
      lib.bins_.push_back(bin);
    }
    if (lib.bins_.back().max != 1.0) return Add("library.bins", "bins", "the last bin must end at max 1.0"), false;
    return true;
  }

  size_t EntryCount() const {
    size_t n = 0;
    for (const auto& per_emotion : lib.entries_)
      for (const auto& clips : per_emotion) n += clips.empty() ? 0 : 1;
    return n;
  }

  size_t VariantCount() const {
    size_t n = 0;
    for (const auto& per_emotion : lib.entries_)
      for (const auto& clips : per_emotion) n += clips.size();
    return n;
  }

  // "beats": emotion -> style (docs/animation-format.md "Beat styles"); an emotion left out plays no beats.
  void ReadBeats(const json& beats) {
    if (!beats.is_object()) return Add("library.type", "beats", "expected an object emotion -> beat style");
    lib.beat_styles_.assign(kAllEmotions.size(), std::nullopt);
    for (auto e = beats.begin(); e != beats.end(); ++e) {
      const std::string field = "beats." + e.key();
      Emotion emotion;
      try {
        emotion = ParseEmotion(e.key());
      } catch (const Error& err) {
        Add("library.value", field, err.message());
        continue;
      }
      if (std::optional<BeatStyle> style = ReadBeatStyle(*e, field)) {
        std::vector<Error> style_issues = ValidateBeatStyle(*style, robot, index_path, field);
        if (style_issues.empty()) lib.beat_styles_[static_cast<size_t>(emotion)] = std::move(style);
        issues.insert(issues.end(), style_issues.begin(), style_issues.end());
      }
    }
    for (Emotion emotion : kAllEmotions)
      if (!lib.beat_styles_[static_cast<size_t>(emotion)] && !beats.contains(EmotionName(emotion)))
        notes.emplace_back("library.no_beats", "no beat style: this emotion plays no beat layer",
                           Location{.file = index_path, .field = "beats." + std::string(EmotionName(emotion))});
  }

  // A listing where the clip's metadata names another emotion or bin: accepted (the mapping decides), recorded
  // and warned about. A part the metadata leaves out names no other slot.
  void RecordRemap(const Clip& clip, Emotion emotion, const std::string& bin, const std::string& field) {
    const std::string listed_emotion(EmotionName(emotion));
    const ClipMetadata& meta = clip.metadata();
    ClipRemap remap{clip.name(),
                    meta.emotion.empty() ? listed_emotion : meta.emotion,
                    meta.intensity_bin.empty() ? bin : meta.intensity_bin,
                    emotion,
                    bin,
                    field};
    if (remap.authored_emotion == listed_emotion && remap.authored_bin == bin) return;
    warnings.emplace_back("library.remapped",
                          "clip '" + clip.name() + "' (authored for " + remap.authored_emotion + "/" +
                              remap.authored_bin + ") is listed under " + listed_emotion + "/" + bin,
                          Location{.file = index_path, .field = field});
    lib.remaps_.push_back(std::move(remap));
  }

  std::optional<BeatStyle> ReadBeatStyle(const json& s, const std::string& field) {
    if (!s.is_object()) return Add("library.type", field, "expected a beat style object"), std::nullopt;
    BeatStyle style;
    const std::pair<const char*, double*> numbers[] = {{"min_spacing_ms", &style.min_spacing_ms},
                                                       {"min_strength", &style.min_strength},
                                                       {"rebound", &style.rebound},
                                                       {"min_scale", &style.min_scale},
                                                       {"settle_ms", &style.settle_ms},
                                                       {"max_gap_ms", &style.max_gap_ms}};
    bool ok = true;
    for (auto it = s.begin(); it != s.end(); ++it) {
      const std::string f = field + "." + it.key();
      if (it.key() == "joints") {
        if (!it->is_object() || it->empty()) {
          Add("library.type", f, "expected an object joint -> amplitude (rad, or m for a slide)"), ok = false;
          continue;
        }
        for (auto j = it->begin(); j != it->end(); ++j) {
          if (!j->is_number()) {
            Add("library.type", f + "." + j.key(), "expected an amplitude (a number)"), ok = false;
            continue;
          }
          style.joints.push_back({j.key(), j->get<double>()});
        }
        continue;
      }
      const auto n =
          std::find_if(std::begin(numbers), std::end(numbers), [&](const auto& x) { return it.key() == x.first; });
      if (n == std::end(numbers)) {
        Add("library.unknown_field", f,
            "unknown field (expected joints, min_spacing_ms, min_strength, rebound, min_scale, settle_ms, "
            "max_gap_ms)");
        ok = false;
      } else if (!it->is_number()) {
        Add("library.type", f, "expected a number"), ok = false;
      } else {
        *n->second = it->get<double>();
      }
    }
    if (!s.contains("joints"))
      Add("library.missing_field", field + ".joints", "required: joint -> amplitude"), ok = false;
    return ok ? std::optional<BeatStyle>(std::move(style)) : std::nullopt;
  }

  void Build(const std::string& text) {
    lib.source_ = index_path;
    lib.files_ = {index_path};
    lib.robot_ = robot;
    json doc;
    try {
      doc = ParseJsonText(text, index_path, "library.parse");  // also number overflow (1e999; found by tests/fuzz)
    } catch (const Error& e) {
      issues.push_back(e);
      return;
    }
    if (!doc.is_object()) return Add("library.type", "(document)", "expected an object");
    for (auto it = doc.begin(); it != doc.end(); ++it)
      if (it.key() != "$schema" && it.key() != "format" && it.key() != "name" && it.key() != "bins" &&
          it.key() != "idle" && it.key() != "clips" && it.key() != "notes" && it.key() != "beats")
        Add("library.unknown_field", it.key(),
            "unknown field (expected format, name, bins, idle, clips, beats, notes)");
    // compared as JSON, not read with value(): a number there must be this error, not a bare type_error
    if (!doc.contains("format") || doc["format"] != kLibraryFormat)
      return Add("library.value", "format", std::string("expected \"format\": \"") + kLibraryFormat + "\"");
    lib.name_ = doc.contains("name") && doc["name"].is_string() ? doc["name"].get<std::string>() : "";
    if (!ReadBins(doc)) return;

    if (!doc.contains("idle") || !doc["idle"].is_string()) {
      Add("library.missing_field", "idle", "required: the file of the looping idle clip");
    } else {
      lib.idle_ = ReadClip(doc["idle"].get<std::string>(), "idle");
      if (lib.idle_ && !lib.idle_->loop())
        Add("library.value", "idle", "the idle clip '" + lib.idle_->name() + "' must have \"loop\": true");
    }

    lib.entries_.assign(kAllEmotions.size(), std::vector<std::vector<ClipPtr>>(lib.bins_.size()));
    if (!doc.contains("clips") || !doc["clips"].is_object())
      return Add("library.missing_field", "clips", "required: an object emotion -> bin -> clip file(s)");
    const json& clips = doc["clips"];
    for (auto e = clips.begin(); e != clips.end(); ++e) {
      Emotion emotion;
      try {
        emotion = ParseEmotion(e.key());
      } catch (const Error& err) {
        Add("library.value", "clips." + e.key(), err.message());
        continue;
      }
      if (!e->is_object()) {
        Add("library.type", "clips." + e.key(), "expected an object bin -> clip file(s)");
        continue;
      }
      for (auto b = e->begin(); b != e->end(); ++b) {
        const std::string field = "clips." + e.key() + "." + b.key();
        auto bin_it =
            std::find_if(lib.bins_.begin(), lib.bins_.end(), [&](const auto& x) { return x.name == b.key(); });
        if (bin_it == lib.bins_.end()) {
          Add("library.value", field, "unknown bin '" + b.key() + "' (not in \"bins\")");
          continue;
        }
        std::vector<std::string> files;
        if (b->is_string()) {
          files.push_back(b->get<std::string>());
        } else if (b->is_array() && !b->empty() &&
                   std::all_of(b->begin(), b->end(), [](const json& x) { return x.is_string(); })) {
          for (const auto& x : *b) files.push_back(x.get<std::string>());
        } else {
          Add("library.type", field, "expected a clip file name or a non-empty array of them");
          continue;
        }
        auto& slot = lib.entries_[static_cast<size_t>(emotion)][static_cast<size_t>(bin_it - lib.bins_.begin())];
        for (size_t i = 0; i < files.size(); ++i) {
          std::string f = field;
          if (b->is_array()) f.append("[").append(std::to_string(i)).append("]");
          ClipPtr clip = ReadClip(files[i], f);
          if (!clip) continue;
          // Variants of one bin: each clip once, and all with the same sync-point order as the first.
          if (std::any_of(slot.begin(), slot.end(), [&](const ClipPtr& c) { return c->name() == clip->name(); })) {
            Add("library.duplicate_variant", f,
                "clip '" + clip->name() + "' is listed twice under " + std::string(EmotionName(emotion)) + "/" +
                    b.key() + " (each variant once)");
            continue;
          }
          if (!slot.empty() && SyncOrder(clip->sync()) != SyncOrder(slot.front()->sync()))
            Add("library.variant_sync", f,
                "variant '" + clip->name() + "' has sync points " + SyncOrder(clip->sync()) + " but '" +
                    slot.front()->name() + "' has " + SyncOrder(slot.front()->sync()) +
                    " (variants of one bin keep the same sync-point order)");
          RecordRemap(*clip, emotion, b.key(), f);
          slot.push_back(clip);
        }
      }
    }
    if (doc.contains("beats")) ReadBeats(doc["beats"]);
    for (Emotion emotion : kAllEmotions) {
      for (size_t b = 0; b < lib.bins_.size(); ++b) {
        const auto& slot = lib.entries_[static_cast<size_t>(emotion)][b];
        const std::string field = "clips." + std::string(EmotionName(emotion)) + "." + lib.bins_[b].name;
        if (slot.empty())
          Add("library.missing_entry", field, "no valid clip for this emotion and bin (every emotion x bin needs one)");
        else if (slot.size() == 1)
          notes.emplace_back(
              "library.single_variant",
              "only one clip ('" + slot.front()->name() + "'): every gesture of this bin looks the same; add a variant",
              Location{.file = index_path, .field = field});
      }
    }
  }
};

static LibraryReport CollectText(const std::string& text, const std::string& index_path, const RobotLimits& robot,
                                 Library* out) {
  LibraryReport report;
  LibraryBuilder builder{robot, report.issues, report.notes, report.warnings, index_path, {}, {}, {}};
  builder.Build(text);
  report.clip_count = builder.by_path.size();
  for (const auto& [path, clip] : builder.by_path) report.clip_files.push_back(path);
  report.entry_count = builder.EntryCount();
  report.variant_count = builder.VariantCount();
  if (out) *out = std::move(builder.lib);
  return report;
}

static LibraryReport Collect(const std::string& index_path, const RobotLimits& robot, Library* out) {
  std::string text;
  try {
    text = ReadFile(index_path);
  } catch (const Error& e) {
    LibraryReport report;
    report.issues.push_back(e);
    return report;
  }
  return CollectText(text, index_path, robot, out);
}

LibraryReport LintLibraryText(const std::string& index_text, const std::string& index_path, const RobotLimits& robot) {
  return CollectText(index_text, index_path, robot, nullptr);
}

Library LoadLibrary(const std::string& index_path, const RobotLimits& robot) {
  Library lib;
  LibraryReport report = Collect(index_path, robot, &lib);
  if (!report.issues.empty()) throw report.issues.front();
  return lib;
}

Library LoadLibrary(const LibrarySource& source) {
  const std::string urdf = source.urdf_path.empty() ? RobotUrdfPath(DataPath("robots/haru")) : source.urdf_path;
  const RobotLimits robot = LoadRobotLimits(urdf);
  return LoadLibrary(source.index_path.empty() ? DataPath("animations/library.json") : source.index_path, robot);
}

LibraryReport LintLibrary(const std::string& index_path, const RobotLimits& robot) {
  return Collect(index_path, robot, nullptr);
}

}  // namespace gesture::animation
