// Reading BEAT2-format data (docs/beat2-reader.md): file ids, sem annotations, word labels, sentences, the
// train/test split, and a whole dataset from a root folder with textgrid/ and sem/.
//
// Usage:
//   gesture::train::Beat2Dataset data = gesture::train::LoadBeat2Dataset("/data/beat_english_v2.0.0");
//   for (const auto& issue : data.issues) std::cerr << issue.Format() << "\n";   // missing pairs, bad lines
//   for (const gesture::train::Sentence& s : data.train) { s.text; s.emotion; s.intensity[i]; }
//
// Rules (all documented in docs/beat2-reader.md):
//  - id `{speaker}_{name}_{type}_{start}_{end}`; type 0 speech: emotion from `start` (1-64 neutral, 65-72 joy,
//    73-80 anger, 81-86 sadness, 87-94 contempt, 95-102 surprise, 103-110 fear, 111-118 disgust); type 1
//    conversation: neutral.
//  - a word's intensity is the score of the sem segment with the largest time overlap with the word; ties (within
//    1 us) go to the segment that starts earlier (then the earlier line); no overlapping segment: 0. placement = score
//    > 0.5.
//  - sentences end at a pause >= params.pause_s between consecutive words of the word tier (silences are the
//    gaps), and are cut at params.max_words (near-equal chunks): text::SplitSentences with the word timings, the
//    splitter inference uses, so training and inference segment alike.
//  - split by recording: FNV-1a 64 of the recording id (or the speaker, speaker_disjoint) mod 100 < train_percent.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/emotion.h"

namespace gesture::train {

struct Beat2FileId {
  int speaker = 0;
  std::string name;
  int type = 0;   // 0 speech, 1 conversation
  int start = 0;  // speech: the emotion index
  int end = 0;
};

// Throws Error "beat2.file_id" (field = the part that is wrong) for anything but five '_'-separated fields
// with integer speaker, type (0 or 1), start and end.
Beat2FileId ParseBeat2FileId(const std::string& id);
// Throws Error "beat2.emotion_index" for a speech start index outside 1..118.
Emotion EmotionOfRecording(const Beat2FileId& id);

// A problem found while building a dataset: reported, never silently skipped.
struct DataIssue {
  std::string kind;  // "missing_sem", "missing_textgrid", "sem_line", "textgrid", "file_id", "no_words"
  std::string file;
  int line = 0;
  std::string message;
  std::string Format() const;  // "file:line: kind: message"
};

struct SemSegment {
  std::string type;  // "07_iconic_h", "habit", ...
  double start_s = 0.0, end_s = 0.0, duration_s = 0.0;
  double score = 0.0;
  std::string keywords;
  int line = 0;
};

// Parses a sem file: tab-separated `type start end duration score [keywords]`, no header; blank lines are
// ignored. A malformed line (fewer than 5 fields, a non-number, end < start, score outside 0..1) is appended to
// `issues` (kind "sem_line", with file and line) and left out.
std::vector<SemSegment> ParseSem(const std::string& text, const std::string& file, std::vector<DataIssue>& issues);

struct LabelledWord {
  std::string word;  // one text::SplitWords word
  double start_s = 0.0, end_s = 0.0;
  double intensity = 0.0;  // the covering segment's score
  int segment = -1;        // index into the segments, -1 = none overlaps
};

// Which sem classes give a word its label (docs/beat2-reader.md, "Positive classes"). The paper binarizes
// BEAT2's per-word score at 0.5, and the score is the class number / 10, so its rule counts iconic_m/h (0.6,
// 0.7) and metaphoric_l/m/h (0.8-1.0): kIconicAndMetaphoric, the default. kIconic keeps only iconic_* segments:
// a word whose max-overlap segment is of another class gets intensity 0.
enum class PositiveClasses { kIconicAndMetaphoric, kIconic };
// "iconic+metaphoric" | "iconic"; throws Error "beat2.positive_classes" naming the expected values.
PositiveClasses ParsePositiveClasses(const std::string& name);
const char* PositiveClassesName(PositiveClasses classes);

// Labels each word (given with its interval) by the max-overlap rule above.
void LabelWords(std::vector<LabelledWord>& words, const std::vector<SemSegment>& segments,
                PositiveClasses classes = PositiveClasses::kIconicAndMetaphoric);

struct Sentence {
  std::string recording;  // file id
  int speaker = 0;
  Emotion emotion = Emotion::kNeutral;
  std::string text;                // words joined by single spaces; text::SplitWords(text) gives the words below
  std::vector<std::string> words;  // normalized words
  std::vector<float> intensity;    // per word, 0..1
  double start_s = 0.0, end_s = 0.0;
  bool placement(size_t i) const { return intensity[i] > 0.5f; }
};

struct SentenceParams {
  double pause_s = 0.2;  // a gap this long between words ends a sentence (docs/beat2-reader.md)
  int max_words = 40;    // the paper's cap; longer sentences are cut into near-equal chunks
};

// Groups labelled words (in time order) into sentences.
std::vector<Sentence> SegmentSentences(const std::vector<LabelledWord>& words, const std::string& recording,
                                       Emotion emotion, int speaker, const SentenceParams& params = {});

struct SplitParams {
  int train_percent = 80;
  bool speaker_disjoint = false;  // hash the speaker instead of the recording: no speaker in both splits
  uint64_t salt = 0;              // changes the split deterministically
};
uint64_t Fnv1a64(const std::string& s);
bool IsTrainRecording(const Beat2FileId& id, const std::string& recording, const SplitParams& params);

// The recordings of `sentences` (the training split) held out for validation, stratified by emotion: within each
// emotion, its recordings in the order of FNV-1a 64 of "validation:<seed>:<recording>", the first
// round(count x percent / 100) of them, at least one where the emotion has two or more. So the validation
// split has every emotion that has recordings to spare, in about its training share (a plain hash split of
// ~100 recordings gave the planted corpus a validation split of 6.9 % positives against 13.9 % in the test split,
// and BEAT2's emotions are per recording too). Empty when percent <= 0 or no emotion has two recordings
// (the trainer then holds out sentences instead). Sorted.
std::vector<std::string> StratifiedValidationRecordings(const std::vector<Sentence>& sentences, int percent,
                                                        uint64_t seed);
// The hashed split (`gesture train --validation-split hash`, which reproduces models trained with it): the
// recordings whose ValidationDraw of their id mod 100 < percent, sorted; empty when that is none or all of them.
std::vector<std::string> HashedValidationRecordings(const std::vector<Sentence>& sentences, int percent, uint64_t seed);
// FNV-1a 64 of "validation:<seed>:<key>": the order in which both validation splits (and the trainer's
// fall-back to single sentences) draw.
uint64_t ValidationDraw(uint64_t seed, const std::string& key);

struct DatasetParams {
  SentenceParams sentences;
  PositiveClasses positive_classes = PositiveClasses::kIconicAndMetaphoric;
  SplitParams split;
  int max_recordings = 0;  // 0 = all (sorted by id); for quick runs
};

struct DatasetStats {
  int recordings = 0, sentences = 0, words = 0, positive_words = 0;
};

struct Beat2Dataset {
  std::string root;
  std::vector<Sentence> train, test;
  std::vector<DataIssue> issues;
  DatasetStats train_stats, test_stats;
};

// Builds the dataset from root/textgrid/*.TextGrid and root/sem/*.txt (pairs by file id). Throws Error
// "beat2.root" when either folder is missing or no pair is found; everything else becomes an issue.
Beat2Dataset LoadBeat2Dataset(const std::string& root, const DatasetParams& params = {});

DatasetStats ComputeStats(const std::vector<Sentence>& sentences);

}  // namespace gesture::train
