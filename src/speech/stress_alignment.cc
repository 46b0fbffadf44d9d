#include "speech/stress_alignment.h"

#include <algorithm>

namespace gesture::speech {
namespace {

constexpr std::string_view kPrimaryMark = "\xCB\x88";    // U+02C8 ˈ
constexpr std::string_view kSecondaryMark = "\xCB\x8C";  // U+02CC ˌ

struct Stress {
  size_t offset = 0;  // byte offset in the spelled word
  int level = 0;
};

// A word of the phoneme string: its phonemes run together without marks or separators, and where the marks were.
struct PhonemeWord {
  std::string spelled;
  std::vector<Stress> stresses;
};

// The phoneme events of one word event, run together the same way.
struct EventGroup {
  std::string spelled;
  std::vector<std::pair<size_t, size_t>> starts;  // (byte offset in spelled, index into the phoneme events)
  bool consistent = true;                         // every named phoneme reports its word event's text position
};

std::vector<PhonemeWord> ParsePhonemeString(std::string_view s) {
  std::vector<PhonemeWord> words;
  size_t line_begin = 0;
  while (line_begin < s.size()) {
    size_t line_end = s.find('\n', line_begin);
    if (line_end == std::string_view::npos) line_end = s.size();
    const std::string_view line = s.substr(line_begin, line_end - line_begin);
    line_begin = line_end + 1;
    if (line.empty()) continue;  // a clause without phonemes starts no word
    words.emplace_back();
    for (size_t i = 0; i < line.size();) {
      if (line[i] == ' ') {
        words.emplace_back();
        ++i;
      } else if (line[i] == kPhonemeSeparator) {
        ++i;
      } else if (line.substr(i, kPrimaryMark.size()) == kPrimaryMark) {
        words.back().stresses.push_back({.offset = words.back().spelled.size(), .level = 2});
        i += kPrimaryMark.size();
      } else if (line.substr(i, kSecondaryMark.size()) == kSecondaryMark) {
        words.back().stresses.push_back({.offset = words.back().spelled.size(), .level = 1});
        i += kSecondaryMark.size();
      } else {
        words.back().spelled += line[i++];
      }
    }
  }
  return words;
}

std::vector<EventGroup> GroupPhonemeEvents(const std::vector<SynthWordEvent>& word_events,
                                           const std::vector<SynthPhonemeEvent>& phonemes) {
  std::vector<EventGroup> groups(word_events.size());
  for (size_t k = 0; k < phonemes.size(); ++k) {
    const SynthPhonemeEvent& p = phonemes[k];
    if (p.word_event < 0 || static_cast<size_t>(p.word_event) >= groups.size()) continue;
    EventGroup& g = groups[static_cast<size_t>(p.word_event)];
    if (p.name.empty()) continue;  // a pause (those at a clause's end report the next clause's position)
    if (p.text_position != word_events[static_cast<size_t>(p.word_event)].text_position) g.consistent = false;
    g.starts.emplace_back(g.spelled.size(), k);
    g.spelled += p.name;
  }
  return groups;
}

}  // namespace

StressAlignment AlignStress(std::string_view text, const std::vector<SynthWordEvent>& word_events,
                            const std::vector<WordTiming>& words, std::string_view phoneme_string,
                            const std::vector<SynthPhonemeEvent>& phonemes, int sample_rate) {
  const std::vector<PhonemeWord> phoneme_words = ParsePhonemeString(phoneme_string);
  const std::vector<EventGroup> groups = GroupPhonemeEvents(word_events, phonemes);
  const std::vector<int> word_of_event = AssignWordEvents(text, word_events);
  const std::vector<int> word_at_position = WordsAtEventPositions(text, word_events);
  std::vector<bool> has_event(words.size(), false);
  for (int word : word_of_event) {
    if (word >= 0 && static_cast<size_t>(word) < words.size()) has_event[static_cast<size_t>(word)] = true;
  }
  StressAlignment out;
  int last_word = 0;
  const auto unaligned = [&](size_t w) {
    if (!phoneme_words[w].stresses.empty()) ++out.unaligned_words;
  };
  // Rules 4 and 5: the text word of a syllable at `ms` spoken in the phonemes of word event g, or -1.
  const auto word_for = [&](size_t g, double ms) {
    int word = word_of_event[g] >= 0 ? word_of_event[g] : std::max(last_word, word_at_position[g]);
    if (word < 0 || static_cast<size_t>(word) >= words.size()) return -1;
    while (static_cast<size_t>(word) + 1 < words.size() && !has_event[static_cast<size_t>(word) + 1] &&
           words[static_cast<size_t>(word) + 1].start_ms <= ms) {
      ++word;
    }
    return word;
  };
  // Rule 2: places the syllables of a matching pair; false when a mark has no event start or no word.
  const auto place = [&](size_t w, size_t g) {
    if (!groups[g].consistent) return false;
    std::vector<StressedSyllable> found;
    for (const Stress& s : phoneme_words[w].stresses) {
      const auto it = std::find_if(groups[g].starts.begin(), groups[g].starts.end(),
                                   [&](const auto& start) { return start.first == s.offset; });
      if (it == groups[g].starts.end()) return false;
      const double ms = 1000.0 * static_cast<double>(phonemes[it->second].sample) / sample_rate;
      const int word = word_for(g, ms);
      if (word < 0) return false;
      found.push_back({.word_index = word, .time_ms = ms, .level = s.level});
    }
    for (const StressedSyllable& s : found) last_word = std::max(last_word, s.word_index);
    out.syllables.insert(out.syllables.end(), found.begin(), found.end());
    return true;
  };

  // Words and groups without phonemes (espeak-ng's zero-length word events at clause ends, which start no word of
  // the phoneme string) are left out of the walk; they hold no syllable.
  std::vector<size_t> ws;
  std::vector<size_t> gs;
  for (size_t w = 0; w < phoneme_words.size(); ++w) {
    if (!phoneme_words[w].spelled.empty()) {
      ws.push_back(w);
    } else {
      unaligned(w);
    }
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    if (!groups[g].spelled.empty()) gs.push_back(g);
  }
  const auto matches = [&](size_t i, size_t j) { return phoneme_words[ws[i]].spelled == groups[gs[j]].spelled; };
  size_t i = 0;
  size_t j = 0;
  while (i < ws.size() && j < gs.size()) {
    if (matches(i, j)) {
      if (!place(ws[i], gs[j])) unaligned(ws[i]);
      ++i;
      ++j;
      continue;
    }
    // Rule 3: the nearest (skip words, skip groups) that matches and is followed by a match or the end; when
    // there is none, this pair is passed over.
    const size_t window = static_cast<size_t>(kResyncWindow);
    size_t skip_words = 1;
    size_t skip_groups = 1;
    bool found = false;
    for (size_t distance = 1; distance <= 2 * window && !found; ++distance) {
      for (size_t a = distance > window ? distance - window : 0; a <= std::min(distance, window) && !found; ++a) {
        const size_t i2 = i + a;
        const size_t j2 = j + distance - a;
        if (i2 >= ws.size() || j2 >= gs.size() || !matches(i2, j2)) continue;
        if (i2 + 1 < ws.size() && j2 + 1 < gs.size() && !matches(i2 + 1, j2 + 1)) continue;
        skip_words = a;
        skip_groups = distance - a;
        found = true;
      }
    }
    for (size_t k = 0; k < skip_words; ++k) unaligned(ws[i + k]);
    i += skip_words;
    j += skip_groups;
  }
  for (; i < ws.size(); ++i) unaligned(ws[i]);
  std::stable_sort(out.syllables.begin(), out.syllables.end(),
                   [](const StressedSyllable& a, const StressedSyllable& b) { return a.time_ms < b.time_ms; });
  return out;
}

}  // namespace gesture::speech
