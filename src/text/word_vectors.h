// Word vectors: an immutable table word -> float[dim], its loaders and the missing-word policy.
//
// Usage:
//   auto vectors = gesture::text::LoadWordVectors("models/cache/glove-6b-100d.bin", WordVectorFormat::kCache);
//   std::vector<float> e_w(vectors.dim());
//   auto how = gesture::text::EmbedWord(vectors, "don't", e_w);   // kComposed: mean of "do" and "not"
//   gesture::text::AverageWithEmotion(e_w, e_emo, e_n);           // e_n = (e_w + e_emo) / 2, the paper's term
//
// Formats (docs/embeddings.md): word2vec binary ("count dim\n" then per word "word " + dim LE float32),
// GloVe text (one "word v1 .. vdim" per line) and word2vec text (the same with a "count dim" first line),
// and this project's compact cache GWVC (sorted words + float32 matrix, loads without parsing: the file is
// memory-mapped and only the word table is read at load, so start-up does not depend on the vocabulary size).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gesture::text {

class WordVectors {
 public:
  WordVectors() = default;
  // `values` holds words.size() * dim floats, row i for words[i]. Order does not matter; when a word repeats
  // the first occurrence wins (word2vec files list frequent words first). Throws Error "embeddings.shape".
  WordVectors(int dim, std::vector<std::string> words, std::vector<float> values);

  int dim() const { return dim_; }
  size_t size() const { return count_; }
  // The vector of exactly this word (no normalization), or nullptr.
  const float* Find(std::string_view word) const;
  // Words are kept in bytewise ascending order.
  std::string_view word(size_t i) const { return blob_.substr(offsets_[i], offsets_[i + 1] - offsets_[i]); }
  const float* vector(size_t i) const { return values_ + i * static_cast<size_t>(dim_); }

 private:
  friend WordVectors LoadVectorCache(const std::string& path);
  friend WordVectors ParseVectorCache(std::string_view bytes, const std::string& path);
  friend void SaveVectorCache(const WordVectors& vectors, const std::string& path);
  // The table is immutable, so copies share one storage: vectors built in memory, or (LoadVectorCache) a
  // read-only mapping of the GWVC file, whose pages are read only when a word's vector is first used.
  std::shared_ptr<const void> storage_;
  int dim_ = 0;
  size_t count_ = 0;
  const uint32_t* offsets_ = nullptr;  // count_+1 byte offsets into blob_
  std::string_view blob_;
  const float* values_ = nullptr;  // count_ x dim_
};

enum class WordVectorFormat {
  kCache,           // GWVC, this project's binary cache (gesture embeddings convert)
  kWord2VecBinary,  // word2vec C tool's .bin
  kText,            // GloVe .txt or word2vec text (header line detected)
};

// Parses "gwvc", "word2vec-binary", "text" (config values). Throws Error "embeddings.format".
WordVectorFormat ParseWordVectorFormat(std::string_view name);

// Loaders. Errors: "io.read" (cannot open), "embeddings.parse" (malformed, with line or byte offset),
// "embeddings.shape" (inconsistent dimensions), "embeddings.cache" (bad GWVC magic/version/size).
WordVectors LoadWordVectors(const std::string& path, WordVectorFormat format);
WordVectors LoadWord2VecBinary(const std::string& path);
WordVectors LoadTextVectors(const std::string& path);
WordVectors LoadVectorCache(const std::string& path);
// The same for a whole GWVC file already in memory (tests, fuzzing); `path` only names it in errors.
WordVectors ParseVectorCache(std::string_view bytes, const std::string& path);
// Writes GWVC atomically.
void SaveVectorCache(const WordVectors& vectors, const std::string& path);

// How EmbedWord found a vector. kFolded: only after Unicode folding (NFC + case folding, then without accents).
enum class WordLookup { kExact, kComposed, kMissing, kFolded };

// The missing-word policy (docs/embeddings.md), for a normalized word (lowercase, ' apostrophes):
//  1. the word itself;
//  2. an alias for the function words the GloVe package lacks: "a" -> "an", "i" -> "me";
//  3. contractions: stem + expansion averaged ("don't" -> do, not; "can't" -> can, not; "won't" -> will, not;
//     "'re" are, "'ll" will, "'ve" have, "'d" would, "'m" am); "'s" and a bare trailing "'" -> the stem alone;
//  4. hyphenated or apostrophe compounds: mean of the parts that are found ("well-known" -> well, known);
//  5. steps 1-4 again for the word's Unicode forms (word_fold.h): NFC + lowercase, then NFC + full case folding
//     (so "CAFÉ" and the decomposed "Cafe\u0301" become "café", "Straße" stays "straße" before "strasse"), then
//     the same without accents ("cafe"): accents are tried as written first. A vector found this way is kFolded;
//  6. otherwise zeros (kMissing).
// `out` must have vectors.dim() elements.
WordLookup EmbedWord(const WordVectors& vectors, std::string_view normalized, std::span<float> out);

// The paper's emotion term: e_n = (e_w + e_emo) / 2, element by element (all spans of equal size).
void AverageWithEmotion(std::span<const float> e_w, std::span<const float> e_emo, std::span<float> e_n);

}  // namespace gesture::text
