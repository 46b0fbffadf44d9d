#include "train/beat2.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "speech/textgrid.h"
#include "text/sentences.h"
#include "text/words.h"

namespace gesture::train {
namespace {

std::vector<std::string> SplitOn(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string current;
  for (char c : s) {
    if (c == sep) {
      parts.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  parts.push_back(current);
  return parts;
}

// Lines ended by LF, CRLF or a lone CR (classic Mac OS line endings, which some BEAT2 sem files have): each
// is its own line, so a CR-only file is not read as one line.
std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      lines.push_back(std::move(line));
      line.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      line += c;
    }
  }
  if (!line.empty()) lines.push_back(std::move(line));
  return lines;
}

bool ParseInt(const std::string& s, int& out) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool ParseDouble(std::string s, double& out) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

}  // namespace

Beat2FileId ParseBeat2FileId(const std::string& id) {
  const auto parts = SplitOn(id, '_');
  if (parts.size() != 5)
    throw Error("beat2.file_id",
                "file id '" + id + "' has " + std::to_string(parts.size()) +
                    " '_'-separated fields; expected speaker_name_type_start_end (e.g. 2_scott_0_1_1)",
                {.file = id, .field = "id"});
  Beat2FileId out;
  out.name = parts[1];
  if (!ParseInt(parts[0], out.speaker))
    throw Error("beat2.file_id", "speaker '" + parts[0] + "' is not an integer", {.file = id, .field = "speaker"});
  if (!ParseInt(parts[2], out.type) || (out.type != 0 && out.type != 1))
    throw Error("beat2.file_id", "type '" + parts[2] + "' is not 0 (speech) or 1 (conversation)",
                {.file = id, .field = "type"});
  if (!ParseInt(parts[3], out.start))
    throw Error("beat2.file_id", "start '" + parts[3] + "' is not an integer", {.file = id, .field = "start"});
  if (!ParseInt(parts[4], out.end))
    throw Error("beat2.file_id", "end '" + parts[4] + "' is not an integer", {.file = id, .field = "end"});
  return out;
}

Emotion EmotionOfRecording(const Beat2FileId& id) {
  if (id.type == 1) return Emotion::kNeutral;
  const int s = id.start;
  if (s >= 1 && s <= 64) return Emotion::kNeutral;
  if (s <= 72 && s >= 65) return Emotion::kJoy;
  if (s <= 80 && s >= 73) return Emotion::kAnger;
  if (s <= 86 && s >= 81) return Emotion::kSadness;
  if (s <= 94 && s >= 87) return Emotion::kContempt;
  if (s <= 102 && s >= 95) return Emotion::kSurprise;
  if (s <= 110 && s >= 103) return Emotion::kFear;
  if (s <= 118 && s >= 111) return Emotion::kDisgust;
  throw Error("beat2.emotion_index", "speech start index " + std::to_string(s) + " is outside 1..118",
              {.field = "start"});
}

std::string DataIssue::Format() const {
  // appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on chained operator+ here
  std::string out = file;
  if (line > 0) {
    out += ':';
    out.append(std::to_string(line));
  }
  out.append(": ").append(kind).append(": ").append(message);
  return out;
}

std::vector<SemSegment> ParseSem(const std::string& text, const std::string& file, std::vector<DataIssue>& issues) {
  std::vector<SemSegment> out;
  int number = 0;
  auto bad = [&](const std::string& why) { issues.push_back({"sem_line", file, number, why}); };
  for (std::string line : SplitLines(text)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const auto fields = SplitOn(line, '\t');
    if (fields.size() < 5) {
      bad("expected 5 or 6 tab-separated fields (type start end duration score [keywords]), found " +
          std::to_string(fields.size()));
      continue;
    }
    SemSegment s;
    s.type = fields[0];
    s.line = number;
    const char* names[] = {"start", "end", "duration", "score"};
    double* values[] = {&s.start_s, &s.end_s, &s.duration_s, &s.score};
    bool ok = true;
    for (int f = 0; f < 4 && ok; ++f) {
      if (!ParseDouble(fields[static_cast<size_t>(f + 1)], *values[f])) {
        bad(std::string(names[f]) + " '" + fields[static_cast<size_t>(f + 1)] + "' is not a number");
        ok = false;
      }
    }
    if (!ok) continue;
    if (s.type.empty()) {
      bad("empty segment type");
      continue;
    }
    if (s.end_s < s.start_s) {
      bad("end " + fields[2] + " is before start " + fields[1]);
      continue;
    }
    if (s.start_s < 0.0 || s.end_s > speech::kMaxTimingSeconds) {
      bad("times " + fields[1] + ".." + fields[2] + " are outside [0, 86400] s");
      continue;
    }
    if (s.score < 0.0 || s.score > 1.0) {
      bad("score " + fields[4] + " is outside 0..1");
      continue;
    }
    for (size_t f = 5; f < fields.size(); ++f) s.keywords += (f > 5 ? "\t" : "") + fields[f];
    out.push_back(std::move(s));
  }
  return out;
}

PositiveClasses ParsePositiveClasses(const std::string& name) {
  if (name == "iconic+metaphoric") return PositiveClasses::kIconicAndMetaphoric;
  if (name == "iconic") return PositiveClasses::kIconic;
  throw Error("beat2.positive_classes", "unknown positive classes '" + name + "': expected iconic+metaphoric or iconic",
              {.field = "positive_classes"});
}

const char* PositiveClassesName(PositiveClasses classes) {
  return classes == PositiveClasses::kIconic ? "iconic" : "iconic+metaphoric";
}

void LabelWords(std::vector<LabelledWord>& words, const std::vector<SemSegment>& segments, PositiveClasses classes) {
  constexpr double kTieTolerance_s = 1e-6;
  // segments sorted by (start, line) so that "earlier" is well defined for ties
  std::vector<int> order(segments.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return segments[static_cast<size_t>(a)].start_s < segments[static_cast<size_t>(b)].start_s;
  });
  for (auto& w : words) {
    double best = 0.0;
    int best_index = -1;
    for (int i : order) {
      const auto& s = segments[static_cast<size_t>(i)];
      if (s.start_s >= w.end_s) break;
      const double overlap = std::min(w.end_s, s.end_s) - std::max(w.start_s, s.start_s);
      if (overlap > best + kTieTolerance_s) {  // a tie (within 1 us, float noise) keeps the earlier segment
        best = overlap;
        best_index = i;
      }
    }
    w.segment = best_index;
    w.intensity = best_index < 0 ? 0.0 : segments[static_cast<size_t>(best_index)].score;
    if (classes == PositiveClasses::kIconic && best_index >= 0 &&
        segments[static_cast<size_t>(best_index)].type.find("iconic") == std::string::npos)
      w.intensity = 0.0;
  }
}

std::vector<Sentence> SegmentSentences(const std::vector<LabelledWord>& words, const std::string& recording,
                                       Emotion emotion, int speaker, const SentenceParams& params) {
  // The inference splitter (text::SplitSentences) with the words' timings: training sentences are cut exactly as
  // the predictor cuts a timed utterance (pauses, punctuation, the 40-word cap in near-equal chunks).
  std::string text;
  std::vector<WordTiming> timings;
  for (const auto& w : words) {
    if (!text.empty()) text += ' ';
    timings.push_back({.text = w.word,
                       .char_begin = static_cast<int>(text.size()),
                       .char_end = static_cast<int>(text.size() + w.word.size()),
                       .start_ms = w.start_s * 1000.0,
                       .end_ms = w.end_s * 1000.0});
    text += w.word;
  }
  const auto text_words = text::SplitWords(text);
  if (text_words.size() != words.size())
    throw Error("beat2.words",
                recording + ": " + std::to_string(words.size()) + " labelled words split into " +
                    std::to_string(text_words.size()) + " text words (each must be one SplitWords word)",
                {.file = recording});
  std::vector<Sentence> out;
  const text::SentenceParams split{.max_words = std::max(1, params.max_words), .pause_ms = params.pause_s * 1000.0};
  for (const auto& chunk : text::SplitSentences(text, text_words, split, timings)) {
    const size_t cb = static_cast<size_t>(chunk.first_word), ce = cb + static_cast<size_t>(chunk.word_count);
    Sentence s;
    s.recording = recording;
    s.speaker = speaker;
    s.emotion = emotion;
    s.start_s = words[cb].start_s;
    s.end_s = words[ce - 1].end_s;
    for (size_t i = cb; i < ce; ++i) {
      if (i > cb) s.text += ' ';
      s.text += words[i].word;
      s.words.push_back(words[i].word);
      s.intensity.push_back(static_cast<float>(words[i].intensity));
    }
    out.push_back(std::move(s));
  }
  return out;
}

uint64_t Fnv1a64(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

bool IsTrainRecording(const Beat2FileId& id, const std::string& recording, const SplitParams& params) {
  std::string key = params.speaker_disjoint ? std::string("speaker:").append(std::to_string(id.speaker)) : recording;
  if (params.salt) key.append("#").append(std::to_string(params.salt));
  return static_cast<int>(Fnv1a64(key) % 100) < params.train_percent;
}

uint64_t ValidationDraw(uint64_t seed, const std::string& key) {
  return Fnv1a64("validation:" + std::to_string(seed) + ":" + key);
}

std::vector<std::string> HashedValidationRecordings(const std::vector<Sentence>& sentences, int percent,
                                                    uint64_t seed) {
  std::set<std::string> recordings, chosen;
  for (const auto& s : sentences) {
    recordings.insert(s.recording);
    if (static_cast<int>(ValidationDraw(seed, s.recording) % 100) < percent) chosen.insert(s.recording);
  }
  if (chosen.size() == recordings.size()) return {};
  return {chosen.begin(), chosen.end()};
}

std::vector<std::string> StratifiedValidationRecordings(const std::vector<Sentence>& sentences, int percent,
                                                        uint64_t seed) {
  std::vector<std::string> chosen;
  if (percent <= 0) return chosen;
  std::map<Emotion, std::vector<std::pair<uint64_t, std::string>>> by_emotion;
  {
    std::map<std::string, Emotion> recordings;
    for (const auto& s : sentences) recordings.emplace(s.recording, s.emotion);
    for (const auto& [recording, emotion] : recordings)
      by_emotion[emotion].emplace_back(ValidationDraw(seed, recording), recording);
  }
  for (auto& [emotion, list] : by_emotion) {
    if (list.size() < 2) continue;  // its only recording trains
    std::sort(list.begin(), list.end());
    const auto take =
        std::clamp<size_t>(static_cast<size_t>(std::lround(list.size() * percent / 100.0)), 1, list.size() - 1);
    for (size_t i = 0; i < take; ++i) chosen.push_back(list[i].second);
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

DatasetStats ComputeStats(const std::vector<Sentence>& sentences) {
  DatasetStats st;
  std::vector<std::string> recordings;
  for (const auto& s : sentences) {
    recordings.push_back(s.recording);
    ++st.sentences;
    st.words += static_cast<int>(s.words.size());
    for (size_t i = 0; i < s.words.size(); ++i) st.positive_words += s.placement(i) ? 1 : 0;
  }
  std::sort(recordings.begin(), recordings.end());
  st.recordings = static_cast<int>(std::unique(recordings.begin(), recordings.end()) - recordings.begin());
  return st;
}

Beat2Dataset LoadBeat2Dataset(const std::string& root, const DatasetParams& params) {
  namespace fs = std::filesystem;
  const fs::path textgrid_dir = fs::path(root) / "textgrid", sem_dir = fs::path(root) / "sem";
  for (const auto& dir : {textgrid_dir, sem_dir})
    if (!fs::is_directory(dir))
      throw Error("beat2.root", "folder " + dir.string() + " not found; a BEAT2 root holds textgrid/ and sem/",
                  {.file = root});
  Beat2Dataset data;
  data.root = root;
  std::map<std::string, std::string> textgrids, sems;  // id -> path
  for (const auto& e : fs::directory_iterator(textgrid_dir))
    if (e.is_regular_file() && e.path().extension() == ".TextGrid")
      textgrids[e.path().stem().string()] = e.path().string();
  for (const auto& e : fs::directory_iterator(sem_dir))
    if (e.is_regular_file() && e.path().extension() == ".txt") sems[e.path().stem().string()] = e.path().string();
  for (const auto& [id, path] : textgrids)
    if (!sems.count(id)) data.issues.push_back({"missing_sem", path, 0, "no sem/" + id + ".txt for this TextGrid"});
  for (const auto& [id, path] : sems)
    if (!textgrids.count(id))
      data.issues.push_back({"missing_textgrid", path, 0, "no textgrid/" + id + ".TextGrid for this sem file"});

  int used = 0, pairs = 0;
  for (const auto& [id, tg_path] : textgrids) {
    const auto sem_it = sems.find(id);
    if (sem_it == sems.end()) continue;
    ++pairs;
    if (params.max_recordings > 0 && used >= params.max_recordings) break;
    Beat2FileId fid;
    Emotion emotion;
    try {
      fid = ParseBeat2FileId(id);
      emotion = EmotionOfRecording(fid);
    } catch (const Error& e) {
      data.issues.push_back({"file_id", tg_path, 0, e.message()});
      continue;
    }
    speech::ImportedTimings timings;
    try {
      timings = speech::ReadTextGrid(tg_path);
    } catch (const Error& e) {
      data.issues.push_back(
          {"textgrid", e.where().file.empty() ? tg_path : e.where().file, e.where().line, e.message()});
      continue;
    }
    const auto segments = ParseSem(ReadFile(sem_it->second), sem_it->second, data.issues);
    std::vector<LabelledWord> words;
    for (const auto& tw : timings.words) {
      // a tier word may hold several SplitWords words ("3.5"): they share the interval and the label
      for (const auto& w : text::SplitWords(tw.word))
        words.push_back({.word = w.normalized, .start_s = tw.start_ms / 1000.0, .end_s = tw.end_ms / 1000.0});
    }
    if (words.empty()) {
      data.issues.push_back({"no_words", tg_path, 0, "the word tier has no words"});
      continue;
    }
    LabelWords(words, segments, params.positive_classes);
    auto sentences = SegmentSentences(words, id, emotion, fid.speaker, params.sentences);
    auto& target = IsTrainRecording(fid, id, params.split) ? data.train : data.test;
    for (auto& s : sentences) target.push_back(std::move(s));
    ++used;
  }
  if (pairs == 0)
    throw Error("beat2.root", "no TextGrid/sem pair found under " + root + " (textgrid/ID.TextGrid + sem/ID.txt)",
                {.file = root});
  data.train_stats = ComputeStats(data.train);
  data.test_stats = ComputeStats(data.test);
  return data;
}

}  // namespace gesture::train
