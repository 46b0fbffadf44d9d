#include "predictor/lexical_baseline.h"

#include <algorithm>
#include <array>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "text/words.h"

namespace gesture::predictor {
namespace {

// Words that depict size, shape, motion or place: the classic iconic/deictic gesture triggers.
constexpr std::array<std::string_view, 96> kDepictiveWords = {
    "big",    "huge",   "enormous",   "giant",   "tiny",   "small",   "little", "tall",    "short",   "long",
    "wide",   "narrow", "thick",      "thin",    "round",  "circle",  "square", "flat",    "high",    "low",
    "deep",   "heavy",  "massive",    "large",   "up",     "down",    "above",  "below",   "under",   "over",
    "around", "across", "through",    "between", "inside", "outside", "left",   "right",   "forward", "backward",
    "here",   "there",  "far",        "near",    "top",    "bottom",  "side",   "edge",    "throw",   "catch",
    "push",   "pull",   "lift",       "drop",    "carry",  "grab",    "hold",   "open",    "close",   "build",
    "break",  "cut",    "climb",      "fall",    "jump",   "run",     "walk",   "swim",    "fly",     "spin",
    "turn",   "roll",   "shake",      "wave",    "point",  "draw",    "write",  "pour",    "fill",    "stack",
    "bend",   "twist",  "stretch",    "squeeze", "hit",    "kick",    "punch",  "explode", "rise",    "grow",
    "shrink", "expand", "everything", "all",     "whole",  "full"};

constexpr std::array<std::string_view, 113> kFunctionWords = {
    "a",     "an",   "the",    "and",   "or",    "but",   "if",     "then",  "so",    "because", "as",    "of",
    "at",    "by",   "for",    "with",  "to",    "from",  "in",     "on",    "into",  "onto",    "about", "than",
    "that",  "this", "these",  "those", "it",    "its",   "i",      "me",    "my",    "mine",    "you",   "your",
    "yours", "he",   "him",    "his",   "she",   "her",   "hers",   "we",    "us",    "our",     "they",  "them",
    "their", "is",   "am",     "are",   "was",   "were",  "be",     "been",  "being", "do",      "does",  "did",
    "have",  "has",  "had",    "will",  "would", "shall", "should", "can",   "could", "may",     "might", "must",
    "not",   "no",   "yes",    "what",  "which", "who",   "whom",   "whose", "when",  "where",   "why",   "how",
    "just",  "very", "really", "also",  "too",   "some",  "any",    "each",  "every", "such",    "own",   "same",
    "other", "more", "most",   "much",  "many",  "only",  "even",   "still", "yet",   "well",    "like",  "oh",
    "um",    "uh",   "okay"};

constexpr std::array<std::string_view, 2> kDepictiveCategories = {"shape_and_size", "movement"};
constexpr std::array<std::string_view, 25> kConcreteCategories = {
    "body",    "vehicle",   "animal",   "tool",  "weapon",  "breaking", "fire",   "water", "ocean",
    "plant",   "furniture", "clothing", "car",   "ship",    "toy",      "sports", "dance", "eating",
    "cooking", "swimming",  "hiking",   "fight", "weather", "beach",    "music"};

struct ClassRule {
  double base_probability;
  double strength;
};

ClassRule RuleOf(WordClass c) {
  switch (c) {
    case WordClass::kDepictive: return {0.80, 1.0};
    case WordClass::kConcrete: return {0.60, 0.8};
    case WordClass::kContent: return {0.30, 0.5};
    case WordClass::kFunction: return {0.05, 0.2};
  }
  return {0.05, 0.2};
}

// The word and its forms with one common suffix removed ("throws" -> "throw", "jumping" -> "jump", "jump"+"e").
std::vector<std::string> Forms(const std::string& w) {
  std::vector<std::string> forms = {w};
  auto strip = [&](std::string_view suffix, std::string_view add = "") {
    if (w.size() > suffix.size() + 2 && w.compare(w.size() - suffix.size(), suffix.size(), suffix) == 0)
      forms.push_back(w.substr(0, w.size() - suffix.size()) + std::string(add));
  };
  strip("s");
  strip("es");
  strip("ed");
  strip("ed", "e");
  strip("d");
  strip("ing");
  strip("ing", "e");
  strip("ly");
  // doubled consonant: "running" -> "run", "dropped" -> "drop"
  for (std::string_view suffix : {"ing", "ed"}) {
    if (w.size() > suffix.size() + 3 && w.compare(w.size() - suffix.size(), suffix.size(), suffix) == 0) {
      const std::string stem = w.substr(0, w.size() - suffix.size());
      if (stem[stem.size() - 1] == stem[stem.size() - 2]) forms.push_back(stem.substr(0, stem.size() - 1));
    }
  }
  return forms;
}

class LexicalBaseline : public Predictor {
 public:
  explicit LexicalBaseline(LexicalBaselineParams params) : params_(std::move(params)) {
    const std::string path = params_.empath_path.empty() ? DataPath("models/lexicon/empath/categories.tsv")
                                                         : params_.empath_path;
    std::string data;
    try {
      data = ReadFile(path);
    } catch (const Error& e) {
      throw Error("lexicon.read", "cannot read the Empath lexicon (" + e.message() + ")", {.file = path});
    }
    for (auto w : kDepictiveWords) classes_.emplace(std::string(w), WordClass::kDepictive);
    for (auto w : kFunctionWords) function_words_.emplace(w);
    size_t pos = 0;
    int line_no = 0;
    int categories = 0;
    while (pos < data.size()) {
      size_t eol = data.find('\n', pos);
      if (eol == std::string::npos) eol = data.size();
      ++line_no;
      const std::string line = data.substr(pos, eol - pos);
      pos = eol + 1;
      if (line.empty()) continue;
      const size_t tab = line.find('\t');
      if (tab == std::string::npos || tab == 0)
        throw Error("lexicon.read", "expected '<category>\\t<word>\\t...'", {.file = path, .line = line_no});
      ++categories;
      const std::string category = line.substr(0, tab);
      WordClass cls;
      if (std::find(kDepictiveCategories.begin(), kDepictiveCategories.end(), category) != kDepictiveCategories.end())
        cls = WordClass::kDepictive;
      else if (std::find(kConcreteCategories.begin(), kConcreteCategories.end(), category) != kConcreteCategories.end())
        cls = WordClass::kConcrete;
      else continue;
      size_t b = tab + 1;
      while (b <= line.size()) {
        size_t e = line.find('\t', b);
        if (e == std::string::npos) e = line.size();
        if (e > b) {
          std::string word = text::NormalizeWord(line.substr(b, e - b));
          auto [it, inserted] = classes_.emplace(word, cls);
          if (!inserted && cls == WordClass::kDepictive) it->second = cls;  // depictive wins over concrete
        }
        b = e + 1;
      }
    }
    if (categories == 0) throw Error("lexicon.read", "no categories in file", {.file = path});
  }

  std::string name() const override { return "lexical-baseline"; }
  bool meaningful() const override { return true; }

  WordClass Classify(const std::string& w) const {
    if (function_words_.count(w)) return WordClass::kFunction;
    WordClass best = WordClass::kContent;
    bool found = false;
    for (const auto& form : Forms(w)) {
      auto it = classes_.find(form);
      if (it != classes_.end() && (!found || static_cast<int>(it->second) < static_cast<int>(best))) {
        best = it->second;
        found = true;
      }
    }
    if (found) return best;
    int letters = 0;
    for (char c : w) letters += (c >= 'a' && c <= 'z') || static_cast<unsigned char>(c) >= 0x80;
    return letters >= 3 ? WordClass::kContent : WordClass::kFunction;
  }

  // Word by word: sentence boundaries (and so the timings) do not change its rules.
  std::vector<WordPrediction> Predict(std::string_view text, Emotion emotion,
                                      std::span<const WordTiming> = {}) override {
    const double arousal = EmotionArousal(emotion);
    std::vector<WordPrediction> out;
    const auto words = text::SplitWords(text);
    for (size_t i = 0; i < words.size(); ++i) {
      const ClassRule rule = RuleOf(Classify(words[i].normalized));
      WordPrediction p;
      p.word = words[i].text;
      p.word_index = static_cast<int>(i);
      p.placement_probability = std::min(1.0, rule.base_probability * (0.75 + 0.5 * arousal));
      p.placement = p.placement_probability >= params_.threshold;
      p.intensity = rule.strength * (0.4 + 0.6 * arousal);
      out.push_back(std::move(p));
    }
    return out;
  }

 private:
  LexicalBaselineParams params_;
  std::unordered_map<std::string, WordClass> classes_;
  std::unordered_set<std::string_view> function_words_;
};

}  // namespace

double EmotionArousal(Emotion emotion) {
  switch (emotion) {
    case Emotion::kAnger: return 0.9;
    case Emotion::kFear: return 0.85;
    case Emotion::kSurprise: return 0.85;
    case Emotion::kJoy: return 0.7;
    case Emotion::kDisgust: return 0.6;
    case Emotion::kContempt: return 0.5;
    case Emotion::kNeutral: return 0.35;
    case Emotion::kSadness: return 0.25;
  }
  return 0.35;
}

std::unique_ptr<Predictor> MakeLexicalBaseline(LexicalBaselineParams params) {
  return std::make_unique<LexicalBaseline>(std::move(params));
}

}  // namespace gesture::predictor
