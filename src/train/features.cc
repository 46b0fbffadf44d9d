#include "train/features.h"

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "predictor/predictor.h"
#include "text/words.h"

namespace gesture::train {

FeatureExtractor::FeatureExtractor(const predictor::ModelConfig& config, const std::string& model_directory)
    : arch_(config.architecture) {
  const std::string path = predictor::ResolveModelPath(model_directory, config.word_embeddings.path);
  if (!std::filesystem::exists(path))
    throw Error("embeddings.missing",
                "word vectors not found at " + path + "; create the default GloVe cache with ./setup.sh build",
                {.file = model_directory + "/config.json", .field = "embeddings.word.path"});
  vectors_ = std::make_shared<const text::WordVectors>(
      text::LoadWordVectors(path, text::ParseWordVectorFormat(config.word_embeddings.format)));
  if (config.sentence_embeddings.type == "precomputed") {
    encoder_ = std::make_shared<const text::PrecomputedSentenceEncoder>(
        predictor::ResolveModelPath(model_directory, config.sentence_embeddings.path));
  } else {
    encoder_ = std::make_shared<const text::ProjectedWordVectorEncoder>(
        vectors_, text::ProjectedEncoderParams{.dim = arch_.sentence_dim, .seed = config.sentence_embeddings.seed});
  }
  Init();
}

FeatureExtractor::FeatureExtractor(const predictor::ArchitectureConfig& arch,
                                   std::shared_ptr<const text::WordVectors> vectors,
                                   std::shared_ptr<const text::SentenceEncoder> encoder)
    : arch_(arch), vectors_(std::move(vectors)), encoder_(std::move(encoder)) {
  Init();
}

void FeatureExtractor::Init() {
  if (vectors_->dim() != arch_.word_dim)
    throw Error("model.config", "word vectors have " + std::to_string(vectors_->dim()) +
                                    " dimensions, architecture.word_dim is " + std::to_string(arch_.word_dim),
                {.field = "architecture.word_dim"});
  if (encoder_->dim() != arch_.sentence_dim)
    throw Error("model.config", "sentence embeddings have " + std::to_string(encoder_->dim()) +
                                    " dimensions, architecture.sentence_dim is " + std::to_string(arch_.sentence_dim),
                {.field = "architecture.sentence_dim"});
  for (Emotion e : kAllEmotions) {
    std::vector<float> v(static_cast<size_t>(arch_.word_dim));
    if (text::EmbedWord(*vectors_, EmotionName(e), v) == text::WordLookup::kMissing)
      throw Error("embeddings.emotion_missing",
                  "the word vectors have no vector for the emotion label '" + std::string(EmotionName(e)) + "'");
    emotion_vectors_.push_back(std::move(v));
  }
}

SentenceFeatures FeatureExtractor::Encode(const Sentence& s) const {
  SentenceFeatures f;
  const size_t dim = static_cast<size_t>(arch_.word_dim);
  f.sentence.resize(static_cast<size_t>(arch_.sentence_dim));
  encoder_->Encode(s.text, f.sentence);
  const auto words = text::SplitWords(s.text);
  if (words.size() != s.intensity.size())
    throw Error("train.words", "sentence '" + s.text + "' of " + s.recording + " splits into " +
                                   std::to_string(words.size()) + " words but has " +
                                   std::to_string(s.intensity.size()) + " labels");
  f.num_words = static_cast<int>(words.size());
  f.words.resize(words.size() * dim);
  const auto& e_emo = emotion_vectors_[static_cast<size_t>(
      std::find(kAllEmotions.begin(), kAllEmotions.end(), s.emotion) - kAllEmotions.begin())];
  std::vector<float> e_w(dim);
  for (size_t k = 0; k < words.size(); ++k) {
    text::EmbedWord(*vectors_, words[k].normalized, e_w);
    text::AverageWithEmotion(e_w, e_emo, std::span<float>(f.words.data() + k * dim, dim));
  }
  return f;
}

}  // namespace gesture::train
