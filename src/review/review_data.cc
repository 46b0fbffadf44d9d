#include "review/review_data.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/json_util.h"
#include "core/file_util.h"

namespace gesture::review {
namespace {

using nlohmann::json;

// Field access that names the file and the field in its errors.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const json& Get(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) Fail(path, "an object");
    const auto it = object.find(key);
    if (it == object.end()) throw Error("review.input", "required field is missing", Where(Join(path, key)));
    return *it;
  }
  const json* Find(const json& object, const std::string& key) const {
    if (!object.is_object()) return nullptr;
    const auto it = object.find(key);
    return it == object.end() || it->is_null() ? nullptr : &*it;
  }
  double Number(const json& object, const std::string& key, const std::string& path) const {
    const json& v = Get(object, key, path);
    if (!v.is_number()) Fail(Join(path, key), "a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(Join(path, key), "a finite number");
    return d;
  }
  std::optional<double> OptionalNumber(const json& object, const std::string& key, const std::string& path) const {
    const json* v = Find(object, key);
    if (v == nullptr) return std::nullopt;
    if (!v->is_number()) Fail(Join(path, key), "a number or null");
    return v->get<double>();
  }
  int Int(const json& object, const std::string& key, const std::string& path) const {
    const json& v = Get(object, key, path);
    if (!v.is_number_integer()) Fail(Join(path, key), "an integer");
    return v.get<int>();
  }
  std::string String(const json& object, const std::string& key, const std::string& path) const {
    const json& v = Get(object, key, path);
    if (!v.is_string()) Fail(Join(path, key), "a string");
    return v.get<std::string>();
  }
  std::string OptionalString(const json& object, const std::string& key, const std::string& path) const {
    const json* v = Find(object, key);
    if (v == nullptr) return "";
    if (!v->is_string()) Fail(Join(path, key), "a string");
    return v->get<std::string>();
  }
  const json& Array(const json& object, const std::string& key, const std::string& path) const {
    const json& v = Get(object, key, path);
    if (!v.is_array()) Fail(Join(path, key), "an array");
    return v;
  }
  [[noreturn]] void Fail(const std::string& field, const std::string& expected) const {
    throw Error("review.input", "wrong type (expected " + expected + ")", Where(field));
  }
  Location Where(const std::string& field) const { return {.file = file_, .field = field}; }
  const std::string& file() const { return file_; }

 private:
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  std::string file_;
};

std::string Index(const std::string& array, size_t i) { return array + "[" + std::to_string(i) + "]"; }

json ParseFile(const std::string& path, bool required) {
  if (!required && !std::filesystem::exists(path)) return nullptr;
  const std::string text = ReadFile(path);
  return ParseJsonText(text, path, "review.input");
}

}  // namespace

int AssignLanes(std::vector<ReviewGesture>& gestures) {
  std::vector<double> lane_end;  // end of the last bar in each lane
  for (ReviewGesture& g : gestures) {
    size_t lane = 0;
    while (lane < lane_end.size() && lane_end[lane] > g.start_ms) ++lane;
    if (lane == lane_end.size()) lane_end.push_back(0.0);
    lane_end[lane] = g.end_ms;
    g.lane = static_cast<int>(lane);
  }
  return std::max<int>(1, static_cast<int>(lane_end.size()));
}

ReviewData ReviewDataFromJson(const RenderJson& in, const ReviewParams& params) {
  ReviewData data;
  const Reader tl(in.timeline_name);
  const Reader tm(in.timing_name);
  const Reader wd(in.words_name);
  const Reader pr(in.prediction_name);

  data.emotion = tl.String(in.timeline, "emotion", "");
  data.mapping = params.mapping.empty() ? tl.OptionalString(in.timeline, "library", "") : params.mapping;
  data.duration_ms = tl.Number(in.timeline, "audio_end_ms", "");
  data.video = params.video;

  const json& words = tl.Array(in.timeline, "words", "");
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string path = Index("words", i);
    ReviewWord w;
    w.index = tl.Int(words[i], "index", path);
    w.text = tl.String(words[i], "text", path);
    w.start_ms = tl.Number(words[i], "start_ms", path);
    w.end_ms = tl.Number(words[i], "end_ms", path);
    data.words.push_back(std::move(w));
  }

  const json& gestures = tl.Array(in.timeline, "gestures", "");
  for (size_t i = 0; i < gestures.size(); ++i) {
    const std::string path = Index("gestures", i);
    const json& g = gestures[i];
    ReviewGesture r;
    r.word = tl.String(g, "word", path);
    r.word_index = tl.Int(g, "word_index", path);
    r.word_onset_ms = tl.Number(g, "word_onset_ms", path);
    r.clip = tl.String(g, "clip", path);
    r.bin = tl.OptionalString(g, "bin", path);
    r.intensity = tl.OptionalNumber(g, "intensity", path).value_or(0.0);
    r.adjustment = tl.OptionalString(g, "adjustment", path);
    r.start_ms = tl.Number(g, "start_ms", path);
    r.end_ms = tl.Number(g, "end_ms", path);
    r.planned_stroke_ms = tl.Number(g, "planned_stroke_ms", path);
    data.gestures.push_back(std::move(r));
  }

  if (in.timeline.contains("dropped")) {
    const json& dropped = tl.Array(in.timeline, "dropped", "");
    for (size_t i = 0; i < dropped.size(); ++i) {
      const std::string path = Index("dropped", i);
      ReviewDropped d;
      d.word = tl.String(dropped[i], "word", path);
      d.word_index = tl.Int(dropped[i], "word_index", path);
      d.word_onset_ms = tl.Number(dropped[i], "word_onset_ms", path);
      d.clip = tl.OptionalString(dropped[i], "clip", path);
      d.reason_id = tl.OptionalString(dropped[i], "reason_id", path);
      d.reason = tl.OptionalString(dropped[i], "reason", path);
      data.dropped.push_back(std::move(d));
    }
  }

  // timing.json measures the timeline's gestures one by one, in the same order.
  const json& measured = tm.Array(in.timing, "gestures", "");
  if (measured.size() != data.gestures.size()) {
    throw Error("review.mismatch",
                "timing.json measures " + std::to_string(measured.size()) + " gestures but " + in.timeline_name +
                    " schedules " + std::to_string(data.gestures.size()) + " (files from different renders?)",
                tm.Where("gestures"));
  }
  for (size_t i = 0; i < measured.size(); ++i) {
    const std::string path = Index("gestures", i);
    const json& m = measured[i];
    ReviewGesture& r = data.gestures[i];
    const int word_index = tm.Int(m, "word_index", path);
    const std::string clip = tm.String(m, "clip", path);
    if (word_index != r.word_index || clip != r.clip) {
      throw Error("review.mismatch",
                  "measures '" + clip + "' on word " + std::to_string(word_index) + " but " + in.timeline_name +
                      " has '" + r.clip + "' on word " + std::to_string(r.word_index) + " there",
                  tm.Where(path));
    }
    r.sim_stroke_ms = tm.Number(m, "sim_stroke_ms", path);
    r.delta_ms = tm.Number(m, "delta_ms", path);
    r.frame_stroke_ms = tm.OptionalNumber(m, "frame_stroke_ms", path);
    r.band = tm.String(m, "band", path);
  }
  const json& s = tm.Get(in.timing, "summary", "");
  data.summary.gestures = tm.Int(s, "gestures", "summary");
  data.summary.tight = tm.Int(s, "tight", "summary");
  data.summary.lenient = tm.Int(s, "lenient", "summary");
  data.summary.miss = tm.Int(s, "miss", "summary");
  const json& pass = tm.Get(s, "pass", "summary");
  if (!pass.is_boolean()) tm.Fail("summary.pass", "true or false");
  data.summary.pass = pass.get<bool>();
  data.summary.mean_delta_ms = tm.Number(s, "mean_delta_ms", "summary");
  data.summary.max_abs_delta_ms = tm.Number(s, "max_abs_delta_ms", "summary");
  data.summary.mean_sim_lag_ms = tm.OptionalNumber(s, "mean_sim_lag_ms", "summary").value_or(0.0);
  data.summary.max_sim_frame_disagreement_ms = tm.OptionalNumber(s, "max_sim_frame_disagreement_ms", "summary");
  data.summary.frame_period_ms = tm.OptionalNumber(s, "frame_period_ms", "summary").value_or(0.0);
  if (const json* bands = tm.Find(s, "bands")) {
    data.summary.lenient_abs_ms = tm.Number(*bands, "lenient_abs_ms", "summary.bands");
    const json& tight = tm.Array(*bands, "tight_ms", "summary.bands");
    if (tight.size() != 2 || !tight[0].is_number() || !tight[1].is_number()) {
      tm.Fail("summary.bands.tight_ms", "[min, max] in ms");
    }
    data.summary.tight_min_ms = tight[0].get<double>();
    data.summary.tight_max_ms = tight[1].get<double>();
  }

  if (!in.words.is_null()) {
    data.text = wd.OptionalString(in.words, "text", "");
    data.speech_source = wd.OptionalString(in.words, "source", "");
    if (const auto d = wd.OptionalNumber(in.words, "duration_ms", ""))
      data.duration_ms = std::max(data.duration_ms, *d);
  }
  if (!in.prediction.is_null()) {
    data.predictor = pr.OptionalString(in.prediction, "model", "");
    if (data.text.empty()) data.text = pr.OptionalString(in.prediction, "text", "");
  }
  if (data.text.empty()) {
    for (const ReviewWord& w : data.words) data.text += (data.text.empty() ? "" : " ") + w.text;
  }
  for (const ReviewGesture& g : data.gestures) data.duration_ms = std::max(data.duration_ms, g.end_ms);
  data.lanes = AssignLanes(data.gestures);
  return data;
}

ReviewData LoadRenderFolder(const std::string& dir, const LoadParams& params) {
  const std::filesystem::path folder(dir);
  RenderJson in;
  in.words_name = (folder / "words.json").string();
  in.timeline_name = (folder / "timeline.json").string();
  in.timing_name = (folder / "timing.json").string();
  in.prediction_name = (folder / "prediction.json").string();
  in.words = ParseFile(in.words_name, /*required=*/false);
  in.timeline = ParseFile(in.timeline_name, /*required=*/true);
  in.timing = ParseFile(in.timing_name, /*required=*/true);
  in.prediction = ParseFile(in.prediction_name, /*required=*/false);
  ReviewParams review;
  review.mapping = params.mapping;
  if (std::filesystem::exists(folder / "video.mp4")) review.video = "video.mp4";
  return ReviewDataFromJson(in, review);
}

}  // namespace gesture::review
