#include "text/sentence_encoder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "core/random.h"
#include "text/words.h"

namespace gesture::text {

ProjectedWordVectorEncoder::ProjectedWordVectorEncoder(std::shared_ptr<const WordVectors> vectors,
                                                       ProjectedEncoderParams params)
    : vectors_(std::move(vectors)), params_(params) {
  if (!vectors_ || vectors_->dim() <= 0 || params_.dim <= 0)
    throw Error("embeddings.shape", "sentence encoder needs word vectors and dim > 0");
  const size_t in = 2 * static_cast<size_t>(vectors_->dim());
  const float scale = std::sqrt(3.0f / static_cast<float>(in));  // unit-variance inputs keep unit variance
  projection_.resize(static_cast<size_t>(params_.dim) * in);
  uint64_t state = params_.seed;
  for (float& r : projection_) {
    const float u = static_cast<float>(SplitMix64(state) >> 40) * (1.0f / 16777216.0f);  // [0, 1), 24 bits
    r = (2.0f * u - 1.0f) * scale;
  }
}

void ProjectedWordVectorEncoder::Encode(std::string_view sentence, std::span<float> out) const {
  if (static_cast<int>(out.size()) != params_.dim)
    throw Error("embeddings.shape", "sentence output needs " + std::to_string(params_.dim) + " numbers");
  const size_t d = static_cast<size_t>(vectors_->dim());
  std::vector<float> features(2 * d, 0.0f), word(d);
  std::fill(features.begin() + static_cast<std::ptrdiff_t>(d), features.end(), -std::numeric_limits<float>::infinity());
  int found = 0;
  for (const auto& w : SplitWords(sentence)) {
    if (EmbedWord(*vectors_, w.normalized, word) == WordLookup::kMissing) continue;
    ++found;
    for (size_t k = 0; k < d; ++k) {
      features[k] += word[k];
      features[d + k] = std::max(features[d + k], word[k]);
    }
  }
  if (found == 0) {
    std::fill(out.begin(), out.end(), 0.0f);
    return;
  }
  for (size_t k = 0; k < d; ++k) features[k] /= static_cast<float>(found);
  double norm2 = 0.0;
  for (size_t i = 0; i < out.size(); ++i) {
    const float* row = projection_.data() + i * 2 * d;
    double acc = 0.0;
    for (size_t k = 0; k < 2 * d; ++k) acc += static_cast<double>(row[k]) * features[k];
    out[i] = static_cast<float>(acc);
    norm2 += acc * acc;
  }
  if (norm2 > 0.0) {
    const float inv = static_cast<float>(1.0 / std::sqrt(norm2));
    for (float& x : out) x *= inv;
  }
}

std::string PrecomputedSentenceEncoder::Key(std::string_view sentence) {
  std::string key;
  for (const auto& w : SplitWords(sentence)) {
    if (!key.empty()) key += ' ';
    key += w.normalized;
  }
  return key;
}

PrecomputedSentenceEncoder::PrecomputedSentenceEncoder(const std::string& path) : path_(path) {
  const std::string data = ReadFile(path);
  size_t pos = 0;
  int line_no = 0;
  while (pos < data.size()) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    ++line_no;
    const std::string_view line(data.data() + pos, eol - pos);
    pos = eol + 1;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    nlohmann::json j = ParseJsonLine(std::string(line), path, line_no, "embeddings.sentence_file");
    if (!j.is_object() || !j.contains("text") || !j["text"].is_string() || !j.contains("embedding") ||
        !j["embedding"].is_array() || j["embedding"].empty())
      throw Error("embeddings.sentence_file", "expected {\"text\": string, \"embedding\": [numbers]} on each line",
                  {.file = path, .line = line_no});
    std::vector<float> v;
    for (const auto& x : j["embedding"]) {
      // the values are stored as floats: 1e300 is finite as a double but would become inf
      if (!x.is_number() || !std::isfinite(x.get<double>()) ||
          std::fabs(x.get<double>()) > std::numeric_limits<float>::max())
        throw Error("embeddings.sentence_file", "embedding values must be finite numbers within a float's range",
                    {.file = path, .line = line_no, .field = "embedding"});
      v.push_back(x.get<float>());
    }
    if (dim_ == 0) dim_ = static_cast<int>(v.size());
    if (static_cast<int>(v.size()) != dim_)
      throw Error("embeddings.sentence_file",
                  "embedding has " + std::to_string(v.size()) + " values, earlier lines have " + std::to_string(dim_),
                  {.file = path, .line = line_no, .field = "embedding"});
    auto [it, inserted] = table_.emplace(Key(j["text"].get<std::string>()), v);
    if (!inserted && it->second != v)
      throw Error("embeddings.sentence_file", "the same sentence appears twice with different embeddings",
                  {.file = path, .line = line_no, .field = "text"});
  }
  if (table_.empty()) throw Error("embeddings.sentence_file", "no sentences in file", {.file = path});
}

void PrecomputedSentenceEncoder::Encode(std::string_view sentence, std::span<float> out) const {
  const auto it = table_.find(Key(sentence));
  if (it == table_.end())
    throw Error("embeddings.sentence_missing",
                "no precomputed embedding for sentence \"" + std::string(sentence) + "\" (key: \"" + Key(sentence) +
                    "\"); add a line with this text to the file",
                {.file = path_});
  if (out.size() != it->second.size())
    throw Error("embeddings.shape", "sentence output needs " + std::to_string(it->second.size()) + " numbers");
  std::copy(it->second.begin(), it->second.end(), out.begin());
}

}  // namespace gesture::text
