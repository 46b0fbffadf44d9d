#include "studio/clip_editor.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "animation/validate.h"
#include "core/emotion.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "core/paths.h"

namespace gesture::studio {

namespace {

using nlohmann::json;

const animation::ClipPtr* FindClip(const animation::Library& library, const std::string& name) {
  for (const animation::ClipPtr& clip : library.all_clips())
    if (clip->name() == name) return &clip;
  return nullptr;
}

const animation::ClipPtr& RequireClip(const animation::Library& library, const std::string& name) {
  const animation::ClipPtr* clip = FindClip(library, name);
  if (!clip)
    throw Error("studio.clip", "the mapping " + library.name() + " has no clip '" + name + "'", {.field = "name"});
  return *clip;
}

}  // namespace

json MappingForEditor(const animation::Library& library) {
  json bins = json::array();
  for (const animation::IntensityBin& b : library.bins())
    bins.push_back({{"name", b.name}, {"min", b.min}, {"max", b.max}});
  json slots = json::object();
  std::map<std::string, std::vector<std::string>> clip_slots;
  for (const Emotion e : kAllEmotions) {
    const std::string emotion(EmotionName(e));
    for (const animation::IntensityBin& b : library.bins()) {
      json names = json::array();
      for (const animation::ClipPtr& clip : library.ClipsFor(e, b.name)) {
        names.push_back(clip->name());
        clip_slots[clip->name()].push_back(emotion + "/" + b.name);
      }
      slots[emotion][b.name] = names;
    }
  }
  json clips = json::array();
  for (const animation::ClipPtr& clip : library.all_clips()) {
    const auto& meta = clip->metadata();
    clips.push_back({{"name", clip->name()},
                     {"file", DataRelativePath(clip->source())},
                     {"slots", clip_slots[clip->name()]},
                     {"authored_for", meta.emotion.empty() ? "" : meta.emotion + "/" + meta.intensity_bin}});
  }
  return {{"name", library.name()}, {"source", DataRelativePath(library.source())},         {"bins", bins},
          {"slots", slots},         {"idle", library.idle() ? library.idle()->name() : ""}, {"clips", clips}};
}

json ClipCurves(const animation::Clip& clip, const animation::RobotLimits& robot, double sample_hz) {
  const int samples = std::max(2, static_cast<int>(std::ceil(clip.duration_s() * sample_hz)) + 1);
  json times = json::array();
  for (int i = 0; i < samples; ++i) times.push_back(clip.duration_s() * i / (samples - 1));
  json tracks = json::array();
  for (const animation::Track& track : clip.tracks()) {
    json keys = json::array();
    for (const animation::Key& k : track.keys)
      keys.push_back({k.time_s, k.value, std::string(animation::InterpolationName(k.interpolation))});
    json curve = json::array();
    for (const json& t : times) curve.push_back(track.ValueAt(t.get<double>()));
    json t = {{"joint", track.joint}, {"keys", keys}, {"curve", curve}};
    if (const animation::JointLimit* limit = robot.Find(track.joint); limit && std::isfinite(limit->lower)) {
      t["lower"] = limit->lower;
      t["upper"] = limit->upper;
    }
    tracks.push_back(t);
  }
  const animation::SyncPoints& s = clip.sync();
  return {{"name", clip.name()},
          {"duration_s", clip.duration_s()},
          {"stroke_joint", clip.stroke_joint()},
          {"sync", {{"start", s.start}, {"ready", s.ready}, {"stroke", s.stroke}, {"relax", s.relax}, {"end", s.end}}},
          {"tracks", tracks},
          {"sample_times", times}};
}

json ClipForEditor(const animation::Library& library, const std::string& name, double sample_hz) {
  const animation::Clip& clip = *RequireClip(library, name);
  json out = ClipCurves(clip, library.robot(), sample_hz);
  out["file"] = DataRelativePath(clip.source());
  out["document"] = ParseJsonText(ReadFile(clip.source()), clip.source(), "clip.parse");
  return out;
}

ClipRejected::ClipRejected(const std::string& clip, std::vector<Error> issues)
    : Error("studio.clip_invalid", "clip '" + clip + "' not saved: " + std::to_string(issues.size()) + " problem" +
                                       (issues.size() == 1 ? "" : "s") +
                                       (issues.empty() ? "" : " (first: " + issues.front().message() + ")")),
      issues_(std::move(issues)) {}

EditedClip CheckEditedClip(const animation::Library& library, const std::string& name, const json& document,
                           const ClipSaveParams& params) {
  const animation::Clip& original = *RequireClip(library, name);
  json edited = document;
  if (!edited.is_object()) throw Error("studio.request", "expected the clip file as a JSON object", {.field = "clip"});
  if (!edited.contains("name") || edited["name"] != name)
    throw Error("studio.clip", "the edited clip must keep its name '" + name + "' (the mapping lists it by name)",
                {.field = "clip.name"});
  animation::Clip clip = animation::ParseClip(edited, original.source());
  if (params.stroke_follows_peak) {
    const int stroke_track = clip.TrackIndex(clip.stroke_joint());
    if (stroke_track >= 0) {
      const double peak = std::round(animation::PeakDisplacementTime(clip.tracks()[stroke_track]) * 1000.0) / 1000.0;
      edited["sync"]["stroke"] = peak;
      clip = animation::ParseClip(edited, original.source());  // checks the sync points' order again
    }
  }
  std::vector<Error> issues = animation::ValidateClip(clip, library.robot());
  return {.clip = std::move(clip), .issues = std::move(issues)};
}

SavedClip SaveEditedClip(const animation::Library& library, const std::string& name, const json& document,
                         const ClipSaveParams& params, const PathPolicy& paths) {
  const std::string file = paths.Resolve(RequireClip(library, name)->source(), "file");
  EditedClip edit = CheckEditedClip(library, name, document, params);
  if (!edit.issues.empty()) throw ClipRejected(name, std::move(edit.issues));
  WriteFileAtomic(file, animation::ClipFileText(edit.clip));
  return {.file = file, .clip = std::move(edit.clip)};
}

}  // namespace gesture::studio
