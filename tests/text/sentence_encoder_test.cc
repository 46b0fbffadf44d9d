#include "text/sentence_encoder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "test_util.h"

namespace gesture::text {
namespace {

using testing::TempDir;
using testing::WriteBytes;

std::shared_ptr<const WordVectors> SmallVectors() {
  return std::make_shared<const WordVectors>(
      3, std::vector<std::string>{"the", "ball", "was", "huge", "tiny"},
      std::vector<float>{0.1f, 0.2f, 0.3f, 1.0f, -1.0f, 0.5f, 0.0f, 0.3f, 0.1f, 2.0f, 1.0f, -0.5f, -2.0f, -1.0f, 0.5f});
}

double Norm(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += double(x) * x;
  return std::sqrt(s);
}

TEST(ProjectedEncoderTest, DeterministicUnitNormAndInsensitiveToCaseAndPunctuation) {
  ProjectedWordVectorEncoder encoder(SmallVectors());
  EXPECT_EQ(encoder.dim(), 384);
  std::vector<float> a(384), b(384), c(384);
  encoder.Encode("The ball was huge", a);
  encoder.Encode("the BALL, was... huge!", b);
  encoder.Encode("The ball was tiny", c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NEAR(Norm(a), 1.0, 1e-5);
  ProjectedWordVectorEncoder again(SmallVectors());
  EXPECT_EQ(encoder.projection(), again.projection());
  // The projection is part of the format: SplitMix64 from the default seed, 24-bit uniforms scaled to
  // +-sqrt(3 / 6). Pinned so a change is noticed.
  const float bound = std::sqrt(3.0f / 6.0f);
  for (float r : encoder.projection()) ASSERT_LE(std::fabs(r), bound);
  EXPECT_FLOAT_EQ(encoder.projection()[0] / bound, 0.13959133625030518f);
}

TEST(ProjectedEncoderTest, MatchesTheDocumentedFormula) {
  auto vectors = SmallVectors();
  ProjectedWordVectorEncoder encoder(vectors, {.dim = 5, .seed = 42});
  std::vector<float> got(5);
  encoder.Encode("ball zzz huge", got);  // zzz is missing and skipped
  const float* ball = vectors->Find("ball");
  const float* huge = vectors->Find("huge");
  std::vector<double> f(6);
  for (int k = 0; k < 3; ++k) {
    f[static_cast<size_t>(k)] = (ball[k] + huge[k]) / 2.0;
    f[static_cast<size_t>(3 + k)] = std::max(ball[k], huge[k]);
  }
  std::vector<double> h(5);
  double norm = 0;
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 6; ++k)
      h[static_cast<size_t>(i)] += encoder.projection()[static_cast<size_t>(i * 6 + k)] * f[static_cast<size_t>(k)];
    norm += h[static_cast<size_t>(i)] * h[static_cast<size_t>(i)];
  }
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(got[static_cast<size_t>(i)], h[static_cast<size_t>(i)] / std::sqrt(norm), 1e-6);
}

TEST(ProjectedEncoderTest, NoKnownWordGivesZeros) {
  ProjectedWordVectorEncoder encoder(SmallVectors(), {.dim = 4});
  std::vector<float> out(4, 1.0f);
  encoder.Encode("zzz qqq", out);
  EXPECT_EQ(out, (std::vector<float>(4, 0.0f)));
}

TEST(PrecomputedEncoderTest, LooksUpByNormalizedWords) {
  const std::string path = TempDir() + "/s.jsonl";
  WriteBytes(path,
             "{\"text\": \"The ball was huge!\", \"embedding\": [1, 2, 3]}\n\n"
             "{\"text\": \"Hello\", \"embedding\": [0.5, -1, 0]}\n");
  PrecomputedSentenceEncoder encoder(path);
  EXPECT_EQ(encoder.dim(), 3);
  EXPECT_EQ(encoder.size(), 2u);
  std::vector<float> out(3);
  encoder.Encode("the ball  WAS huge", out);
  EXPECT_EQ(out, (std::vector<float>{1, 2, 3}));
  try {
    encoder.Encode("something else", out);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "embeddings.sentence_missing");
  }
}

TEST(PrecomputedEncoderTest, MalformedFiles) {
  const std::string dir = TempDir();
  auto error_of = [&](const std::string& contents) -> std::pair<std::string, int> {
    WriteBytes(dir + "/bad.jsonl", contents);
    try {
      PrecomputedSentenceEncoder encoder(dir + "/bad.jsonl");
    } catch (const Error& e) {
      return {e.id(), e.where().line};
    }
    return {"(no error)", 0};
  };
  EXPECT_EQ(error_of("{\"text\": \"a\", \"embedding\": [1, 2]}\nnot json\n"),
            (std::pair<std::string, int>{"embeddings.sentence_file", 2}));
  EXPECT_EQ(error_of("{\"text\": \"a\", \"embedding\": [1, 2]}\n{\"text\": \"b\", \"embedding\": [1]}\n"),
            (std::pair<std::string, int>{"embeddings.sentence_file", 2}));
  EXPECT_EQ(error_of("{\"text\": \"a\", \"embedding\": [1, 2]}\n{\"text\": \"A!\", \"embedding\": [1, 3]}\n"),
            (std::pair<std::string, int>{"embeddings.sentence_file", 2}));
  EXPECT_EQ(error_of(""), (std::pair<std::string, int>{"embeddings.sentence_file", 0}));
  // stored as floats: 1e300 would have become inf (found by reading the fuzz target's findings)
  EXPECT_EQ(error_of("{\"text\": \"a\", \"embedding\": [1, 2]}\n{\"text\": \"b\", \"embedding\": [1e300, 1]}\n"),
            (std::pair<std::string, int>{"embeddings.sentence_file", 2}));
  EXPECT_EQ(error_of("{\"text\": \"a\", \"embedding\": [1, 2], \"text\": \"b\"}\n"),
            (std::pair<std::string, int>{"embeddings.sentence_file", 1}));
}

}  // namespace
}  // namespace gesture::text
