#include "review/review_data.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_reader.h"
#include "core/json_util.h"

namespace gesture::review {
namespace {

using nlohmann::json;

json ParseFile(const std::string& path, bool required, const std::string& id) {
  if (!required && !std::filesystem::exists(path)) return nullptr;
  return ParseJsonText(ReadFile(path), path, id);
}

}  // namespace

std::vector<bool> WordsWithGesture(const ReviewData& data) {
  std::vector<int> gesture_words;
  for (const ReviewGesture& g : data.gestures) gesture_words.push_back(g.word_index);
  std::sort(gesture_words.begin(), gesture_words.end());
  std::vector<bool> out(data.words.size(), false);
  for (size_t i = 0; i < data.words.size(); ++i)
    out[i] = std::binary_search(gesture_words.begin(), gesture_words.end(), data.words[i].index);
  return out;
}

WordByIndex::WordByIndex(const std::vector<ReviewWord>& words) {
  for (const ReviewWord& w : words) sorted_.emplace_back(w.index, &w);
  // Stable: of words that share an index the first stays first, as a scan of the list finds it.
  std::stable_sort(sorted_.begin(), sorted_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

const ReviewWord* WordByIndex::Find(int index) const {
  const auto it =
      std::lower_bound(sorted_.begin(), sorted_.end(), index, [](const auto& entry, int i) { return entry.first < i; });
  return it != sorted_.end() && it->first == index ? it->second : nullptr;
}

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
  const report::TimelineFile plan = report::TimelineFileFromJson(in.timeline, in.timeline_name);
  const report::TimingReport measured = report::TimingReportFromJson(in.timing, in.timing_name);

  ReviewData data;
  data.emotion = plan.emotion;
  data.mapping = params.mapping.empty() ? plan.library : params.mapping;
  data.duration_ms = plan.audio_end_ms;
  data.video = params.video;
  data.words = plan.words;
  data.dropped = plan.dropped;
  data.beat_layer = plan.beat_layer;
  data.beats = plan.beats;
  for (const report::TimelineGesture& g : plan.gestures) {
    ReviewGesture r;
    static_cast<report::TimelineGesture&>(r) = g;
    data.gestures.push_back(std::move(r));
  }

  // timing.json measures the timeline's gestures one by one, in the same order.
  const Location timing_gestures{.file = in.timing_name, .field = "gestures"};
  if (measured.gestures.size() != data.gestures.size()) {
    throw Error("review.mismatch",
                "timing.json measures " + std::to_string(measured.gestures.size()) + " gestures but " +
                    in.timeline_name + " schedules " + std::to_string(data.gestures.size()) +
                    " (files from different renders?)",
                timing_gestures);
  }
  for (size_t i = 0; i < measured.gestures.size(); ++i) {
    const report::MeasuredStroke& m = measured.gestures[i];
    ReviewGesture& r = data.gestures[i];
    if (m.planned.word_index != r.word_index || m.planned.clip != r.clip) {
      throw Error("review.mismatch",
                  "measures '" + m.planned.clip + "' on word " + std::to_string(m.planned.word_index) + " but " +
                      in.timeline_name + " has '" + r.clip + "' on word " + std::to_string(r.word_index) + " there",
                  {.file = in.timing_name, .field = JsonField("gestures", i)});
    }
    r.sim_stroke_ms = m.sim_stroke_ms;
    r.delta_ms = m.delta_ms;
    r.frame_stroke_ms = m.frame_stroke_ms;
    r.band = std::string(report::BandName(m.band));
  }
  data.summary = measured.summary;
  data.bands = measured.bands;
  data.video_check = measured.video;

  // words.json and prediction.json only label the page.
  if (!in.words.is_null()) {
    const JsonReader wd(in.words_name, "review.input");
    data.text = wd.OptionalString(in.words, "text", "");
    data.speech_source = wd.OptionalString(in.words, "source", "");
    if (const auto d = wd.OptionalNumber(in.words, "duration_ms", ""))
      data.duration_ms = std::max(data.duration_ms, *d);
  }
  if (!in.prediction.is_null()) {
    const JsonReader pr(in.prediction_name, "review.input");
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
  in.words = ParseFile(in.words_name, /*required=*/false, "review.input");
  in.timeline = ParseFile(in.timeline_name, /*required=*/true, "report.input");
  in.timing = ParseFile(in.timing_name, /*required=*/true, "report.input");
  in.prediction = ParseFile(in.prediction_name, /*required=*/false, "review.input");
  ReviewParams review;
  review.mapping = params.mapping;
  if (std::filesystem::exists(folder / "video.mp4")) review.video = "video.mp4";
  return ReviewDataFromJson(in, review);
}

}  // namespace gesture::review
