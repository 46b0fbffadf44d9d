// Model inputs for dataset sentences, computed by the predictor's own predictor::InputEncoder, so training sees
// exactly the inputs inference computes: h_s = the configured sentence encoder on the sentence text,
// e_n = (e_w + e_emo) / 2 with text::EmbedWord for e_w and the emotion's name for e_emo.
//
// Usage:
//   gesture::train::FeatureExtractor features(config, model_dir);        // loads the configured providers
//   gesture::train::SentenceFeatures f = features.Encode(sentence);     // f.sentence [384], f.words [n x 100]
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "predictor/config.h"
#include "predictor/input_encoder.h"
#include "text/sentence_encoder.h"
#include "text/word_vectors.h"
#include "train/beat2.h"

namespace gesture::train {

struct SentenceFeatures {
  std::vector<float> sentence;  // [sentence_dim]
  std::vector<float> words;     // [num_words x word_dim], row-major
  int num_words = 0;
};

class FeatureExtractor {
 public:
  // Loads the providers named by `config` (paths resolved like the predictor: model directory, then DataRoot()).
  // Errors: "embeddings.missing" when the word vector file does not exist, "model.config" on dimension mismatch.
  FeatureExtractor(const predictor::ModelConfig& config, const std::string& model_directory);
  // Uses the given providers (tests).
  FeatureExtractor(const predictor::ArchitectureConfig& arch, std::shared_ptr<const text::WordVectors> vectors,
                   std::shared_ptr<const text::SentenceEncoder> encoder);

  SentenceFeatures Encode(const Sentence& sentence) const;
  const text::WordVectors& vectors() const { return inputs_.vectors(); }

 private:
  predictor::ArchitectureConfig arch_;
  predictor::InputEncoder inputs_;
};

// How inference must cut sentences to match data cut with `params` (ModelConfig::sentences, which the trainer
// writes into config.json).
predictor::SentenceSplitConfig SentenceSplitOf(const SentenceParams& params);

}  // namespace gesture::train
