#include "speech/word_alignment.h"

#include <algorithm>
#include <cstdlib>

#include "text/words.h"

namespace gesture::speech {
namespace {

bool IsContinuation(unsigned char c) { return (c & 0xC0) == 0x80; }

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

// Which word an event at byte offset `at` belongs to (rule 1 of the header).
int WordForOffset(const std::vector<text::TextWord>& words, std::string_view text, size_t at) {
  const auto it = std::upper_bound(words.begin(), words.end(), at, [](size_t offset, const text::TextWord& w) {
    return offset < static_cast<size_t>(w.char_end);
  });
  const int next = static_cast<int>(it - words.begin());
  if (next < static_cast<int>(words.size()) && static_cast<size_t>(words[static_cast<size_t>(next)].char_begin) <= at)
    return next;
  const int prev = next - 1;
  if (prev < 0) return next;
  if (next >= static_cast<int>(words.size())) return prev;
  const size_t gap_begin = static_cast<size_t>(words[static_cast<size_t>(prev)].char_end);
  for (size_t i = gap_begin; i <= at && i < text.size(); ++i) {
    if (IsSpace(text[i])) return next;
  }
  return prev;
}

struct VoicedFrames {
  std::vector<bool> voiced;
  size_t frame_samples = 1;
};

VoicedFrames FindVoicedFrames(const std::vector<int16_t>& samples, int sample_rate, const VoicingParams& params) {
  VoicedFrames out;
  out.frame_samples = std::max<size_t>(1, static_cast<size_t>(params.frame_ms * sample_rate / 1000.0));
  int peak = 0;
  for (int16_t s : samples) peak = std::max(peak, std::abs(static_cast<int>(s)));
  const double threshold = std::max(static_cast<double>(params.min_threshold), params.relative_threshold * peak);
  const size_t frames = (samples.size() + out.frame_samples - 1) / out.frame_samples;
  out.voiced.assign(frames, false);
  for (size_t f = 0; f < frames; ++f) {
    const size_t end = std::min(samples.size(), (f + 1) * out.frame_samples);
    for (size_t i = f * out.frame_samples; i < end; ++i) {
      if (std::abs(static_cast<int>(samples[i])) >= threshold) {
        out.voiced[f] = true;
        break;
      }
    }
  }
  return out;
}

// End (ms) of the last voiced frame before a pause, searching [from_ms, to_ms) backwards from to_ms: up to
// onset_slack_ms of voicing right before to_ms belongs to the next word (its audio starts a little before its
// event), then a silent run of at least min_pause_ms must follow the word. -1 when there is no such pause.
double EndBeforePause(const VoicedFrames& v, int sample_rate, double from_ms, double to_ms, const VoicingParams& p) {
  const double frame_ms = 1000.0 * static_cast<double>(v.frame_samples) / sample_rate;
  if (v.voiced.empty() || to_ms <= from_ms) return -1.0;
  const long first = static_cast<long>(from_ms / frame_ms);
  long f = std::min(static_cast<long>((to_ms - 1e-9) / frame_ms), static_cast<long>(v.voiced.size()) - 1);
  const long slack = static_cast<long>(p.onset_slack_ms / frame_ms);
  for (long k = 0; k < slack && f >= first && v.voiced[static_cast<size_t>(f)]; ++k) --f;
  if (f < first || v.voiced[static_cast<size_t>(f)]) return -1.0;
  const long silent_last = f;
  while (f >= first && !v.voiced[static_cast<size_t>(f)]) --f;
  if (f < first) return -1.0;  // nothing voiced after the onset: no evidence of where the word ends
  if (static_cast<double>(silent_last - f) * frame_ms < p.min_pause_ms) return -1.0;
  return std::min(static_cast<double>(f + 1) * frame_ms, to_ms);
}

// End (ms) of the last voiced frame in the audio, or -1.
double LastVoicedEnd(const VoicedFrames& v, int sample_rate) {
  const double frame_ms = 1000.0 * static_cast<double>(v.frame_samples) / sample_rate;
  for (size_t f = v.voiced.size(); f-- > 0;) {
    if (v.voiced[f]) return static_cast<double>(f + 1) * frame_ms;
  }
  return -1.0;
}

double FirstVoicedStart(const VoicedFrames& v, int sample_rate) {
  for (size_t f = 0; f < v.voiced.size(); ++f) {
    if (v.voiced[f]) return 1000.0 * static_cast<double>(f * v.frame_samples) / sample_rate;
  }
  return 0.0;
}

int CodePointCount(std::string_view s) {
  int n = 0;
  for (char c : s) n += IsContinuation(static_cast<unsigned char>(c)) ? 0 : 1;
  return std::max(n, 1);
}

}  // namespace

std::vector<size_t> CodePointByteOffsets(std::string_view utf8) {
  std::vector<size_t> offsets;
  offsets.reserve(utf8.size() + 1);
  for (size_t i = 0; i < utf8.size(); ++i) {
    if (!IsContinuation(static_cast<unsigned char>(utf8[i]))) offsets.push_back(i);
  }
  offsets.push_back(utf8.size());
  return offsets;
}

std::vector<int> WordsAtEventPositions(std::string_view text, const std::vector<SynthWordEvent>& events) {
  const std::vector<text::TextWord> words = text::SplitWords(text);
  std::vector<int> word_at(events.size(), -1);
  if (words.empty()) return word_at;
  const std::vector<size_t> offsets = CodePointByteOffsets(text);
  for (size_t k = 0; k < events.size(); ++k) {
    const size_t cp =
        static_cast<size_t>(std::clamp(events[k].text_position - 1, 0, static_cast<int>(offsets.size()) - 1));
    word_at[k] = WordForOffset(words, text, offsets[cp]);
  }
  return word_at;
}

std::vector<int> AssignWordEvents(std::string_view text, const std::vector<SynthWordEvent>& events) {
  const size_t n = text::SplitWords(text).size();
  std::vector<int> word_of_event(events.size(), -1);
  if (n == 0) return word_of_event;

  // Rule 1: events -> words (event indices in arrival order).
  const std::vector<int> word_at = WordsAtEventPositions(text, events);
  std::vector<std::vector<size_t>> groups(n);
  int last_word = 0;
  for (size_t k = 0; k < events.size(); ++k) {
    if (events[k].length <= 0) continue;
    const int word = std::max(last_word, word_at[k]);
    last_word = word;
    groups[static_cast<size_t>(word)].push_back(k);
  }

  // Rule 2: hand surplus events to the eventless words that follow.
  for (size_t i = 0; i < n; ++i) {
    size_t j = i + 1;
    while (j < n && groups[j].empty()) ++j;
    const size_t empties = j - i - 1;
    if (empties == 0 || groups[i].size() < 2) continue;
    const size_t give = std::min(empties, groups[i].size() - 1);
    const size_t keep = groups[i].size() - give;
    for (size_t k = 0; k < give; ++k) groups[i + 1 + k].push_back(groups[i][keep + k]);
    groups[i].resize(keep);
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t k : groups[i]) word_of_event[k] = static_cast<int>(i);
  }
  return word_of_event;
}

std::vector<WordTiming> AlignWordEvents(std::string_view text, const std::vector<SynthWordEvent>& events,
                                        const std::vector<int16_t>& samples, int sample_rate,
                                        const VoicingParams& voicing) {
  const std::vector<text::TextWord> words = text::SplitWords(text);
  const size_t n = words.size();
  std::vector<WordTiming> out(n);
  for (size_t i = 0; i < n; ++i) {
    out[i].text = words[i].text;
    out[i].char_begin = words[i].char_begin;
    out[i].char_end = words[i].char_end;
  }
  if (n == 0) return out;
  const double sr = static_cast<double>(sample_rate);
  const double total_ms = 1000.0 * static_cast<double>(samples.size()) / sr;

  // Rules 1 and 2: each word's first event (events arrive in speaking order, so the lowest index is the first).
  const std::vector<int> word_of_event = AssignWordEvents(text, events);
  std::vector<std::vector<double>> groups(n);
  for (size_t k = 0; k < events.size(); ++k) {
    if (word_of_event[k] < 0) continue;
    groups[static_cast<size_t>(word_of_event[k])].push_back(1000.0 * static_cast<double>(events[k].sample) / sr);
  }

  // Rule 3: interpolate the words that still have no event.
  const VoicedFrames voiced = FindVoicedFrames(samples, sample_rate, voicing);
  std::vector<double> start(n, 0.0);
  std::vector<bool> known(n, false);
  for (size_t i = 0; i < n; ++i) {
    if (!groups[i].empty()) {
      start[i] = groups[i].front();
      known[i] = true;
    }
  }
  for (size_t i = 0; i < n;) {
    if (known[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < n && !known[j]) ++j;  // [i, j) have no event
    const bool has_prev = i > 0;
    const size_t first = has_prev ? i - 1 : i;  // the previous word shares the span
    double lo = has_prev ? start[i - 1] : FirstVoicedStart(voiced, sample_rate);
    double hi = j < n ? start[j] : std::min(total_ms, LastVoicedEnd(voiced, sample_rate));
    if (hi <= lo) hi = std::max(total_ms, lo + static_cast<double>(j - first));
    double weight_total = 0.0;
    for (size_t k = first; k < j; ++k) weight_total += CodePointCount(words[k].text);
    double t = lo;
    for (size_t k = first; k < j; ++k) {
      if (k >= i) {
        start[k] = t;
        known[k] = true;
      }
      t += (hi - lo) * CodePointCount(words[k].text) / weight_total;
    }
    i = j;
  }

  // Rule 4: strictly increasing starts.
  for (size_t i = 1; i < n; ++i) start[i] = std::max(start[i], start[i - 1] + 1.0);

  // Rule 5: ends at the last voiced frame before the next word.
  for (size_t i = 0; i < n; ++i) {
    const double next = i + 1 < n ? start[i + 1] : std::max(total_ms, start[i] + 1.0);
    const double pause_start = EndBeforePause(voiced, sample_rate, start[i], next, voicing);
    out[i].start_ms = start[i];
    out[i].end_ms = pause_start > start[i] ? pause_start : next;
  }
  return out;
}

}  // namespace gesture::speech
