#include "schedule/beat_layer.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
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

// The windows sorted by start, with the latest end among each prefix: "does any window overlap [a, b)?" in
// O(log n), so that the layer's cost stays linear in the events and gestures of a long utterance.
class WindowSet {
 public:
  explicit WindowSet(std::vector<Window> windows) : windows_(std::move(windows)) {
    double latest = -1e300;
    for (const Window& w : windows_) latest_end_.push_back(latest = std::max(latest, w.to_ms));
  }
  bool Overlaps(double from_ms, double to_ms) const {
    const auto starts_before = std::lower_bound(windows_.begin(), windows_.end(), to_ms,
                                                [](const Window& w, double t) { return w.from_ms < t; });
    const size_t n = static_cast<size_t>(starts_before - windows_.begin());
    return n > 0 && latest_end_[n - 1] > from_ms;
  }

 private:
  std::vector<Window> windows_;
  std::vector<double> latest_end_;
};

constexpr double kSpeedStepMs = 2.0;  // the control step of the simulation
constexpr size_t kStepsPerMark = 64;  // how often a scan notes where the next one may resume

// What FirstTooFast's last scan saw, so that the scan after a dropped beat resumes just before the curve changed
// instead of from its first key: the layer costs time linear in the length of the speech, not in its length times
// the number of beats dropped.
struct TooFastScan {
  std::vector<animation::BeatKey> keys;  // the curve it scanned
  // Its step times after 0, kStepsPerMark, 2 kStepsPerMark, ... steps that passed the check. The steps are
  // from + 2, + 2, ... (accumulated), so a resumed scan must start from a time the scan itself reached.
  std::vector<double> marks;
};

// The first time (ms, commanded) at which the beat curve, added to the gestures' targets, moves a joint faster
// than its limit allows while the curve itself moves that joint; nullopt when none (or no robot is given). Gives
// what a scan from the curve's first key gives, resuming where `scan` (the previous curve's) shows it may.
std::optional<double> FirstTooFast(const BeatLayer& layer, const BeatLayerParams& params, size_t joints,
                                   TooFastScan& scan) {
  const auto& keys = layer.curve().keys();
  if (!params.robot || keys.empty()) return std::nullopt;
  std::vector<double> q(joints), q_prev(joints), beat(joints), beat_prev(joints);
  auto targets = [&](double t, std::vector<double>& out, std::vector<double>& beat_only) {
    std::fill(out.begin(), out.end(), 0.0);
    std::fill(beat_only.begin(), beat_only.end(), 0.0);
    if (params.gesture_targets) params.gesture_targets(t, out);
    layer.AddTo(t, beat_only);
    for (size_t j = 0; j < joints; ++j) out[j] += beat_only[j];
  };
  // Keys the two curves share from the first on: with the first shared the steps fall at the same times, and
  // before the last shared key the curves are equal (BeatCurve::WeightAt reads the keys around t only), so every
  // step there passed the check as it did in the last scan.
  size_t shared = 0;
  if (!scan.keys.empty() && scan.keys.front().time_ms == keys.front().time_ms) {
    while (shared < keys.size() && shared < scan.keys.size() && keys[shared].time_ms == scan.keys[shared].time_ms &&
           keys[shared].weight == scan.keys[shared].weight)
      ++shared;
  }
  size_t mark = 0;
  if (shared > 0 && !scan.marks.empty()) {
    double equal_before = keys[shared - 1].time_ms;
    // Both curves hold the last shared key's weight until their next keys when those have it too (home between
    // two runs: a run that lost its first beat starts later), so they are equal up to the earlier of the two.
    if (shared < keys.size() && shared < scan.keys.size() && keys[shared].weight == keys[shared - 1].weight &&
        scan.keys[shared].weight == keys[shared - 1].weight)
      equal_before = std::min(keys[shared].time_ms, scan.keys[shared].time_ms);
    const auto after =
        std::partition_point(scan.marks.begin(), scan.marks.end(), [&](double t) { return t < equal_before; });
    if (after != scan.marks.begin()) mark = static_cast<size_t>(after - scan.marks.begin()) - 1;
  } else {
    scan.marks = {keys.front().time_ms};
  }
  scan.marks.resize(mark + 1);
  scan.keys = keys;
  const double from = scan.marks[mark], to = keys.back().time_ms;
  size_t steps = mark * kStepsPerMark;
  targets(from, q_prev, beat_prev);
  for (double t = from + kSpeedStepMs; t <= to + 1e-9; t += kSpeedStepMs) {
    targets(t, q, beat);
    for (const int j : layer.joints()) {
      const size_t k = static_cast<size_t>(j);
      if (beat[k] == beat_prev[k]) continue;
      const double speed = std::abs(q[k] - q_prev[k]) / (kSpeedStepMs / 1000.0);
      if (speed > params.robot->joints[k].velocity * params.velocity_fraction) return t;
    }
    if (++steps % kStepsPerMark == 0) scan.marks.push_back(t);
    std::swap(q, q_prev);
    std::swap(beat, beat_prev);
  }
  return std::nullopt;
}

}  // namespace

size_t BeatLayer::primary() const {
  size_t best = 0;
  for (size_t k = 1; k < amplitudes_.size(); ++k)
    if (std::abs(amplitudes_[k]) > std::abs(amplitudes_[best])) best = k;
  return best;
}

double BeatLayer::Envelope(double t_ms, double blend_ms) const {
  auto smooth = [](double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
  };
  double e = 0.0;
  const SpanIndex::Range candidates = run_spans_.Candidates(t_ms);  // every other run has ended or not begun
  for (size_t i = candidates.first; i < candidates.last; ++i) {
    const animation::BeatCurve::Run& run = curve_.runs()[i];
    if (t_ms < run.to_ms)
      e = std::max(e, std::min(smooth((t_ms - run.from_ms) / blend_ms), smooth((run.to_ms - t_ms) / blend_ms)));
  }
  return e;
}

void BeatLayer::AddTo(double t_ms, std::vector<double>& q) const {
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
  const WindowSet windows(GestureWindows(gestures));

  // Eligible events, strongest first (ties: the earlier one).
  std::vector<const BeatEvent*> order;
  for (const BeatEvent& e : events) {
    if (!(e.strength >= style.min_strength)) continue;
    const double from = e.time_ms - params.lag_ms - style.settle_ms, to = e.time_ms + style.settle_ms;
    if (from < 0.0 || to > audio_end_ms) continue;
    if (windows.Overlaps(from, to)) {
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
  TooFastScan scan;
  for (;;) {
    instants.clear();
    for (size_t i = 0; i < picked.size(); ++i) {
      const double t = picked[i]->time_ms - params.lag_ms;
      const bool new_run = i == 0 || picked[i]->time_ms - picked[i - 1]->time_ms > style.max_gap_ms ||
                           windows.Overlaps(picked[i - 1]->time_ms, picked[i]->time_ms);
      instants.push_back({.time_ms = t, .strength = picked[i]->strength, .new_run = new_run});
    }
    layer.curve_ = animation::BuildBeatCurve(style, instants);
    const std::optional<double> too_fast_ms = FirstTooFast(layer, params, joint_names.size(), scan);
    if (!too_fast_ms) break;
    // Drop the beat nearest to where the limit is exceeded, and build again.
    const auto nearest = std::min_element(picked.begin(), picked.end(), [&](const BeatEvent* a, const BeatEvent* b) {
      return std::abs(a->time_ms - params.lag_ms - *too_fast_ms) < std::abs(b->time_ms - params.lag_ms - *too_fast_ms);
    });
    picked.erase(nearest);
    ++layer.too_fast_;
  }
  for (size_t i = 0; i < picked.size(); ++i) {
    const BeatEvent& e = *picked[i];
    const animation::BeatKey& k = layer.curve_.keys()[layer.curve_.beat_keys()[i]];
    layer.beats_.push_back({e.time_ms, k.time_ms, e.strength, k.weight, e.source, e.word_index});
  }
  for (const animation::BeatCurve::Run& run : layer.curve_.runs()) layer.run_spans_.Add(run.from_ms, run.to_ms);
  return layer;
}

}  // namespace gesture::schedule
