#include "schedule/timeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "text/words.h"

namespace gesture::schedule {

namespace {

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

std::vector<int> MapTracks(const animation::Clip& clip, const std::vector<std::string>& joints) {
  std::vector<int> map;
  for (const auto& track : clip.tracks()) {
    auto it = std::find(joints.begin(), joints.end(), track.joint);
    map.push_back(it == joints.end() ? -1 : static_cast<int>(it - joints.begin()));
  }
  return map;
}

// Fade length (ms) starting at t_ms such that the fade alone (smoothstep, peak slope 1.5/T) moves no joint faster
// than fraction x its velocity limit; never below blend_ms.
double FadeMs(const ScheduledGesture& g, double t_ms, const animation::RobotLimits& robot, const ScheduleParams& p) {
  double fade = p.blend_ms;
  const double local_s = (t_ms - g.start_ms) / 1000.0;
  const auto& tracks = g.clip_ptr->tracks();
  for (size_t k = 0; k < tracks.size(); ++k) {
    if (g.joint_of_track[k] < 0) continue;
    const double v = std::abs(tracks[k].ValueAt(local_s));
    const double vmax = robot.joints[static_cast<size_t>(g.joint_of_track[k])].velocity * p.fade_speed_fraction;
    fade = std::max(fade, 1000.0 * 1.5 * v / vmax);
  }
  return fade;
}

}  // namespace

double ScheduledGesture::WeightAt(double t_ms) const {
  if (t_ms < start_ms || t_ms >= end_ms) return 0.0;
  if (t_ms < fade_start_ms) return 1.0;
  return 1.0 - SmoothStep((t_ms - fade_start_ms) / (end_ms - fade_start_ms));
}

Timeline BuildTimeline(const std::vector<WordPrediction>& predictions, const std::vector<WordTiming>& timings,
                       Emotion emotion, const animation::Library& library, const ScheduleParams& params) {
  if (params.lead_ms < kTightBandMinMs || params.lead_ms > kTightBandMaxMs)
    throw Error("schedule.lead_out_of_band",
                "lead " + Fmt(params.lead_ms) + " ms is outside the tight band [-160, 0] ms (stroke - onset)",
                {.field = "lead_ms"});
  if (!(params.blend_ms > 0.0)) throw Error("schedule.params", "blend_ms must be > 0", {.field = "blend_ms"});
  if (!(params.fade_speed_fraction > 0.0))
    throw Error("schedule.params", "fade_speed_fraction must be > 0", {.field = "fade_speed_fraction"});

  Timeline tl;
  tl.words_ = timings;
  tl.emotion_ = emotion;
  tl.params_ = params;
  tl.robot_ = library.robot();
  tl.library_source_ = library.source();
  for (const auto& j : tl.robot_.joints) tl.joint_names_.push_back(j.name);
  tl.idle_ = library.idle();
  if (tl.idle_) tl.idle_joint_of_track_ = MapTracks(*tl.idle_, tl.joint_names_);
  tl.audio_end_ms_ = params.audio_end_ms;
  if (tl.audio_end_ms_ < 0.0) tl.audio_end_ms_ = timings.empty() ? 0.0 : timings.back().end_ms;

  // 1. One candidate per placed word: clip for (emotion, bin), stroke at onset + lead.
  std::vector<ScheduledGesture> candidates;
  auto drop = [&](const ScheduledGesture& g, const char* id, const std::string& why) {
    tl.dropped_.push_back({g.word, g.word_index, g.word_onset_ms, g.intensity, g.clip, id, why});
  };
  for (size_t i = 0; i < predictions.size(); ++i) {
    const WordPrediction& p = predictions[i];
    const std::string field = "predictions[" + std::to_string(i) + "]";
    if (p.word_index < 0 || static_cast<size_t>(p.word_index) >= timings.size())
      throw Error("schedule.word_index",
                  "word_index " + std::to_string(p.word_index) + " has no word timing (" +
                      std::to_string(timings.size()) + " timings)",
                  {.field = field});
    const WordTiming& w = timings[static_cast<size_t>(p.word_index)];
    // Same word up to case and apostrophe form ("Don't" / "don’t"), as text::NormalizeWord folds them.
    if (text::NormalizeWord(p.word) != text::NormalizeWord(w.text))
      throw Error("schedule.word_mismatch",
                  "prediction word '" + p.word + "' but timing " + std::to_string(p.word_index) + " is '" + w.text + "'",
                  {.field = field});
    if (!p.placement) continue;
    const auto& bin = library.BinFor(p.intensity);
    const auto& clips = library.ClipsFor(emotion, bin.name);
    // Deterministic choice among several clips: by word index, so the same input always gives the same clip.
    const animation::ClipPtr& clip = clips[static_cast<size_t>(p.word_index) % clips.size()];
    ScheduledGesture g;
    g.word = w.text;
    g.word_index = p.word_index;
    g.word_onset_ms = w.start_ms;
    g.intensity = p.intensity;
    g.bin = bin.name;
    g.clip = clip->name();
    g.clip_ptr = clip;
    g.joint_of_track = MapTracks(*clip, tl.joint_names_);
    g.planned_stroke_ms = w.start_ms + params.lead_ms;
    if (const auto lag = params.stroke_lag_ms.find(clip->name()); lag != params.stroke_lag_ms.end()) {
      g.stroke_lag_ms = lag->second;
    }
    g.start_ms = g.planned_stroke_ms - clip->sync().stroke * 1000.0 - g.stroke_lag_ms;
    g.end_ms = g.fade_start_ms = g.start_ms + clip->duration_s() * 1000.0;
    g.adjustment = kAdjustNone;

    // 2. Never before t = 0: shift to start at 0 while the stroke stays in the tight band, else drop.
    if (g.start_ms < 0.0) {
      const double shift = -g.start_ms;
      const double delta = g.planned_stroke_ms + shift - g.word_onset_ms;
      if (delta > kTightBandMaxMs) {
        drop(g, kDropBeforeStart,
             "clip '" + g.clip + "' needs " + Fmt(clip->sync().stroke * 1000.0 + g.stroke_lag_ms) +
                 " ms before its stroke; starting at 0 " +
                 "puts the stroke " + Fmt(delta) + " ms after the word onset (tight band ends at 0)");
        continue;
      }
      g.start_ms = 0.0;
      g.planned_stroke_ms += shift;
      g.end_ms = g.fade_start_ms = g.end_ms + shift;
      g.adjustment = kAdjustShifted;
    }
    // 3. Room to stroke and settle before the audio ends.
    if (g.planned_stroke_ms + params.blend_ms > tl.audio_end_ms_) {
      drop(g, kDropAfterEnd,
           "stroke at " + Fmt(g.planned_stroke_ms) + " ms leaves less than " + Fmt(params.blend_ms) +
               " ms to settle before the audio end at " + Fmt(tl.audio_end_ms_) + " ms");
      continue;
    }
    candidates.push_back(std::move(g));
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.planned_stroke_ms != b.planned_stroke_ms ? a.planned_stroke_ms < b.planned_stroke_ms
                                                      : a.word_index < b.word_index;
  });

  // 4. Overlaps. A gesture that starts before the kept previous one reaches its relax point conflicts with it:
  //    the higher intensity wins (ties: the earlier one stays). One that starts after the relax point cuts it (5).
  std::vector<ScheduledGesture> kept;
  for (auto& g : candidates) {
    bool g_dropped = false;
    while (!kept.empty()) {
      ScheduledGesture& prev = kept.back();
      const double prev_relax = prev.SyncMs(prev.clip_ptr->sync().relax);
      if (g.start_ms >= prev_relax) break;
      if (g.intensity > prev.intensity) {
        drop(prev, kDropOverlap,
             "'" + g.word + "' (intensity " + Fmt(g.intensity * 100) + "%) starts at " + Fmt(g.start_ms) +
                 " ms, before this gesture's relax point at " + Fmt(prev_relax) + " ms, and is stronger");
        kept.pop_back();
        continue;
      }
      drop(g, kDropOverlap,
           "starts at " + Fmt(g.start_ms) + " ms, before the relax point (" + Fmt(prev_relax) + " ms) of '" +
               prev.word + "' (intensity " + Fmt(prev.intensity * 100) + "%), which is at least as strong");
      g_dropped = true;
      break;
    }
    if (!g_dropped) kept.push_back(std::move(g));
  }

  // 5. Cuts: the earlier gesture fades out from the later one's start.
  for (size_t i = 0; i + 1 < kept.size(); ++i) {
    ScheduledGesture& prev = kept[i];
    const double next_start = kept[i + 1].start_ms;
    if (next_start >= prev.end_ms) continue;
    const double fade = FadeMs(prev, next_start, tl.robot_, params);
    prev.fade_start_ms = next_start;
    prev.end_ms = std::min(prev.end_ms, next_start + fade);
    prev.adjustment = kAdjustCutByNext;
  }

  // 6. Audio end: everything is back home (weight 0) at audio_end_ms; the fade never starts before the stroke.
  for (auto& g : kept) {
    if (g.end_ms <= tl.audio_end_ms_) continue;
    double fade = FadeMs(g, tl.audio_end_ms_ - params.blend_ms, tl.robot_, params);
    g.fade_start_ms = std::max({g.planned_stroke_ms, std::min(g.fade_start_ms, tl.audio_end_ms_ - fade)});
    g.end_ms = tl.audio_end_ms_;
    g.adjustment = kAdjustCutAtEnd;
  }

  std::sort(tl.dropped_.begin(), tl.dropped_.end(),
            [](const auto& a, const auto& b) { return a.word_index < b.word_index; });
  tl.gestures_ = std::move(kept);
  return tl;
}

TimelineSample Timeline::Sample(double time_s) const {
  TimelineSample out;
  Sample(time_s, out);
  return out;
}

void Timeline::Sample(double time_s, TimelineSample& out) const {
  out.positions.assign(joint_names_.size(), 0.0);  // home pose
  const double t_ms = time_s * 1000.0;
  // The idle layer is crossfaded with the gestures: it fades out over blend_ms after a gesture starts and back in
  // over its last blend_ms (or its fade), so breathing never shifts a stroke's peak.
  double gesture_envelope = 0.0;
  for (const ScheduledGesture& g : gestures_) {
    if (g.start_ms > t_ms) break;  // sorted by start
    const double w = g.WeightAt(t_ms);
    if (w <= 0.0) continue;
    const double ramp_in = SmoothStep((t_ms - g.start_ms) / params_.blend_ms);
    const double ramp_out = SmoothStep((g.end_ms - t_ms) / params_.blend_ms);
    gesture_envelope = std::max(gesture_envelope, std::min({ramp_in, ramp_out, w}));
  }
  const double idle_weight = params_.idle_weight * (1.0 - gesture_envelope);
  animation::EyeColors eyes{{0.8, 0.85, 1.0}, {0.8, 0.85, 1.0}};
  if (idle_) {
    const auto& tracks = idle_->tracks();
    const double idle_t = std::fmod(std::max(time_s, 0.0), idle_->duration_s());
    for (size_t k = 0; k < tracks.size(); ++k) {
      const int j = idle_joint_of_track_[k];
      if (j >= 0) out.positions[static_cast<size_t>(j)] += idle_weight * tracks[k].ValueAt(idle_t);
    }
    if (auto e = idle_->EyesAt(time_s)) eyes = *e;
  }
  auto lerp = [](const animation::Rgb& a, const animation::Rgb& b, double w) {
    return animation::Rgb{a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w};
  };
  for (const ScheduledGesture& g : gestures_) {
    if (g.start_ms > t_ms) break;
    const double w = g.WeightAt(t_ms);
    if (w <= 0.0) continue;
    const double local_s = (t_ms - g.start_ms) / 1000.0;
    const auto& tracks = g.clip_ptr->tracks();
    for (size_t k = 0; k < tracks.size(); ++k) {
      const int j = g.joint_of_track[k];
      if (j >= 0) out.positions[static_cast<size_t>(j)] += w * tracks[k].ValueAt(local_s);
    }
    if (auto e = g.clip_ptr->EyesAt(local_s)) {
      eyes.left = lerp(eyes.left, e->left, w);
      eyes.right = lerp(eyes.right, e->right, w);
    }
  }
  for (size_t j = 0; j < out.positions.size(); ++j) out.positions[j] = robot_.Clamp(j, out.positions[j]);
  out.eyes = eyes;
}

}  // namespace gesture::schedule
