#include "beats/beat_events.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"

namespace gesture::beats {

namespace {

void CheckParams(const BeatDetectParams& p) {
  const std::pair<const char*, double> values[] = {{"onset_weight", p.onset_weight},
                                                   {"stress_match_ms", p.stress_match_ms},
                                                   {"primary_bonus", p.primary_bonus},
                                                   {"word_match_ms", p.word_match_ms},
                                                   {"word_bonus", p.word_bonus},
                                                   {"stress_strength", p.stress_strength},
                                                   {"word_base", p.word_base},
                                                   {"word_per_letter", p.word_per_letter},
                                                   {"word_max", p.word_max}};
  for (const auto& [name, value] : values)
    if (!(value >= 0.0 && std::isfinite(value)))
      throw Error("beats.params", "must be a finite number >= 0", {.field = name});
}

// Index of the element of `items` (sorted by time_of) nearest to t, -1 when none is within `window`.
template <typename T, typename TimeOf>
int Nearest(const std::vector<T>& items, double t, double window, TimeOf time_of) {
  const auto it = std::lower_bound(items.begin(), items.end(), t, [&](const T& x, double v) { return time_of(x) < v; });
  int best = -1;
  double best_d = window;
  for (auto c : {it - (it != items.begin() ? 1 : 0), it}) {
    if (c == items.end()) continue;
    const double d = std::abs(time_of(*c) - t);
    if (d <= best_d) best = static_cast<int>(c - items.begin()), best_d = d;
  }
  return best;
}

// Letters and digits of a UTF-8 word (each non-ASCII character counts as one).
int LetterCount(const std::string& word) {
  int n = 0;
  for (unsigned char c : word) n += (c < 0x80 && std::isalnum(c)) || c >= 0xC0 ? 1 : 0;
  return n;
}

}  // namespace

int WordAt(const std::vector<WordTiming>& words, double time_ms) {
  const auto it = std::upper_bound(words.begin(), words.end(), time_ms,
                                   [](double t, const WordTiming& w) { return t < w.start_ms; });
  if (it == words.begin()) return -1;
  const auto& w = *(it - 1);
  return time_ms < w.end_ms ? static_cast<int>(it - 1 - words.begin()) : -1;
}

std::vector<BeatEvent> DetectBeatEvents(const BeatSpeech& speech, const BeatDetectParams& p) {
  CheckParams(p);
  std::vector<BeatEvent> events;
  // A silent track (imported timings without a recording get one) has no onsets: skip its spectrogram.
  const bool has_audio = speech.sample_rate > 0 &&
                         std::any_of(speech.mono.begin(), speech.mono.end(), [](float x) { return x != 0.0f; });
  if (has_audio) {
    const sync::OnsetEnvelope env = sync::OnsetStrength(speech.mono, speech.sample_rate, p.onsets);
    const std::vector<int> frames = sync::PickOnsetFrames(env, p.onsets);
    double top = 0.0;
    for (int f : frames) top = std::max(top, env.values[static_cast<size_t>(f)]);
    for (int f : frames) {
      BeatEvent e;
      e.time_ms = env.FrameTime(f) * 1000.0;
      e.source = "onset";
      e.strength = top > 0.0 ? p.onset_weight * env.values[static_cast<size_t>(f)] / top : 0.0;
      const int s = Nearest(speech.stresses, e.time_ms, p.stress_match_ms, [](const Stress& x) { return x.time_ms; });
      if (s >= 0) {
        e.strength += speech.stresses[static_cast<size_t>(s)].level >= 2 ? p.primary_bonus : 0.5 * p.primary_bonus;
        e.source = "stress";
      }
      if (Nearest(speech.words, e.time_ms, p.word_match_ms, [](const WordTiming& w) { return w.start_ms; }) >= 0)
        e.strength += p.word_bonus;
      e.strength = std::clamp(e.strength, 0.0, 1.0);
      e.word_index = WordAt(speech.words, e.time_ms);
      events.push_back(std::move(e));
    }
    if (!events.empty()) return events;  // a silent track (imported timings without a recording) has no onsets
  }
  if (!speech.stresses.empty()) {
    for (const Stress& s : speech.stresses) {
      const double strength = s.level >= 2 ? p.stress_strength : 0.6 * p.stress_strength;
      events.push_back({s.time_ms, std::clamp(strength, 0.0, 1.0), "stress", s.word_index});
    }
  } else {
    for (size_t i = 0; i < speech.words.size(); ++i) {
      const WordTiming& w = speech.words[i];
      const double letters = LetterCount(w.text);
      const double strength = std::min(p.word_max, p.word_base + p.word_per_letter * std::max(0.0, letters - 2));
      events.push_back({w.start_ms, std::clamp(strength, 0.0, 1.0), "word", static_cast<int>(i)});
    }
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const BeatEvent& a, const BeatEvent& b) { return a.time_ms < b.time_ms; });
  return events;
}

}  // namespace gesture::beats
