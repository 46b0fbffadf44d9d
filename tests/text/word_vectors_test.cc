#include "text/word_vectors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "core/error.h"
#include "core/file_util.h"
#include "test_util.h"

namespace gesture::text {
namespace {

using testing::TempDir;
using testing::WriteBytes;

std::string FloatBytes(std::initializer_list<float> values) {
  std::string out;
  for (float v : values) out.append(reinterpret_cast<const char*>(&v), 4);
  return out;
}

std::string ErrorId(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.id();
  }
  return "(no error)";
}

void ExpectVector(const WordVectors& v, const std::string& word, std::vector<float> expected) {
  const float* got = v.Find(word);
  ASSERT_NE(got, nullptr) << word;
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_FLOAT_EQ(got[k], expected[k]) << word << "[" << k << "]";
}

TEST(WordVectorsTest, SortsAndKeepsFirstDuplicate) {
  WordVectors v(2, {"zeta", "alpha", "zeta"}, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(v.size(), 2u);
  EXPECT_EQ(v.word(0), "alpha");
  ExpectVector(v, "zeta", {1, 2});
  ExpectVector(v, "alpha", {3, 4});
  EXPECT_EQ(v.Find("beta"), nullptr);
  EXPECT_EQ(ErrorId([] { WordVectors(3, {"a"}, {1, 2}); }), "embeddings.shape");
}

TEST(WordVectorsTest, Word2VecBinary) {
  const std::string dir = TempDir();
  const std::string bytes = "3 2\ncat " + FloatBytes({0.5f, -1.0f}) + "\ndog " + FloatBytes({2.0f, 3.0f}) + "\nn't " +
                            FloatBytes({-0.25f, 1e-3f}) + "\n";
  WriteBytes(dir + "/v.bin", bytes);
  const auto v = LoadWord2VecBinary(dir + "/v.bin");
  EXPECT_EQ(v.dim(), 2);
  EXPECT_EQ(v.size(), 3u);
  ExpectVector(v, "cat", {0.5f, -1.0f});
  ExpectVector(v, "dog", {2.0f, 3.0f});
  ExpectVector(v, "n't", {-0.25f, 1e-3f});
  WriteBytes(dir + "/short.bin", bytes.substr(0, bytes.size() - 6));
  EXPECT_EQ(ErrorId([&] { LoadWord2VecBinary(dir + "/short.bin"); }), "embeddings.parse");
  WriteBytes(dir + "/header.bin", "x y\n");
  EXPECT_EQ(ErrorId([&] { LoadWord2VecBinary(dir + "/header.bin"); }), "embeddings.parse");
  EXPECT_EQ(ErrorId([&] { LoadWord2VecBinary(dir + "/absent.bin"); }), "io.read");
}

TEST(WordVectorsTest, GloveAndWord2VecText) {
  const std::string dir = TempDir();
  WriteBytes(dir + "/glove.txt", "the 0.1 0.2 -0.3\nball 1 2 3\n\n");
  auto v = LoadTextVectors(dir + "/glove.txt");
  EXPECT_EQ(v.dim(), 3);
  ExpectVector(v, "the", {0.1f, 0.2f, -0.3f});
  ExpectVector(v, "ball", {1, 2, 3});
  WriteBytes(dir + "/w2v.txt", "2 3\nthe 0.1 0.2 -0.3\n123 4 5 6\n");
  v = LoadTextVectors(dir + "/w2v.txt");
  EXPECT_EQ(v.size(), 2u);
  ExpectVector(v, "123", {4, 5, 6});
  WriteBytes(dir + "/bad.txt", "the 0.1 0.2 -0.3\nball 1 2\n");
  try {
    LoadTextVectors(dir + "/bad.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "embeddings.shape");
    EXPECT_EQ(e.where().line, 2);
  }
  WriteBytes(dir + "/nan.txt", "the 0.1 x 3\n");
  EXPECT_EQ(ErrorId([&] { LoadTextVectors(dir + "/nan.txt"); }), "embeddings.parse");
}

TEST(WordVectorsTest, CacheRoundTripAndCorruption) {
  const std::string dir = TempDir();
  WordVectors v(3, {"ball", "the", "don"}, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  SaveVectorCache(v, dir + "/c.bin");
  const auto back = LoadVectorCache(dir + "/c.bin");
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.word(i), v.word(i));
    EXPECT_EQ(std::memcmp(back.vector(i), v.vector(i), 12), 0);
  }
  EXPECT_EQ(LoadWordVectors(dir + "/c.bin", ParseWordVectorFormat("gwvc")).size(), 3u);
  std::string bytes = gesture::ReadFile(dir + "/c.bin");
  WriteBytes(dir + "/magic.bin", "XWVC" + bytes.substr(4));
  EXPECT_EQ(ErrorId([&] { LoadVectorCache(dir + "/magic.bin"); }), "embeddings.cache");
  WriteBytes(dir + "/trunc.bin", bytes.substr(0, bytes.size() - 4));
  EXPECT_EQ(ErrorId([&] { LoadVectorCache(dir + "/trunc.bin"); }), "embeddings.cache");
  std::string unsorted = bytes;
  const size_t blob = 24 + 4 * 4;
  unsorted[blob] = 'z';  // "ball" -> "zall" sorts after "don"
  WriteBytes(dir + "/unsorted.bin", unsorted);
  EXPECT_EQ(ErrorId([&] { LoadVectorCache(dir + "/unsorted.bin"); }), "embeddings.cache");
  EXPECT_EQ(ErrorId([] { ParseWordVectorFormat("fasttext"); }), "embeddings.format");
}

// A GWVC header followed by its tables, laid out as docs/embeddings.md says (no size checks: tests corrupt it).
std::string CacheBytes(uint32_t dim, const std::vector<uint32_t>& offsets, const std::string& blob, size_t floats) {
  std::string out = "GWVC";
  const uint32_t version = 1, count = static_cast<uint32_t>(offsets.size() - 1);
  const uint64_t blob_bytes = blob.size();
  out.append(reinterpret_cast<const char*>(&version), 4).append(reinterpret_cast<const char*>(&dim), 4);
  out.append(reinterpret_cast<const char*>(&count), 4).append(reinterpret_cast<const char*>(&blob_bytes), 8);
  for (uint32_t o : offsets) out.append(reinterpret_cast<const char*>(&o), 4);
  out += blob;
  while (out.size() % 4 != 0) out += '\0';
  return out + std::string(floats * 4, '\0');
}

// Both cases were found by tests/fuzz/vector_cache_fuzz.cc (docs/reliability.md).
TEST(WordVectorsTest, CacheFromBytesRejectsFuzzFindings) {
  // Sanity: the helper's layout is one ParseVectorCache reads, in memory as from a file.
  const auto ok = ParseVectorCache(CacheBytes(2, {0, 4, 7}, "ballthe", 4), "ok.bin");
  EXPECT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok.word(1), "the");
  // An offset past the blob that later offsets come back from is a decreasing offset, caught before any word
  // compare could throw std::out_of_range.
  const std::string past = CacheBytes(2, {0, 517, 600, 7}, "ballthe", 6);
  EXPECT_EQ(ErrorId([&] { ParseVectorCache(past, "past.bin"); }), "embeddings.cache");
  const std::string dir = TempDir();
  WriteBytes(dir + "/past.bin", past);
  try {
    LoadVectorCache(dir + "/past.bin");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("word offsets decrease at entry 3"), std::string::npos) << e.what();
  }
  // A cache without words may not claim a dimension its users then allocate (here 1.34e9 floats).
  const std::string huge_dim = CacheBytes(0x50000007u, {0}, "", 0);
  try {
    ParseVectorCache(huge_dim, "huge.bin");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "embeddings.cache");
    EXPECT_NE(e.message().find("dimension 1342177287 outside 1..65536"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ErrorId([&] { ParseVectorCache(CacheBytes(65536, {0}, "", 0), "max.bin"); }), "(no error)");
  EXPECT_EQ(ErrorId([&] { ParseVectorCache("GWVC", "short.bin"); }), "embeddings.cache");
}

TEST(EmbedWordTest, MissingWordPolicy) {
  WordVectors v(2, {"do", "not", "can", "an", "me", "well", "known", "they", "are", "john"},
                {1, 1, 3, 3, 5, 0, 2, 2, 4, 4, 6, 6, 8, 8, 1, 0, 3, 0, 7, 7});
  std::vector<float> out(2);
  EXPECT_EQ(EmbedWord(v, "do", out), WordLookup::kExact);
  EXPECT_EQ(out, (std::vector<float>{1, 1}));
  EXPECT_EQ(EmbedWord(v, "don't", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{2, 2}));  // mean of do and not
  EXPECT_EQ(EmbedWord(v, "can't", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{4, 1.5f}));
  EXPECT_EQ(EmbedWord(v, "a", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{2, 2}));  // alias of "an"
  EXPECT_EQ(EmbedWord(v, "i", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{4, 4}));  // alias of "me"
  EXPECT_EQ(EmbedWord(v, "they're", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{2, 0}));  // mean of they and are
  EXPECT_EQ(EmbedWord(v, "john's", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{7, 7}));  // possessive: the stem
  EXPECT_EQ(EmbedWord(v, "well-known", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{7, 7}));  // mean of well and known
  EXPECT_EQ(EmbedWord(v, "well-zzz", out), WordLookup::kComposed);
  EXPECT_EQ(out, (std::vector<float>{6, 6}));  // only the parts found
  out = {9, 9};
  EXPECT_EQ(EmbedWord(v, "zzz", out), WordLookup::kMissing);
  EXPECT_EQ(out, (std::vector<float>{0, 0}));
}

TEST(EmbedWordTest, EmotionAveragingIsThePapersTerm) {
  const std::vector<float> e_w = {1.0f, -2.0f, 0.25f}, e_emo = {3.0f, 2.0f, -0.75f};
  std::vector<float> e_n(3);
  AverageWithEmotion(e_w, e_emo, e_n);
  EXPECT_EQ(e_n, (std::vector<float>{2.0f, 0.0f, -0.25f}));
  std::vector<float> wrong(2);
  EXPECT_EQ(ErrorId([&] { AverageWithEmotion(e_w, e_emo, wrong); }), "embeddings.shape");
}

}  // namespace
}  // namespace gesture::text

// emo2vec (Xu et al. 2018, the paper's e_w) is distributed as emo2vec.txt: one "word v1 ... v100" line per word,
// the GloVe text layout. tests/data/emo2vec/emo2vec-sample.txt is a 13-word file in that layout (value k of
// word i = round(0.5 sin(7 i + k + 1), 6)); it loads through the text loader, with or without a word2vec
// "count dim" first line, and survives the GWVC conversion (gesture embeddings convert --text).
namespace gesture::text {
namespace {

TEST(WordVectorsTest, Emo2vecTextDistributionLoads) {
  const std::string path = std::string(GESTURE_TEST_DATA) + "/emo2vec/emo2vec-sample.txt";
  const WordVectors vectors = LoadWordVectors(path, WordVectorFormat::kText);
  ASSERT_EQ(vectors.dim(), 100);
  ASSERT_EQ(vectors.size(), 13u);
  const float* joy = vectors.Find("joy");  // word 1
  ASSERT_NE(joy, nullptr);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(joy[k], 0.5 * std::sin(7.0 + k + 1), 1e-6) << k;
  std::vector<float> e(100);
  for (const char* label : {"neutral", "joy", "sadness", "anger", "fear", "surprise", "disgust", "contempt"})
    EXPECT_EQ(EmbedWord(vectors, label, e), WordLookup::kExact) << label;

  const std::string dir = testing::TempDir();
  WriteBytes(dir + "/with-header.txt", "13 100\n" + ReadFile(path));
  const WordVectors headed = LoadTextVectors(dir + "/with-header.txt");
  EXPECT_EQ(headed.size(), 13u);
  EXPECT_EQ(std::vector<float>(headed.Find("headache"), headed.Find("headache") + 100),
            std::vector<float>(vectors.Find("headache"), vectors.Find("headache") + 100));

  SaveVectorCache(vectors, dir + "/emo2vec.bin");
  const WordVectors cached = LoadVectorCache(dir + "/emo2vec.bin");
  EXPECT_EQ(cached.size(), 13u);
  EXPECT_EQ(std::vector<float>(cached.Find("joy"), cached.Find("joy") + 100), std::vector<float>(joy, joy + 100));
}

// Issue 10: the lookup folds Unicode. The word as written first; then NFC + case folding ("Café", "CAFÉ" and the
// decomposed "Cafe\u0301" become "café"); then without accents ("cafe").
TEST(EmbedWordTest, UnicodeFormsOfAWordFindItsVector) {
  const WordVectors with_accent(2, {"café", "cafe", "straße"}, {1, 1, 2, 2, 3, 3});
  std::vector<float> out(2);
  EXPECT_EQ(EmbedWord(with_accent, "café", out), WordLookup::kExact);
  for (const std::string form : {"Café", "CAFÉ", "Cafe\xCC\x81", "cafe\xCC\x81"}) {
    EXPECT_EQ(EmbedWord(with_accent, form, out), WordLookup::kFolded) << form;
    EXPECT_EQ(out[0], 1.0f) << form << " must find café, not cafe";
  }
  EXPECT_EQ(EmbedWord(with_accent, "STRASSE", out), WordLookup::kMissing);  // ASCII: only NormalizeWord lowercases
  EXPECT_EQ(EmbedWord(with_accent, "Straße", out), WordLookup::kFolded);
  EXPECT_EQ(out[0], 3.0f);
  const WordVectors without_accent(2, {"cafe"}, {2, 2});
  for (const std::string form : {"café", "CAFÉ", "Cafe\xCC\x81"}) {
    EXPECT_EQ(EmbedWord(without_accent, form, out), WordLookup::kFolded) << form;
    EXPECT_EQ(out[0], 2.0f);
  }
  EXPECT_EQ(EmbedWord(without_accent, "thé", out), WordLookup::kMissing);
  EXPECT_EQ(out[0], 0.0f);
}

}  // namespace
}  // namespace gesture::text
