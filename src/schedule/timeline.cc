#include "schedule/timeline.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "core/format.h"
#include "schedule/overrides.h"
#include "text/words.h"

namespace gesture::schedule {

namespace {

constexpr double kBlendStepMs = 2.0;     // sampling of the blend check (the control step of the simulation)
constexpr double kHandoffStepMs = 10.0;  // hand-over times tried, from the earliest possible on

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
    const double v = std::abs(g.amplitude * tracks[k].ValueAt(local_s));
    const double vmax = robot.joints[static_cast<size_t>(g.joint_of_track[k])].velocity * p.fade_speed_fraction;
    fade = std::max(fade, 1000.0 * 1.5 * v / vmax);
  }
  return fade;
}

// Commanded targets (no idle layer, no clamping) of a few gestures at t_ms, added into q (one per joint).
void AddGestures(const std::vector<const ScheduledGesture*>& gestures, double t_ms, std::vector<double>& q) {
  for (const ScheduledGesture* g : gestures) {
    const double w = g->WeightAt(t_ms);
    if (w <= 0.0) continue;
    const double local_s = (t_ms - g->start_ms) / 1000.0;
    const auto& tracks = g->clip_ptr->tracks();
    for (size_t k = 0; k < tracks.size(); ++k) {
      const int j = g->joint_of_track[k];
      if (j >= 0) q[static_cast<size_t>(j)] += w * g->amplitude * tracks[k].ValueAt(local_s);
    }
  }
}

// Can `next` be reached as blended (with `prev` fading out, or alone entering late)? Samples the commanded
// targets every 2 ms from the blend's start to next's stroke: no joint may move faster than
// velocity_fraction x its limit, and next's stroke joint must peak (in its stroke direction, measured from home
// over the window the timing check searches) within stroke_visible_ms of next's commanded stroke.
// Returns "" when reachable, else why not.
// Time (ms, 1 ms steps) of the peak of g's stroke joint, in its stroke direction and measured from home, over the
// window the timing check searches around g's commanded stroke, with `active` blended; nullopt if g has no
// stroke direction.
std::optional<double> BlendedStrokePeakMs(const std::vector<const ScheduledGesture*>& active, const ScheduledGesture& g,
                                          const animation::RobotLimits& robot) {
  const int sign = g.clip_ptr->StrokeDirection();
  const auto joint = std::find_if(robot.joints.begin(), robot.joints.end(),
                                  [&](const auto& jl) { return jl.name == g.clip_ptr->stroke_joint(); });
  if (sign == 0 || joint == robot.joints.end()) return std::nullopt;
  const size_t sj = static_cast<size_t>(joint - robot.joints.begin());
  const double stroke_ms = g.CommandedStrokeMs();
  const double from = std::max(g.entry_ms, stroke_ms - report::kStrokeSearchBeforeMs);
  const double to = std::min(g.end_ms, stroke_ms + report::kStrokeSearchAfterMs);
  std::vector<double> q(robot.joints.size(), 0.0);
  double best = -1e300, best_t = stroke_ms;
  for (double t = from; t <= to + 1e-9; t += 1.0) {
    std::fill(q.begin(), q.end(), 0.0);
    AddGestures(active, t, q);
    if (sign * q[sj] > best) best = sign * q[sj], best_t = t;
  }
  return best_t;
}

std::string CheckBlend(const ScheduledGesture* before_prev, const ScheduledGesture* prev, const ScheduledGesture& next,
                       double blend_start_ms, const animation::RobotLimits& robot, const ScheduleParams& p) {
  std::vector<const ScheduledGesture*> active{&next};
  if (prev) active.push_back(prev);
  if (before_prev) active.push_back(before_prev);
  const double stroke_ms = next.CommandedStrokeMs();
  if (stroke_ms - blend_start_ms < 2.0 * kBlendStepMs)
    return "only " + FormatFixed(stroke_ms - blend_start_ms, 1) + " ms between the blend start and the stroke";
  const size_t n = robot.joints.size();
  std::vector<double> q(n, 0.0), q_prev(n, 0.0);
  AddGestures(active, blend_start_ms, q_prev);
  for (double t = blend_start_ms + kBlendStepMs; t <= stroke_ms + 1e-9; t += kBlendStepMs) {
    std::fill(q.begin(), q.end(), 0.0);
    AddGestures(active, t, q);
    for (size_t j = 0; j < n; ++j) {
      const double speed = std::abs(q[j] - q_prev[j]) / (kBlendStepMs / 1000.0);
      const double limit = robot.joints[j].velocity * p.velocity_fraction;
      // speeds to 3 significant digits: the eye joints' limits are 0.15 m/s
      if (speed > limit)
        return "the blend moves " + robot.joints[j].name + " at " + FormatNumber(speed, 3) + " " +
               robot.joints[j].VelocityUnit() + " at " + FormatFixed(t, 1) + " ms, above " + FormatNumber(limit, 3) +
               " " + robot.joints[j].VelocityUnit() + " (" + FormatFixed(p.velocity_fraction * 100, 1) +
               "% of its limit)";
    }
    std::swap(q, q_prev);
  }
  // Both strokes must stay visible: each the peak of its stroke joint over the window the timing check searches.
  for (const ScheduledGesture* g : {prev, &next}) {
    if (!g) continue;
    const auto peak = BlendedStrokePeakMs(active, *g, robot);
    if (peak && std::abs(*peak - g->CommandedStrokeMs()) > p.stroke_visible_ms)
      return "blending '" + (prev ? prev->word : std::string("(home)")) + "' into '" + next.word + "' moves the " +
             g->clip_ptr->stroke_joint() + " peak of '" + g->word + "' to " + FormatFixed(*peak, 1) +
             " ms, away from its stroke at " + FormatFixed(g->CommandedStrokeMs(), 1) + " ms";
  }
  return "";
}
}  // namespace

double ScheduledGesture::WeightAt(double t_ms) const {
  if (t_ms < start_ms || t_ms < entry_ms || t_ms >= end_ms) return 0.0;
  double w = 1.0;
  if (t_ms < full_weight_ms) w = SmoothStep((t_ms - entry_ms) / (full_weight_ms - entry_ms));
  if (t_ms >= fade_start_ms) w *= 1.0 - SmoothStep((t_ms - fade_start_ms) / (end_ms - fade_start_ms));
  return w;
}

Timeline BuildTimeline(const std::vector<WordPrediction>& predictions, const std::vector<WordTiming>& timings,
                       Emotion emotion, const animation::Library& library, const ScheduleParams& params) {
  if (params.lead_ms < report::kTightBandMinMs || params.lead_ms > report::kTightBandMaxMs)
    throw Error(
        "schedule.lead_out_of_band",
        "lead " + FormatFixed(params.lead_ms, 1) + " ms is outside the tight band [-160, 0] ms (stroke - onset)",
        {.field = "lead_ms"});
  if (!(params.blend_ms > 0.0)) throw Error("schedule.params", "blend_ms must be > 0", {.field = "blend_ms"});
  if (!(params.fade_speed_fraction > 0.0))
    throw Error("schedule.params", "fade_speed_fraction must be > 0", {.field = "fade_speed_fraction"});

  // One pass of rules 1-7. kept_previous (word index -> clip of the kept gesture before that word) replaces the
  // previous placed word's clip in the variant choice.
  auto build = [&](const std::vector<std::string>* kept_previous) -> Timeline {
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
    // Markup overrides by word index (docs/markup.md), and which words a "force" mark placed.
    const std::vector<const text::WordOverride*> override_of = OverridesByWord(params.overrides, timings.size());
    std::string previous_clip;  // clip of the previous placed word, so that variants do not repeat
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
        throw Error(
            "schedule.word_mismatch",
            "prediction word '" + p.word + "' but timing " + std::to_string(p.word_index) + " is '" + w.text + "'",
            {.field = field});
      // The prediction's placement and intensity, or what the word's mark makes of them (force/none, clip=, bin=,
      // lead=; overrides.h).
      const ResolvedWord r =
          ResolveWord(p, override_of[static_cast<size_t>(p.word_index)], emotion, library, params.lead_ms);
      if (!r.placed) continue;
      // Deterministic choice among the bin's variants (animation::Library::ChooseVariant): by word index, never
      // the clip of the gesture placed just before when the bin has another.
      if (kept_previous) previous_clip = (*kept_previous)[static_cast<size_t>(p.word_index)];
      const animation::ClipPtr& clip = r.clip ? r.clip
                                              : library.ChooseVariant(emotion, r.bin, p.word_index, previous_clip);
      ScheduledGesture g;
      g.word = w.text;
      g.word_index = p.word_index;
      g.word_onset_ms = w.start_ms;
      g.intensity = r.intensity;
      g.bin = r.bin;
      g.clip = clip->name();
      g.clip_ptr = clip;
      if (const animation::ClipRemap* remap = library.RemapOf(emotion, r.bin, g.clip)) g.remap = *remap;
      // The bin the gesture plays (a mark may name another than the intensity's); the scale follows the intensity
      // inside it.
      const auto bin_it = std::find_if(library.bins().begin(), library.bins().end(),
                                       [&](const animation::IntensityBin& b) { return b.name == r.bin; });
      g.amplitude = animation::AmplitudeScale(
          *clip, bin_it != library.bins().end() ? *bin_it : library.BinFor(g.intensity), g.intensity);
      previous_clip = clip->name();
      g.joint_of_track = MapTracks(*clip, tl.joint_names_);
      g.planned_stroke_ms = w.start_ms + r.lead_ms;
      if (const auto lag = params.stroke_lag_ms.find(clip->name()); lag != params.stroke_lag_ms.end()) {
        g.stroke_lag_ms = lag->second;
      }
      g.start_ms = g.planned_stroke_ms - clip->sync().stroke * 1000.0 - g.stroke_lag_ms;
      g.end_ms = g.fade_start_ms = g.start_ms + clip->duration_s() * 1000.0;
      g.adjustment = kAdjustNone;
      g.entry_ms = g.full_weight_ms = g.start_ms;
      if (const auto u = params.unreachable_words.find(g.word_index); u != params.unreachable_words.end()) {
        drop(g, kDropUnreachable, u->second);
        continue;
      }

      // 2. Never before t = 0: shift to start at 0 while the stroke stays in the tight band; else enter the clip
      //    part-way through its preparation, faded in from home at 0 (co-articulation), if that is reachable;
      //    else drop.
      if (g.start_ms < 0.0) {
        const double shift = -g.start_ms;
        const double delta = g.planned_stroke_ms + shift - g.word_onset_ms;
        if (delta <= report::kTightBandMaxMs) {
          g.start_ms = g.entry_ms = g.full_weight_ms = 0.0;
          g.planned_stroke_ms += shift;
          g.end_ms = g.fade_start_ms = g.end_ms + shift;
          g.adjustment = kAdjustShifted;
        } else {
          std::string why = "co-articulation is off";
          if (params.coarticulate) {
            g.entry_ms = 0.0;
            g.full_weight_ms = g.CommandedStrokeMs();
            why = g.full_weight_ms > 0.0 ? CheckBlend(nullptr, nullptr, g, 0.0, tl.robot_, params)
                                         : "its stroke is commanded before the audio start";
          }
          if (!why.empty()) {
            drop(g, kDropBeforeStart,
                 "clip '" + g.clip + "' needs " + FormatFixed(clip->sync().stroke * 1000.0 + g.stroke_lag_ms, 1) +
                     " ms before its stroke; starting at 0 puts the stroke " + FormatFixed(delta, 1) +
                     " ms after the word onset (tight band ends at 0), and entering it late fails: " + why);
            continue;
          }
          g.adjustment = kAdjustEnteredLate;
        }
      }
      // 3. Room to stroke and settle before the audio ends.
      if (g.planned_stroke_ms + params.blend_ms > tl.audio_end_ms_) {
        drop(g, kDropAfterEnd,
             "stroke at " + FormatFixed(g.planned_stroke_ms, 1) + " ms leaves less than " +
                 FormatFixed(params.blend_ms, 1) + " ms to settle before the audio end at " +
                 FormatFixed(tl.audio_end_ms_, 1) + " ms");
        continue;
      }
      g.forced = r.forced;
      candidates.push_back(std::move(g));
    }
    std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
      return a.planned_stroke_ms != b.planned_stroke_ms ? a.planned_stroke_ms < b.planned_stroke_ms
                                                        : a.word_index < b.word_index;
    });

    // 4. Overlaps. A gesture that starts before the kept previous one reaches its relax point conflicts with it.
    //    With co-articulation it is blended from the previous stroke when the blend is reachable (CheckBlend);
    //    otherwise the higher intensity wins (ties: the earlier one stays). One that starts after the relax point
    //    cuts it (5).
    std::vector<ScheduledGesture> kept;
    std::vector<ScheduledGesture> unblended;  // kept[i] as it was before a later gesture blended out of it
    auto pop_kept = [&] {
      kept.pop_back();
      unblended.pop_back();
      if (!kept.empty()) kept.back() = unblended.back();
    };
    for (auto& g : candidates) {
      bool g_dropped = false;
      std::string unreachable;
      while (!kept.empty()) {
        ScheduledGesture& prev = kept.back();
        const double prev_relax = prev.SyncMs(prev.clip_ptr->sync().relax);
        if (g.start_ms >= prev_relax) break;
        if (params.coarticulate) {
          // Hand over once the robot has made the previous stroke: the previous gesture fades out while this
          // one's preparation fades in (or plays in full, when it starts after the hand-over), both done at this
          // gesture's commanded stroke.
          // The earliest hand-over that works: a later one lets the previous gesture retract further before the
          // blend (so its stroke stays a peak) but leaves less time to reach this stroke.
          const double earliest = std::max({g.start_ms, g.entry_ms, prev.planned_stroke_ms, prev.full_weight_ms});
          ScheduledGesture blended_prev = prev;
          ScheduledGesture blended = g;
          std::string why = "the previous stroke ('" + prev.word + "', " + FormatFixed(prev.planned_stroke_ms, 1) +
                            " ms) leaves no time before this stroke is commanded at " +
                            FormatFixed(g.CommandedStrokeMs(), 1) + " ms";
          for (double handoff = earliest; handoff < g.CommandedStrokeMs() - 2.0 * kBlendStepMs;
               handoff += kHandoffStepMs) {
            blended = g;
            blended_prev = prev;
            blended.entry_ms = handoff;
            blended.full_weight_ms = handoff > g.start_ms ? g.CommandedStrokeMs() : handoff;
            blended_prev.fade_start_ms = std::min(prev.fade_start_ms, handoff);
            blended_prev.end_ms = std::min(prev.end_ms, std::max(handoff + 1.0, g.CommandedStrokeMs()));
            const std::string at = CheckBlend(kept.size() >= 2 ? &kept[kept.size() - 2] : nullptr, &blended_prev,
                                              blended, handoff, tl.robot_, params);
            if (at.empty()) {
              why.clear();
              break;
            }
            // Report the earliest and the latest hand-over tried: one usually hides a stroke, the other is too fast.
            why = handoff == earliest ? "hand-over at " + FormatFixed(handoff, 1) + " ms: " + at
                                      : why.substr(0, why.find("; latest")) + "; latest hand-over at " +
                                            FormatFixed(handoff, 1) + " ms: " + at;
          }
          if (why.empty()) {
            blended_prev.adjustment = kAdjustBlendedIntoNext;
            blended.adjustment = kAdjustCoarticulated;
            blended.coarticulated_from = prev.word_index;
            prev = std::move(blended_prev);
            g = std::move(blended);
            break;
          }
          unreachable = why;
        }
        const char* reason_id = unreachable.empty() ? kDropOverlap : kDropUnreachable;
        const std::string detail = unreachable.empty() ? "" : " (co-articulation: " + unreachable + ")";
        // A gesture a 'force' mark placed wins against an unforced one; otherwise the stronger one stays.
        if (g.forced != prev.forced) {
          const ScheduledGesture& winner = g.forced ? g : prev;
          drop(g.forced ? prev : g, reason_id,
               "overlaps the gesture that a 'force' mark puts on '" + winner.word + "' (stroke at " +
                   FormatFixed(winner.planned_stroke_ms, 1) + " ms, relax at " +
                   FormatFixed(winner.SyncMs(winner.clip_ptr->sync().relax), 1) + " ms); a forced gesture wins" +
                   detail);
          if (g.forced) {
            pop_kept();
            unreachable.clear();
            continue;
          }
          g_dropped = true;
          break;
        }
        if (g.intensity > prev.intensity) {
          drop(prev, reason_id,
               "'" + g.word + "' (intensity " + FormatFixed(g.intensity * 100, 1) + "%) starts at " +
                   FormatFixed(g.start_ms, 1) + " ms, before this gesture's relax point at " +
                   FormatFixed(prev_relax, 1) + " ms, and is stronger" + detail);
          pop_kept();
          unreachable.clear();
          continue;
        }
        drop(g, reason_id,
             "starts at " + FormatFixed(g.start_ms, 1) + " ms, before the relax point (" + FormatFixed(prev_relax, 1) +
                 " ms) of '" + prev.word + "' (intensity " + FormatFixed(prev.intensity * 100, 1) +
                 "%), which is at least as strong" + detail);
        g_dropped = true;
        break;
      }
      if (!g_dropped) {
        unblended.push_back(g);
        kept.push_back(std::move(g));
      }
    }

    // 5. Cuts: the earlier gesture fades out from the later one's start (blended pairs already fade, in 4).
    for (size_t i = 0; i + 1 < kept.size(); ++i) {
      ScheduledGesture& prev = kept[i];
      if (kept[i + 1].coarticulated_from == prev.word_index) continue;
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
    for (const ScheduledGesture& g : tl.gestures_) tl.gesture_spans_.Add(g.start_ms, g.end_ms);
    return tl;
  };
  Timeline first = build(nullptr);
  // A gesture dropped between two kept ones can leave them on the same variant: choose once more, against the
  // clip of the kept gesture before each word (docs/animation-format.md, "Variant choice").
  std::vector<const ScheduledGesture*> by_word;
  for (const ScheduledGesture& g : first.gestures_) by_word.push_back(&g);
  std::sort(by_word.begin(), by_word.end(), [](auto* x, auto* y) { return x->word_index < y->word_index; });
  std::vector<std::string> kept_previous(timings.size());
  bool repeats = false;
  for (size_t k = 0, w = 0; w < timings.size(); ++w) {
    while (k < by_word.size() && by_word[k]->word_index < static_cast<int>(w)) ++k;
    if (k > 0) kept_previous[w] = by_word[k - 1]->clip;
    if (k > 0 && k < by_word.size() && by_word[k]->word_index == static_cast<int>(w) &&
        by_word[k]->clip == by_word[k - 1]->clip)
      repeats = true;
  }
  Timeline timeline = repeats ? build(&kept_previous) : first;
  if (params.beats && !params.beat_events.empty())
    if (const animation::BeatStyle* style = library.BeatStyleFor(emotion)) {
      // Only the gestures that can be active at t (sorted by start; none lasts longer than `longest_ms`), so the
      // check of a long utterance stays linear in its length.
      const std::vector<ScheduledGesture>& all = timeline.gestures_;
      double longest_ms = 0.0;
      for (const ScheduledGesture& g : all) longest_ms = std::max(longest_ms, g.end_ms - g.start_ms);
      std::vector<const ScheduledGesture*> active;
      auto gesture_targets = [&](double t_ms, std::vector<double>& q) {
        active.clear();
        auto it = std::upper_bound(all.begin(), all.end(), t_ms,
                                   [](double t, const ScheduledGesture& g) { return t < g.start_ms; });
        while (it != all.begin() && (it - 1)->start_ms >= t_ms - longest_ms) active.push_back(&*--it);
        AddGestures(active, t_ms, q);
      };
      BeatLayerParams beat_params{.lag_ms = params.beat_lag_ms,
                                  .robot = &timeline.robot_,
                                  .gesture_targets = gesture_targets,
                                  .velocity_fraction = params.velocity_fraction};
      timeline.beat_layer_ = BuildBeatLayer(*style, params.beat_events, timeline.gestures_, timeline.audio_end_ms_,
                                            timeline.joint_names_, beat_params);
    }
  return timeline;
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
  // Every gesture outside `active` weighs 0 at t_ms.
  const SpanIndex::Range active = gesture_spans_.Candidates(t_ms);
  for (size_t i = active.first; i < active.last; ++i) {
    const ScheduledGesture& g = gestures_[i];
    const double w = g.WeightAt(t_ms);
    if (w <= 0.0) continue;
    const double ramp_in = SmoothStep((t_ms - g.entry_ms) / params_.blend_ms);
    const double ramp_out = SmoothStep((g.end_ms - t_ms) / params_.blend_ms);
    gesture_envelope = std::max(gesture_envelope, std::min({ramp_in, ramp_out, w}));
  }
  // The beat layer takes the idle layer's place too: breathing under a run of beats would blur where it turns.
  gesture_envelope = std::max(gesture_envelope, beat_layer_.Envelope(t_ms, params_.blend_ms));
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
  beat_layer_.AddTo(t_ms, out.positions);  // between the idle layer and the gestures
  auto lerp = [](const animation::Rgb& a, const animation::Rgb& b, double w) {
    return animation::Rgb{a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w};
  };
  for (size_t i = active.first; i < active.last; ++i) {
    const ScheduledGesture& g = gestures_[i];
    const double w = g.WeightAt(t_ms);
    if (w <= 0.0) continue;
    const double local_s = (t_ms - g.start_ms) / 1000.0;
    const auto& tracks = g.clip_ptr->tracks();
    for (size_t k = 0; k < tracks.size(); ++k) {
      const int j = g.joint_of_track[k];
      if (j >= 0) out.positions[static_cast<size_t>(j)] += w * g.amplitude * tracks[k].ValueAt(local_s);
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
