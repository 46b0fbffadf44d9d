#include "train/corpus_generator.h"

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"

namespace gesture::train {
namespace {

std::string Num(double v) {
  std::string s = FormatFixed(v, 4);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

// First start index of each emotion's range and its length (docs/beat2-reader.md).
struct Range {
  Emotion emotion;
  int first, count;
};
constexpr Range kRanges[] = {{Emotion::kNeutral, 1, 64}, {Emotion::kJoy, 65, 8},      {Emotion::kAnger, 73, 8},
                             {Emotion::kSadness, 81, 6}, {Emotion::kContempt, 87, 8}, {Emotion::kSurprise, 95, 8},
                             {Emotion::kFear, 103, 8},   {Emotion::kDisgust, 111, 8}};
const char* kNames[] = {"scott", "wayne", "solomon", "lawrence", "stewart", "carla",  "sophie",  "miranda", "kieks",
                        "nidal", "zhao",  "lu",      "zhang",    "carlos",  "jorge",  "itoi",    "daiki",   "li",
                        "ayana", "kaita", "hailing", "kexin",    "goto",    "reamey", "yingqing"};

}  // namespace

const std::vector<std::string>& PlantedWords() {
  static const std::vector<std::string> words = {
      "huge",   "tiny",   "round",   "wave",  "mountain", "circle", "tall",  "wide",   "spin",  "climb",
      "throw",  "jump",   "ball",    "tree",  "box",      "river",  "giant", "narrow", "stack", "bridge",
      "square", "flying", "falling", "shake", "push",     "pull",   "high",  "deep",   "long",  "bigger"};
  return words;
}

const std::vector<std::string>& FillerWords() {
  static const std::vector<std::string> words = {
      "the",       "a",       "and",       "i",       "you",     "we",       "they",   "it",      "is",    "was",
      "to",        "of",      "in",        "on",      "that",    "this",     "with",   "for",     "but",   "so",
      "think",     "know",    "really",    "very",    "time",    "people",   "work",   "friends", "like",  "just",
      "because",   "when",    "then",      "about",   "would",   "could",    "maybe",  "always",  "never", "today",
      "weekend",   "music",   "movie",     "book",    "family",  "school",   "idea",   "reason",  "thing", "good",
      "bad",       "walk",    "feel",      "talk",    "say",     "go",       "come",   "home",    "day",   "night",
      "important", "usually", "sometimes", "morning", "weather", "question", "answer", "story",   "lot",   "much"};
  return words;
}

PlantedLabel PlantedRule(bool planted_word, Emotion emotion) {
  if (!planted_word) return {"01_beat_align", 0.1};
  switch (emotion) {
    case Emotion::kAnger:
    case Emotion::kFear: return {"07_iconic_h", 0.7};
    case Emotion::kJoy:
    case Emotion::kSurprise: return {"06_iconic_m", 0.6};
    default: return {"05_iconic_l", 0.5};
  }
}

double EmotionArousal(Emotion emotion) {
  switch (emotion) {
    case Emotion::kAnger: return 0.9;
    case Emotion::kFear: return 0.85;
    case Emotion::kSurprise: return 0.8;
    case Emotion::kJoy: return 0.75;
    case Emotion::kDisgust: return 0.5;
    case Emotion::kContempt: return 0.4;
    case Emotion::kSadness: return 0.3;
    case Emotion::kNeutral: return 0.2;
  }
  return 0.2;
}

bool IsAlwaysPlantedWord(size_t index) { return index % 3 == 0; }

PlantedLabel ArousalRule(size_t index, Emotion emotion) {
  const double arousal = EmotionArousal(emotion);
  if (!IsAlwaysPlantedWord(index) && arousal <= 0.6) return {"05_iconic_l", 0.5};
  const double score = std::round((0.55 + 0.3 * arousal) * 1000.0) / 1000.0;
  return {score >= 0.75 ? "07_iconic_h" : "06_iconic_m", score};
}

std::string FormatTextGrid(const std::vector<TierInterval>& words, double xmax, TextGridForm form) {
  std::ostringstream o;
  o << "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n";
  const std::vector<TierInterval> phones = {{0.0, xmax, ""}};
  auto tier = [&](const std::string& name, const std::vector<TierInterval>& iv, int index) {
    if (form == TextGridForm::kLong) {
      o << "    item [" << index << "]:\n        class = \"IntervalTier\" \n        name = \"" << name << "\" \n"
        << "        xmin = 0 \n        xmax = " << Num(xmax) << " \n        intervals: size = " << iv.size() << " \n";
      for (size_t i = 0; i < iv.size(); ++i)
        o << "        intervals [" << i + 1 << "]:\n            xmin = " << Num(iv[i].xmin)
          << " \n            xmax = " << Num(iv[i].xmax) << " \n            text = \"" << iv[i].text << "\" \n";
    } else {
      o << "\"IntervalTier\"\n\"" << name << "\"\n0\n" << Num(xmax) << "\n" << iv.size() << "\n";
      for (const auto& x : iv) o << Num(x.xmin) << "\n" << Num(x.xmax) << "\n\"" << x.text << "\"\n";
    }
  };
  if (form == TextGridForm::kLong) {
    o << "xmin = 0 \nxmax = " << Num(xmax) << " \ntiers? <exists> \nsize = 2 \nitem []: \n";
  } else {
    o << "0\n" << Num(xmax) << "\n<exists>\n2\n";
  }
  tier("words", words, 1);
  tier("phones", phones, 2);
  return o.str();
}

std::string ToUtf16Le(const std::string& ascii) {
  std::string out = "\xFF\xFE";
  for (char c : ascii) {
    out += c;
    out += '\0';
  }
  return out;
}

CorpusSummary GeneratePlantedCorpus(const std::string& root, const CorpusParams& p) {
  namespace fs = std::filesystem;
  if (p.recordings_per_speaker < 1 || p.recordings_per_speaker > 48 || p.speakers < 1 || p.min_words < 1 ||
      p.max_words < p.min_words || p.sentences_per_recording < 1)
    throw Error("corpus.params",
                "need speakers >= 1, 1 <= recordings_per_speaker <= 48, sentences >= 1, "
                "1 <= min_words <= max_words");
  fs::create_directories(fs::path(root) / "textgrid");
  fs::create_directories(fs::path(root) / "sem");
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto& planted = PlantedWords();
  const auto& filler = FillerWords();
  CorpusSummary summary;
  int file_index = 0;
  for (int speaker = 1; speaker <= p.speakers; ++speaker) {
    const std::string name = kNames[(speaker - 1) % (sizeof kNames / sizeof kNames[0])];
    for (int r = 0; r < p.recordings_per_speaker; ++r) {
      const Range& range = kRanges[r % 8];
      const int start = range.first + (r / 8) % range.count;
      const std::string id = std::to_string(speaker) + "_" + name + "_0_" + std::to_string(start) + "_" +
                             std::to_string(start);
      std::vector<TierInterval> tier;
      std::ostringstream sem;
      double t = 0.0;
      std::string seg_type;
      double seg_start = 0.0, seg_end = 0.0, seg_score = 0.0;
      std::string seg_words;
      auto flush = [&]() {
        if (seg_type.empty()) return;
        sem << seg_type << '\t' << Num(seg_start) << '\t' << Num(seg_end) << '\t' << Num(seg_end - seg_start) << '\t'
            << Num(seg_score) << '\t' << seg_words << '\n';
        seg_type.clear();
        seg_words.clear();
      };
      for (int s = 0; s < p.sentences_per_recording; ++s) {
        const double pause = 0.6 + 0.4 * unit(rng);
        tier.push_back({t, t + pause, ""});
        t += pause;
        const int n = p.min_words + static_cast<int>(unit(rng) * (p.max_words - p.min_words + 1) * 0.9999);
        for (int w = 0; w < n; ++w) {
          if (w > 0 && unit(rng) < 0.3) {  // short within-sentence gap, well under the sentence pause
            const double gap = 0.02 + 0.08 * unit(rng);
            tier.push_back({t, t + gap, ""});
            t += gap;
          }
          const bool is_planted = unit(rng) < p.planted_rate;
          const size_t index = is_planted ? static_cast<size_t>(unit(rng) * planted.size()) % planted.size()
                                          : static_cast<size_t>(unit(rng) * filler.size()) % filler.size();
          const std::string& word = is_planted ? planted[index] : filler[index];
          PlantedLabel label = is_planted && p.rule == PlantedRuleKind::kArousal
                                   ? ArousalRule(index, range.emotion)
                                   : PlantedRule(is_planted, range.emotion);
          if (!is_planted && unit(rng) < 0.5) label = {"00_nogesture", 0.0};
          const double duration = 0.2 + 0.25 * unit(rng);
          tier.push_back({t, t + duration, word});
          if (label.type != seg_type) {
            flush();
            seg_type = label.type;
            seg_start = t;
            seg_score = label.score;
          }
          seg_end = t + duration;
          if (label.score > 0.0) seg_words += (seg_words.empty() ? "" : " ") + word;
          t += duration;
          ++summary.words;
          summary.positive_words += label.score > 0.5 ? 1 : 0;
        }
        flush();  // segments never span a sentence pause
        ++summary.sentences;
      }
      const double tail = 0.5;
      tier.push_back({t, t + tail, ""});
      t += tail;
      const TextGridForm form = p.mixed_formats && file_index % 3 == 1 ? TextGridForm::kShort : TextGridForm::kLong;
      std::string textgrid = FormatTextGrid(tier, t, form);
      if (p.mixed_formats && file_index % 5 == 4) textgrid = ToUtf16Le(textgrid);
      WriteFileAtomic((fs::path(root) / "textgrid" / (id + ".TextGrid")).string(), textgrid);
      WriteFileAtomic((fs::path(root) / "sem" / (id + ".txt")).string(), sem.str());
      ++summary.recordings;
      ++file_index;
    }
  }
  return summary;
}

}  // namespace gesture::train

#include "predictor/lexical_baseline.h"
#include "text/sentences.h"
#include "text/words.h"

namespace gesture::train {

CorpusSummary GenerateScriptCorpus(const std::string& script_path, const std::string& root,
                                   const ScriptCorpusParams& params) {
  namespace fs = std::filesystem;
  const std::string text = ReadFile(script_path);
  std::vector<std::string> scripts;
  {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (!text::SplitWords(line).empty()) scripts.push_back(line);
    }
  }
  if (scripts.empty()) throw Error("corpus.script", "no script text found", {.file = script_path});
  if (params.max_scripts > 0 && static_cast<int>(scripts.size()) > params.max_scripts)
    scripts.resize(static_cast<size_t>(params.max_scripts));
  fs::create_directories(fs::path(root) / "textgrid");
  fs::create_directories(fs::path(root) / "sem");
  auto labeller = predictor::MakeLexicalBaseline({.empath_path = params.empath_path});
  CorpusSummary summary;
  for (size_t si = 0; si < scripts.size(); ++si) {
    const std::string& script = scripts[si];
    const auto words = text::SplitWords(script);
    const auto chunks = text::SplitSentences(script, words);
    for (Emotion emotion : params.emotions) {
      int start = 1;
      for (const auto& r : kRanges)
        if (r.emotion == emotion) start = r.first;
      const std::string id = std::to_string(si + 1) + "_script_0_" + std::to_string(start) + "_" +
                             std::to_string(start);
      std::vector<TierInterval> tier;
      std::ostringstream sem;
      double t = 0.0;
      for (const auto& chunk : chunks) {
        tier.push_back({t, t + 0.6, ""});
        t += 0.6;
        const std::string sentence = script.substr(static_cast<size_t>(chunk.char_begin),
                                                   static_cast<size_t>(chunk.char_end - chunk.char_begin));
        const auto predictions = labeller->Predict(sentence, emotion);
        for (int k = 0; k < chunk.word_count; ++k) {
          const auto& w = words[static_cast<size_t>(chunk.first_word + k)];
          const auto& p = predictions[static_cast<size_t>(k)];
          if (k > 0) {
            tier.push_back({t, t + 0.05, ""});
            t += 0.05;
          }
          const double duration = 0.1 + 0.06 * static_cast<double>(w.normalized.size());
          tier.push_back({t, t + duration, w.normalized});
          PlantedLabel label = {"00_nogesture", 0.0};
          if (p.placement)
            label = p.intensity >= 0.75 ? PlantedLabel{"07_iconic_h", 0.7} : PlantedLabel{"06_iconic_m", 0.6};
          else if (p.placement_probability >= 0.3) label = {"01_beat_align", 0.1};
          sem << label.type << '\t' << Num(t) << '\t' << Num(t + duration) << '\t' << Num(duration) << '\t'
              << Num(label.score) << '\t' << (label.score > 0.0 ? w.normalized : "") << '\n';
          t += duration;
          ++summary.words;
          summary.positive_words += label.score > 0.5 ? 1 : 0;
        }
        ++summary.sentences;
      }
      tier.push_back({t, t + 0.5, ""});
      t += 0.5;
      WriteFileAtomic((fs::path(root) / "textgrid" / (id + ".TextGrid")).string(),
                      FormatTextGrid(tier, t, TextGridForm::kLong));
      WriteFileAtomic((fs::path(root) / "sem" / (id + ".txt")).string(), sem.str());
      ++summary.recordings;
    }
  }
  return summary;
}

}  // namespace gesture::train
