// Sentence embeddings h_s: the interface and its two providers.
//
// Usage:
//   auto vectors = std::make_shared<const WordVectors>(LoadVectorCache(path));
//   ProjectedWordVectorEncoder encoder(vectors);          // offline default, 384-d, no downloaded weights
//   std::vector<float> h_s(encoder.dim());
//   encoder.Encode("The ball was huge.", h_s);
//   PrecomputedSentenceEncoder sbert("my_sbert.jsonl");   // vectors computed elsewhere (e.g. all-MiniLM-L6-v2)
//
// ProjectedWordVectorEncoder (docs/embeddings.md): f = [mean; max] of the word vectors of the sentence's words
// found by EmbedWord (missing words skipped; no word found -> f = 0), then h = R f with a fixed pseudo-random
// matrix R [dim x 2*word_dim], R_ij uniform in [-sqrt(3/(2*word_dim)), +sqrt(3/(2*word_dim))] drawn from
// SplitMix64(seed) in row-major order (bit-exact on every platform), then h / ||h|| (like SBERT's normalized
// output; h = 0 stays 0).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "text/word_vectors.h"

namespace gesture::text {

class SentenceEncoder {
 public:
  virtual ~SentenceEncoder() = default;
  virtual int dim() const = 0;
  // Writes dim() numbers for the sentence text (a chunk from SplitSentences). Throws gesture::Error.
  virtual void Encode(std::string_view sentence, std::span<float> out) const = 0;
};

struct ProjectedEncoderParams {
  int dim = 384;                       // the paper's SBERT size
  uint64_t seed = 0x5EED5E27E7CE5ULL;  // fixed: changing it changes every embedding
};

class ProjectedWordVectorEncoder : public SentenceEncoder {
 public:
  explicit ProjectedWordVectorEncoder(std::shared_ptr<const WordVectors> vectors, ProjectedEncoderParams params = {});
  int dim() const override { return params_.dim; }
  void Encode(std::string_view sentence, std::span<float> out) const override;
  // The projection matrix, row-major [dim x 2*word_dim] (exposed for tests and docs).
  const std::vector<float>& projection() const { return projection_; }

 private:
  std::shared_ptr<const WordVectors> vectors_;
  ProjectedEncoderParams params_;
  std::vector<float> projection_;
};

// Sentence vectors computed elsewhere, from a JSON Lines file: one {"text": "...", "embedding": [d floats]} per
// line. Lookup key: the normalized words of the text joined by single spaces (so case and punctuation do not
// matter). Errors: "embeddings.sentence_file" (malformed line, with line number; unequal sizes; duplicates
// with different vectors), "embeddings.sentence_missing" (Encode of a sentence the file lacks).
class PrecomputedSentenceEncoder : public SentenceEncoder {
 public:
  explicit PrecomputedSentenceEncoder(const std::string& jsonl_path);
  int dim() const override { return dim_; }
  void Encode(std::string_view sentence, std::span<float> out) const override;
  size_t size() const { return table_.size(); }

  static std::string Key(std::string_view sentence);

 private:
  std::string path_;
  int dim_ = 0;
  std::unordered_map<std::string, std::vector<float>> table_;
};

}  // namespace gesture::text
