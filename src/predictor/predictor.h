// Module predictor: the Perceiver engine, model directories, input encoding, the lexical baseline, prediction.json.
// The predictor interface every caller uses, and its two implementations.
//
// Usage:
//   auto predictor = gesture::predictor::LoadPredictor("");  // default: shipped trained model, else baseline
//   for (const gesture::WordPrediction& p : predictor->Predict("The ball was huge!", gesture::Emotion::kJoy))
//     ...;  // one entry per word of text::SplitWords(text), in order, word_index = position
//
// "baseline" selects the lexical baseline (lexical_baseline.h); a directory selects a Perceiver model directory
// (config.json + model.safetensors) whose config names its embedding providers (docs/predictor.md).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/emotion.h"
#include "core/types.h"
#include "predictor/model_io.h"
#include "text/sentence_encoder.h"
#include "text/sentences.h"
#include "text/word_vectors.h"

namespace gesture::predictor {

class Predictor {
 public:
  virtual ~Predictor() = default;
  // "lexical-baseline" or "perceiver <directory>" (for logs and JSON output).
  virtual std::string name() const = 0;
  // Whether the predictions come from trained weights or documented rules (false: an untrained test model).
  virtual bool meaningful() const = 0;
  // The probability threshold behind `placement` (a model's config.json "placement_threshold"); none when
  // placement follows rules of its own (the lexical baseline).
  virtual std::optional<double> placement_threshold() const { return std::nullopt; }
  // One prediction per word of text::SplitWords(text). `timings`, when given, are the words' times (one per
  // word, as speech::Utterance and speech::TimedText hold them): pauses then end sentences as in training
  // (text::SplitSentences). Not thread-safe (uses an internal workspace).
  virtual std::vector<WordPrediction> Predict(std::string_view text, Emotion emotion,
                                              std::span<const WordTiming> timings = {}) = 0;
};

struct PerceiverPredictorOptions {
  // Replace the providers named by the config (tests, callers that already hold the vectors).
  std::shared_ptr<const text::WordVectors> word_vectors;
  std::shared_ptr<const text::SentenceEncoder> sentence_encoder;
};

// Errors: those of LoadModelDirectory; "embeddings.missing" when the configured word vector file does not exist
// (the message says how to create it); "model.config" when a provider's dimension differs from the
// architecture's input dims; "embeddings.emotion_missing" when the vectors lack an emotion's label word.
std::unique_ptr<Predictor> MakePerceiverPredictor(LoadedModel model, PerceiverPredictorOptions options = {});
std::unique_ptr<Predictor> LoadPerceiverPredictor(const std::string& directory, PerceiverPredictorOptions options = {});

// "baseline" (or "lexical") -> the lexical baseline; "" -> DefaultModelSpec(); anything else -> a model directory.
std::unique_ptr<Predictor> LoadPredictor(const std::string& spec);

// The predictor `render` and `predict` use when given none: the "predictor" of DataPath("models/default.json")
// ("baseline", or a model directory relative to DataRoot()), chosen on the project's most honest held-out
// evaluation and recorded there with its evidence (models/README.md, "Which predictor is the default").
// Without that file: DataPath("models/predictor") when it holds a trained model, else "baseline".
// Throws Error "model.default" (file, field) for a malformed file or one naming a missing or untrained model.
std::string DefaultModelSpec();
// The same for a given default file (tests).
std::string DefaultModelSpecFrom(const std::string& default_file);

// Resolves a path from a model config: absolute as is; relative to the model directory if that exists; else
// relative to DataRoot().
std::string ResolveModelPath(const std::string& model_directory, const std::string& path);

}  // namespace gesture::predictor
