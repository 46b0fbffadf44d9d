#include "schedule/beat_layer.h"

#include <algorithm>
#include <iterator>
#include <set>

#include "report/bands.h"
#include "schedule/timeline.h"

namespace gesture::schedule {

namespace {

struct Window {
  double from_ms = 0.0;
  double to_ms = 0.0;
};

// Where an iconic gesture owns the robot: its stroke phase (ready to relax, as commanded, and as the robot makes
// it stroke_lag_ms later) and the timing check's stroke search window around its planned stroke. Beats may ride
// on its preparation and retraction.
std::vector<Window> GestureWindows(const std::vector<ScheduledGesture>& gestures) {
  std::vector<Window> out;
  for (const ScheduledGesture& g : gestures) {
    const auto& sync = g.clip_ptr->sync();
    const double ready = std::max(g.entry_ms, g.SyncMs(sync.ready));
    const double relax = std::min(g.end_ms, g.SyncMs(sync.relax)) + g.stroke_lag_ms;
    out.push_back({std::min(ready, g.planned_stroke_ms - report::kStrokeSearchBeforeMs),
                   std::max(relax, g.planned_stroke_ms + report::kStrokeSearchAfterMs)});
  }
  std::sort(out.begin(), out.end(), [](const Window& a, const Window& b) { return a.from_ms < b.from_ms; });
  return out;
}

bool Overlaps(const std::vector<Window>& windows, double from_ms, double to_ms) {
  return std::any_of(windows.begin(), windows.end(),
                     [&](const Window& w) { return from_ms < w.to_ms && to_ms > w.from_ms; });
}

bool WindowBetween(const std::vector<Window>& windows, double a_ms, double b_ms) {
  return std::any_of(windows.begin(), windows.end(),
                     [&](const Window& w) { return w.from_ms < b_ms && w.to_ms > a_ms; });
}

}  // namespace

void BeatLayer::AddTo(double t_ms, std::vector<double>& q) const {
  if (beats_.empty()) return;
  const double w = curve_.WeightAt(t_ms);
  if (w == 0.0) return;
  for (size_t k = 0; k < joints_.size(); ++k) q[static_cast<size_t>(joints_[k])] += w * amplitudes_[k];
}

BeatLayer BuildBeatLayer(const animation::BeatStyle& style, const std::vector<BeatEvent>& events,
                         const std::vector<ScheduledGesture>& gestures, double audio_end_ms,
                         const std::vector<std::string>& joint_names, const BeatLayerParams& params) {
  BeatLayer layer;
  layer.lag_ms_ = params.lag_ms;
  for (const animation::BeatJoint& b : style.joints) {
    const auto it = std::find(joint_names.begin(), joint_names.end(), b.joint);
    if (it == joint_names.end()) continue;
    layer.joints_.push_back(static_cast<int>(it - joint_names.begin()));
    layer.amplitudes_.push_back(b.amplitude);
    layer.joint_names_.push_back(b.joint);
  }
  if (layer.joints_.empty()) return layer;
  const std::vector<Window> windows = GestureWindows(gestures);

  // Eligible events, strongest first (ties: the earlier one).
  std::vector<const BeatEvent*> order;
  for (const BeatEvent& e : events) {
    if (!(e.strength >= style.min_strength)) continue;
    const double from = e.time_ms - params.lag_ms - style.settle_ms, to = e.time_ms + style.settle_ms;
    if (from < 0.0 || to > audio_end_ms) continue;
    if (Overlaps(windows, from, to)) {
      ++layer.suppressed_;
      continue;
    }
    order.push_back(&e);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const BeatEvent* a, const BeatEvent* b) { return a->strength > b->strength; });
  std::set<double> chosen;
  std::vector<const BeatEvent*> picked;
  for (const BeatEvent* e : order) {
    const auto next = chosen.lower_bound(e->time_ms);
    if (next != chosen.end() && *next - e->time_ms < style.min_spacing_ms) continue;
    if (next != chosen.begin() && e->time_ms - *std::prev(next) < style.min_spacing_ms) continue;
    chosen.insert(e->time_ms);
    picked.push_back(e);
  }
  std::stable_sort(picked.begin(), picked.end(),
                   [](const BeatEvent* a, const BeatEvent* b) { return a->time_ms < b->time_ms; });

  std::vector<animation::BeatInstant> instants;
  for (size_t i = 0; i < picked.size(); ++i) {
    const double t = picked[i]->time_ms - params.lag_ms;
    const bool new_run = i == 0 || picked[i]->time_ms - picked[i - 1]->time_ms > style.max_gap_ms ||
                         WindowBetween(windows, picked[i - 1]->time_ms, picked[i]->time_ms);
    instants.push_back({.time_ms = t, .strength = picked[i]->strength, .new_run = new_run});
  }
  layer.curve_ = animation::BuildBeatCurve(style, instants);
  // The keys in the same order as the beats, skipping the home keys of run starts and ends.
  size_t beat = 0;
  for (const animation::BeatKey& k : layer.curve_.keys()) {
    if (beat < picked.size() && k.time_ms == instants[beat].time_ms) {
      const BeatEvent& e = *picked[beat];
      layer.beats_.push_back({e.time_ms, k.time_ms, e.strength, k.weight, e.source, e.word_index});
      ++beat;
    }
  }
  return layer;
}

}  // namespace gesture::schedule
