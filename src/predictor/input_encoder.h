// The model inputs of the Perceiver predictor, computed one way for inference and training:
// h_s = the configured sentence encoder on the sentence's text, e_n = (e_w + e_emo) / 2 for every word, with
// text::EmbedWord for e_w and the emotion's label word for e_emo (the paper's emotion term).
//
//   InputEncoder inputs(config, model_dir);                              // loads the configured providers
//   inputs.Encode(sentence_text, words, Emotion::kJoy, h_s, e_n_rows);   // h_s [sentence_dim], e_n [n x word_dim]
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/emotion.h"
#include "predictor/config.h"
#include "text/sentence_encoder.h"
#include "text/word_vectors.h"
#include "text/words.h"

namespace gesture::predictor {

class InputEncoder {
 public:
  // Loads the providers named by `config` (paths resolved with ResolveModelPath), unless given. Errors:
  // "embeddings.missing" (the word vector file does not exist; the message says how to create it), "model.config"
  // (a provider's dimension differs from the architecture's), "embeddings.emotion_missing" (no vector for an
  // emotion's label word); all name <model_directory>/config.json.
  InputEncoder(const ModelConfig& config, const std::string& model_directory,
               std::shared_ptr<const text::WordVectors> word_vectors = nullptr,
               std::shared_ptr<const text::SentenceEncoder> sentence_encoder = nullptr);

  const text::WordVectors& vectors() const { return *vectors_; }
  int word_dim() const { return arch_.word_dim; }
  int sentence_dim() const { return arch_.sentence_dim; }

  // Fills h_s (sentence_dim) and e_n (words.size() x word_dim, row-major). No allocation.
  void Encode(std::string_view sentence_text, std::span<const text::TextWord> words, Emotion emotion,
              std::span<float> h_s, std::span<float> e_n) const;

 private:
  ArchitectureConfig arch_;
  std::shared_ptr<const text::WordVectors> vectors_;
  std::shared_ptr<const text::SentenceEncoder> encoder_;
  std::vector<std::vector<float>> emotion_vectors_;  // in kAllEmotions order
  mutable std::vector<float> word_;                  // e_w scratch
};

}  // namespace gesture::predictor
