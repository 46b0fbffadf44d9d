#include "train/beat2.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "core/error.h"
#include "core/file_util.h"
#include "text/words.h"

namespace gesture::train {
namespace {

namespace fs = std::filesystem;

std::string Data(const std::string& p) { return std::string(GESTURE_TEST_DATA) + "/" + p; }

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_train_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Beat2FileIdTest, ParsesFields) {
  const auto id = ParseBeat2FileId("2_scott_0_65_65");
  EXPECT_EQ(id.speaker, 2);
  EXPECT_EQ(id.name, "scott");
  EXPECT_EQ(id.type, 0);
  EXPECT_EQ(id.start, 65);
  EXPECT_EQ(id.end, 65);
}

TEST(Beat2FileIdTest, EmotionComesFromStartOfSpeech) {
  auto emotion = [](const std::string& id) { return EmotionOfRecording(ParseBeat2FileId(id)); };
  EXPECT_EQ(emotion("2_scott_0_1_1"), Emotion::kNeutral);
  EXPECT_EQ(emotion("2_scott_0_64_64"), Emotion::kNeutral);
  EXPECT_EQ(emotion("2_scott_0_65_65"), Emotion::kJoy);
  EXPECT_EQ(emotion("2_scott_0_72_72"), Emotion::kJoy);
  EXPECT_EQ(emotion("2_scott_0_73_73"), Emotion::kAnger);
  EXPECT_EQ(emotion("2_scott_0_86_86"), Emotion::kSadness);
  EXPECT_EQ(emotion("2_scott_0_87_87"), Emotion::kContempt);
  EXPECT_EQ(emotion("2_scott_0_95_95"), Emotion::kSurprise);
  EXPECT_EQ(emotion("2_scott_0_110_110"), Emotion::kFear);
  EXPECT_EQ(emotion("2_scott_0_118_118"), Emotion::kDisgust);
  // conversation: neutral whatever the index; the emotion index is NOT the type field
  EXPECT_EQ(emotion("2_scott_1_80_80"), Emotion::kNeutral);
  EXPECT_EQ(emotion("2_scott_0_80_1"), Emotion::kAnger);
}

TEST(Beat2FileIdTest, RejectsMalformedIds) {
  for (const std::string bad : {"2_scott_0_1", "x_scott_0_1_1", "2_scott_5_1_1", "2_scott_0_a_1"}) {
    try {
      ParseBeat2FileId(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "beat2.file_id") << bad;
    }
  }
  try {
    EmotionOfRecording(ParseBeat2FileId("2_scott_0_119_119"));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "beat2.emotion_index");
  }
}

TEST(SemTest, ParsesGoodLinesAndReportsMalformedOnesWithLine) {
  std::vector<DataIssue> issues;
  const auto segments = ParseSem(ReadFile(Data("train/malformed_sem.txt")), "malformed_sem.txt", issues);
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[0].type, "01_beat_align");
  EXPECT_DOUBLE_EQ(segments[1].start_s, 3.119);
  EXPECT_DOUBLE_EQ(segments[1].score, 0.7);
  EXPECT_EQ(segments[1].keywords, "relaxing");
  EXPECT_EQ(segments[2].keywords, "Monday through Friday");
  EXPECT_EQ(segments[2].line, 5);
  ASSERT_EQ(issues.size(), 4u);
  EXPECT_EQ(issues[0].line, 4);  // "abc" end
  EXPECT_NE(issues[0].message.find("end 'abc' is not a number"), std::string::npos);
  EXPECT_EQ(issues[1].line, 6);  // end before start
  EXPECT_EQ(issues[2].line, 7);  // two fields
  EXPECT_EQ(issues[3].line, 8);  // score 1.6
  EXPECT_EQ(issues[0].Format().rfind("malformed_sem.txt:4: sem_line: ", 0), 0u) << issues[0].Format();
}

TEST(LabelWordsTest, MaxOverlapTiesGoToEarlierSegment) {
  std::vector<SemSegment> segments = {
      {.type = "07_iconic_h", .start_s = 1.0, .end_s = 2.0, .score = 0.7, .line = 2},
      {.type = "01_beat_align", .start_s = 0.0, .end_s = 1.0, .score = 0.1, .line = 1},
      {.type = "10_metaphoric_h", .start_s = 2.0, .end_s = 3.0, .score = 1.0, .line = 3}};
  std::vector<LabelledWord> words = {{.word = "a", .start_s = 0.2, .end_s = 0.5},   // inside beat
                                     {.word = "b", .start_s = 0.9, .end_s = 1.3},   // 0.1 beat, 0.3 iconic -> iconic
                                     {.word = "c", .start_s = 1.8, .end_s = 2.2},   // 0.2 / 0.2 tie -> earlier (iconic)
                                     {.word = "d", .start_s = 3.5, .end_s = 3.9}};  // no segment -> 0
  LabelWords(words, segments);
  EXPECT_DOUBLE_EQ(words[0].intensity, 0.1);
  EXPECT_DOUBLE_EQ(words[1].intensity, 0.7);
  EXPECT_EQ(words[2].segment, 0);
  EXPECT_DOUBLE_EQ(words[2].intensity, 0.7);
  EXPECT_EQ(words[3].segment, -1);
  EXPECT_DOUBLE_EQ(words[3].intensity, 0.0);
}

TEST(LabelWordsTest, IconicOnlyZeroesWordsOfOtherClasses) {
  std::vector<SemSegment> segments = {
      {.type = "07_iconic_h", .start_s = 0.0, .end_s = 1.0, .score = 0.7, .line = 1},
      {.type = "09_metaphoric_m", .start_s = 1.0, .end_s = 2.0, .score = 0.9, .line = 2}};
  auto words = std::vector<LabelledWord>{{.word = "a", .start_s = 0.2, .end_s = 0.5},
                                         {.word = "b", .start_s = 1.2, .end_s = 1.5}};
  auto both = words;
  LabelWords(both, segments);  // the paper's rule: score > 0.5 counts either class
  EXPECT_DOUBLE_EQ(both[1].intensity, 0.9);
  LabelWords(words, segments, PositiveClasses::kIconic);
  EXPECT_DOUBLE_EQ(words[0].intensity, 0.7);
  EXPECT_DOUBLE_EQ(words[1].intensity, 0.0);
  EXPECT_EQ(words[1].segment, 1);  // still the max-overlap segment, only not counted
  EXPECT_EQ(ParsePositiveClasses("iconic"), PositiveClasses::kIconic);
  EXPECT_EQ(ParsePositiveClasses("iconic+metaphoric"), PositiveClasses::kIconicAndMetaphoric);
  EXPECT_THROW(ParsePositiveClasses("metaphoric"), Error);
}

TEST(SegmentSentencesTest, SplitsAtPausesAndCapsLength) {
  std::vector<LabelledWord> words;
  double t = 0.0;
  for (int i = 0; i < 50; ++i) {
    if (i == 5) t += 0.5;  // a pause
    std::string name = "w";
    name.append(std::to_string(i));  // not "w" + ...: GCC 12 -Wrestrict false positive
    words.push_back({.word = name, .start_s = t, .end_s = t + 0.2, .intensity = i == 3 ? 0.7 : 0.0});
    t += 0.25;  // 0.05 s gaps do not split
  }
  const auto sentences =
      SegmentSentences(words, "2_scott_0_1_1", Emotion::kNeutral, 2, {.pause_s = 0.2, .max_words = 40});
  // 5 words, then 45 words cut into 23 + 22, as text::SplitSentences cuts them at inference
  ASSERT_EQ(sentences.size(), 3u);
  EXPECT_EQ(sentences[0].words.size(), 5u);
  EXPECT_EQ(sentences[1].words.size(), 23u);
  EXPECT_EQ(sentences[2].words.size(), 22u);
  EXPECT_TRUE(sentences[0].placement(3));
  EXPECT_FALSE(sentences[0].placement(2));
  EXPECT_EQ(sentences[0].text, "w0 w1 w2 w3 w4");
  size_t total = 0;
  for (const auto& s : sentences) total += s.words.size();
  EXPECT_EQ(total, 50u);
}

TEST(SplitTest, DeterministicAndRoughlyEightyTwenty) {
  SplitParams params;
  int train = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::string id = std::to_string(i % 30 + 1) + "_x_0_" + std::to_string(i % 118 + 1) + "_" + std::to_string(i);
    const auto fid = ParseBeat2FileId(id);
    const bool a = IsTrainRecording(fid, id, params);
    EXPECT_EQ(a, IsTrainRecording(fid, id, params));
    train += a;
  }
  EXPECT_GT(train, 740);
  EXPECT_LT(train, 860);
  // speaker-disjoint: every recording of a speaker on the same side
  params.speaker_disjoint = true;
  const auto a = ParseBeat2FileId("7_a_0_1_1"), b = ParseBeat2FileId("7_b_0_90_90");
  EXPECT_EQ(IsTrainRecording(a, "7_a_0_1_1", params), IsTrainRecording(b, "7_b_0_90_90", params));
}

// Recordings with emotions in unequal numbers (neutral 40, anger 10, sadness 3, fear 1), two sentences each.
std::vector<Sentence> SentencesByEmotion() {
  std::vector<Sentence> out;
  const std::pair<Emotion, int> counts[] = {
      {Emotion::kNeutral, 40}, {Emotion::kAnger, 10}, {Emotion::kSadness, 3}, {Emotion::kFear, 1}};
  for (const auto& [emotion, count] : counts)
    for (int r = 0; r < count; ++r)
      for (int k = 0; k < 2; ++k) {
        Sentence s;
        s.recording = "1_x_0_" + std::to_string(static_cast<int>(emotion)) + "_" + std::to_string(r);
        s.emotion = emotion;
        out.push_back(s);
      }
  return out;
}

TEST(StratifiedValidationTest, EveryEmotionWithRecordingsToSpareInItsShare) {
  const auto sentences = SentencesByEmotion();
  const auto chosen = StratifiedValidationRecordings(sentences, 10, 1);
  std::map<Emotion, int> per_emotion;
  for (const auto& recording : chosen)
    for (const auto& s : sentences)
      if (s.recording == recording) {
        ++per_emotion[s.emotion];
        break;
      }
  EXPECT_EQ(per_emotion[Emotion::kNeutral], 4);  // 10 % of 40
  EXPECT_EQ(per_emotion[Emotion::kAnger], 1);
  EXPECT_EQ(per_emotion[Emotion::kSadness], 1);      // at least one where there are two or more
  EXPECT_EQ(per_emotion.count(Emotion::kFear), 0u);  // its only recording trains
  EXPECT_EQ(chosen.size(), 6u);
  EXPECT_TRUE(std::is_sorted(chosen.begin(), chosen.end()));
  EXPECT_EQ(chosen, StratifiedValidationRecordings(sentences, 10, 1));  // deterministic
  EXPECT_NE(chosen, StratifiedValidationRecordings(sentences, 10, 2));  // the seed picks others
  EXPECT_TRUE(StratifiedValidationRecordings(sentences, 0, 1).empty());
  // never the whole of an emotion, even at 99 %
  EXPECT_EQ(StratifiedValidationRecordings(sentences, 99, 1).size(), 39u + 9u + 2u);
}

TEST(HashedValidationTest, TheRecordingsWhoseDrawFallsUnderThePercentNeverAll) {
  const auto sentences = SentencesByEmotion();  // 54 recordings
  const auto chosen = HashedValidationRecordings(sentences, 10, 1);
  EXPECT_TRUE(std::is_sorted(chosen.begin(), chosen.end()));
  for (const auto& recording : chosen) EXPECT_LT(ValidationDraw(1, recording) % 100, 10u) << recording;
  size_t expected = 0;
  std::set<std::string> recordings;
  for (const auto& s : sentences) recordings.insert(s.recording);
  for (const auto& r : recordings) expected += ValidationDraw(1, r) % 100 < 10;
  EXPECT_EQ(chosen.size(), expected);
  EXPECT_GT(chosen.size(), 0u);
  EXPECT_TRUE(HashedValidationRecordings(sentences, 100, 1).empty());  // all of them: none (sentences instead)
  EXPECT_TRUE(HashedValidationRecordings(sentences, 0, 1).empty());
}

// The real BEAT2 TextGrids with generated sem files; one sem file has malformed lines, one TextGrid lacks its
// sem file and one sem file lacks its TextGrid.
TEST(LoadBeat2DatasetTest, RealTextGridsWithGeneratedSem) {
  const fs::path root = FreshDir("real");
  fs::create_directories(root / "textgrid");
  fs::create_directories(root / "sem");
  for (const std::string id : {"2_scott_0_1_1", "2_scott_0_2_2", "2_scott_0_3_3"})
    fs::copy_file(Data("beat2/" + id + ".TextGrid"), root / "textgrid" / (id + ".TextGrid"));
  // words of 2_scott_0_1_1: "relaxing" is 3.02..3.6 or so; label 3.119-4.785 iconic_h as the doc's example
  WriteFileAtomic((root / "sem" / "2_scott_0_1_1.txt").string(),
                  "01_beat_align\t0\t3.119\t3.119\t0.1\n07_iconic_h\t3.119\t4.785\t1.666\t0.7\trelaxing\n"
                  "10_metaphoric_h\t13.494\t15.358\t1.864\t1.0\tMonday through Friday\n");
  WriteFileAtomic((root / "sem" / "2_scott_0_2_2.txt").string(),
                  "06_iconic_m\t0\t10\t10\t0.6\nbroken line\n05_iconic_l\t10\t20\t10\t0.5\n");
  WriteFileAtomic((root / "sem" / "9_ghost_0_1_1.txt"), "01_beat_align\t0\t1\t1\t0.1\n");

  const auto data = LoadBeat2Dataset(root.string(), {.split = {.train_percent = 100}});
  std::vector<std::string> kinds;
  for (const auto& i : data.issues)
    kinds.push_back(i.kind + "@" + fs::path(i.file).filename().string() + ":" + std::to_string(i.line));
  ASSERT_EQ(data.issues.size(), 3u) << ::testing::PrintToString(kinds);
  EXPECT_EQ(kinds[0], "missing_sem@2_scott_0_3_3.TextGrid:0");
  EXPECT_EQ(kinds[1], "missing_textgrid@9_ghost_0_1_1.txt:0");
  EXPECT_EQ(kinds[2], "sem_line@2_scott_0_2_2.txt:2");
  EXPECT_EQ(data.test.size(), 0u);
  EXPECT_EQ(data.train_stats.recordings, 2);
  // every word of the word tier is kept (199 in 2_scott_0_1_1), each sentence's text re-splits into its labels
  int words_first = 0;
  bool relaxing_positive = false, monday_positive = false, first_negative = true;
  for (const auto& s : data.train) {
    EXPECT_EQ(text::SplitWords(s.text).size(), s.intensity.size());
    EXPECT_LE(s.words.size(), 40u);
    EXPECT_EQ(s.emotion, Emotion::kNeutral);
    if (s.recording != "2_scott_0_1_1") continue;
    words_first += static_cast<int>(s.words.size());
    for (size_t i = 0; i < s.words.size(); ++i) {
      if (s.words[i] == "relaxing") relaxing_positive = s.placement(i);
      if (s.words[i] == "monday") monday_positive = s.placement(i);
      if (s.words[i] == "first" && s.placement(i)) first_negative = false;
    }
  }
  EXPECT_EQ(words_first, 199);
  EXPECT_TRUE(relaxing_positive);
  EXPECT_TRUE(monday_positive);
  EXPECT_TRUE(first_negative);
  // 2_scott_0_2_2 is iconic_m (0.6, positive) for its first 10 s and iconic_l (0.5, negative) after
  EXPECT_GT(data.train_stats.sentences, 10);
  fs::remove_all(root);
}

TEST(LoadBeat2DatasetTest, MissingFoldersAreAnError) {
  const fs::path root = FreshDir("empty");
  try {
    LoadBeat2Dataset(root.string());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "beat2.root");
  }
  fs::remove_all(root);
}

// Issue 10: sem files with CR-only line endings read as one segment per file (49 positives became 1).
TEST(SemTest, CarriageReturnOnlyLineEndsAreLines) {
  const std::string lf = "beat\t0.5\t1.0\t0.5\t0.8\tbig\nbeat\t2.0\t2.5\t0.5\t0.9\nbeat\t3.0\t3.2\t0.2\t0.7\n";
  for (const std::string& ending : {std::string("\n"), std::string("\r\n"), std::string("\r")}) {
    std::string text;
    for (char c : lf) text += c == '\n' ? ending : std::string(1, c);
    std::vector<DataIssue> issues;
    const auto segments = ParseSem(text, "s.txt", issues);
    EXPECT_TRUE(issues.empty()) << ending.size();
    ASSERT_EQ(segments.size(), 3u) << "ending of " << ending.size() << " bytes";
    EXPECT_EQ(segments[1].line, 2);
    EXPECT_DOUBLE_EQ(segments[2].start_s, 3.0);
    EXPECT_EQ(segments[0].keywords, "big");
  }
  std::vector<DataIssue> issues;
  ParseSem("beat\t-1\t1.0\t2\t0.8\rbeat\t0\t1e6\t1e6\t0.8\r", "s.txt", issues);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].Format(), "s.txt:1: sem_line: times -1..1.0 are outside [0, 86400] s");
  EXPECT_EQ(issues[1].Format(), "s.txt:2: sem_line: times 0..1e6 are outside [0, 86400] s");
}

}  // namespace
}  // namespace gesture::train
