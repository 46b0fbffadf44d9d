#include "train/features.h"

#include "core/error.h"
#include "text/words.h"

namespace gesture::train {
namespace {

predictor::ModelConfig ConfigWithArchitecture(const predictor::ArchitectureConfig& arch) {
  predictor::ModelConfig config;
  config.architecture = arch;
  return config;
}

}  // namespace

FeatureExtractor::FeatureExtractor(const predictor::ModelConfig& config, const std::string& model_directory)
    : arch_(config.architecture), inputs_(config, model_directory) {}

FeatureExtractor::FeatureExtractor(const predictor::ArchitectureConfig& arch,
                                   std::shared_ptr<const text::WordVectors> vectors,
                                   std::shared_ptr<const text::SentenceEncoder> encoder)
    : arch_(arch), inputs_(ConfigWithArchitecture(arch), "", std::move(vectors), std::move(encoder)) {}

SentenceFeatures FeatureExtractor::Encode(const Sentence& s) const {
  const auto words = text::SplitWords(s.text);
  if (words.size() != s.intensity.size())
    throw Error("train.words", "sentence '" + s.text + "' of " + s.recording + " splits into " +
                                   std::to_string(words.size()) + " words but has " +
                                   std::to_string(s.intensity.size()) + " labels");
  SentenceFeatures f;
  f.num_words = static_cast<int>(words.size());
  f.sentence.resize(static_cast<size_t>(arch_.sentence_dim));
  f.words.resize(words.size() * static_cast<size_t>(arch_.word_dim));
  inputs_.Encode(s.text, words, s.emotion, f.sentence, f.words);
  return f;
}

predictor::SentenceSplitConfig SentenceSplitOf(const SentenceParams& params) {
  return {.max_words = params.max_words, .pause_ms = params.pause_s * 1000.0};
}

}  // namespace gesture::train
