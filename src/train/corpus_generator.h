// A BEAT-format corpus with a planted rule (docs/training.md#planted-corpus): writes textgrid/ and sem/ exactly
// as BEAT2 lays them out, so training and throughput runs go through the same reader as real data.
//
// Usage:
//   gesture::train::CorpusParams p;  p.speakers = 2;  p.recordings_per_speaker = 16;
//   auto summary = gesture::train::GeneratePlantedCorpus("/tmp/corpus", p);
//   auto data = gesture::train::LoadBeat2Dataset("/tmp/corpus");
//
// The planted rule, per word: a word from PlantedWords() in anger or fear -> 07_iconic_h (0.7), in joy or
// surprise -> 06_iconic_m (0.6), in neutral, sadness, contempt or disgust -> 05_iconic_l (0.5, NOT a placement);
// any other word -> 01_beat_align (0.1) or 00_nogesture (0.0), at random. So placement = planted word AND a
// high-arousal emotion: a model must use both the word and the emotion input to beat the majority class.
// Consecutive words of one class share one sem segment.
//
// Rule kArousal (CorpusParams::rule; `gesture corpus --rule arousal`): two classes of planted words and an
// intensity that scales with the emotion's arousal (EmotionArousal): a word of PlantedWords() whose index is a
// multiple of 3 (10 "always" words) is placed in every emotion with score 0.55 + 0.3 arousal; the other 20
// ("arousal-gated") are placed with that score only in the four high-arousal emotions (anger, fear, surprise,
// joy) and are 05_iconic_l (0.5, not a placement) otherwise; sem type by score (>= 0.75 07_iconic_h, else
// 06_iconic_m). Filler words as above. So a model has to tell the two word classes apart and read the emotion.
// TextGrids alternate long form, short form and (every fifth) UTF-16 LE so that every reader path is exercised.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/emotion.h"

namespace gesture::train {

enum class PlantedRuleKind {
  kGated,    // every planted word placed only in high-arousal emotions (the original rule)
  kArousal,  // "always" words placed everywhere, "arousal-gated" words only in high arousal; intensity by arousal
};

struct CorpusParams {
  int speakers = 25;
  int recordings_per_speaker = 48;   // at most 48 (8 emotions x 6 distinct start indices)
  int sentences_per_recording = 15;  // 25 x 48 x 15 = 18,000 sentences: BEAT2's size
  int min_words = 6, max_words = 18;
  double planted_rate = 0.2;  // probability that a word is drawn from PlantedWords()
  uint64_t seed = 7;
  bool mixed_formats = true;  // long/short/UTF-16 TextGrids; false: long form UTF-8 only
  PlantedRuleKind rule = PlantedRuleKind::kGated;
};

struct CorpusSummary {
  int recordings = 0, sentences = 0, words = 0, positive_words = 0;
};

// The words that carry the rule, and the filler vocabulary.
const std::vector<std::string>& PlantedWords();
const std::vector<std::string>& FillerWords();

// The sem type and score the rule gives a word in an emotion (filler words: returns 01_beat_align/0.1; the
// generator draws beat or no-gesture for them).
struct PlantedLabel {
  std::string type;
  double score = 0.0;
};
PlantedLabel PlantedRule(bool planted_word, Emotion emotion);

// Rule kArousal. Arousal per emotion in [0, 1]: anger 0.9, fear 0.85, surprise 0.8, joy 0.75 (high: > 0.6),
// disgust 0.5, contempt 0.4, sadness 0.3, neutral 0.2.
double EmotionArousal(Emotion emotion);
// Whether PlantedWords()[index] is an "always" word (index % 3 == 0) under kArousal.
bool IsAlwaysPlantedWord(size_t index);
// The kArousal label of planted word PlantedWords()[index] in `emotion` (filler words: as PlantedRule).
PlantedLabel ArousalRule(size_t index, Emotion emotion);

// Writes root/textgrid/{id}.TextGrid and root/sem/{id}.txt (creating the folders; files atomically).
CorpusSummary GeneratePlantedCorpus(const std::string& root, const CorpusParams& params = {});

// Praat TextGrid text for one "words" tier plus a "phones" tier; intervals must tile [0, xmax] (silences "").
struct TierInterval {
  double xmin = 0.0, xmax = 0.0;
  std::string text;
};
enum class TextGridForm { kLong, kShort };
std::string FormatTextGrid(const std::vector<TierInterval>& words, double xmax, TextGridForm form);
// UTF-8 (ASCII) text to UTF-16 LE with a BOM, as Praat writes non-ASCII files.
std::string ToUtf16Le(const std::string& ascii);

}  // namespace gesture::train

namespace gesture::train {

// A BEAT-format corpus from script texts (one script per line, e.g. BEAT's beat_words.txt) with weak labels
// (docs/training.md#script-corpus): script i becomes speaker i+1, read once in each of `emotions`; sentences
// come from text::SplitSentences; word timings are synthetic (0.1 s + 0.06 s per letter, 0.05 s between words,
// 0.6 s between sentences); labels come from the lexical baseline (predictor/lexical_baseline.h) applied to the
// sentence in the recording's emotion: placement -> 07_iconic_h (0.7) if its intensity >= 0.75 else
// 06_iconic_m (0.6); otherwise 01_beat_align (0.1) when its probability >= 0.3, else 00_nogesture (0).
// Train with the speaker-disjoint split so that test scripts are unseen texts.
struct ScriptCorpusParams {
  std::vector<Emotion> emotions = {Emotion::kNeutral, Emotion::kJoy,      Emotion::kSadness, Emotion::kAnger,
                                   Emotion::kFear,    Emotion::kSurprise, Emotion::kDisgust, Emotion::kContempt};
  int max_scripts = 0;      // 0 = all lines
  std::string empath_path;  // for the lexical baseline; empty = its default
};
CorpusSummary GenerateScriptCorpus(const std::string& script_path, const std::string& root,
                                   const ScriptCorpusParams& params = {});

}  // namespace gesture::train
