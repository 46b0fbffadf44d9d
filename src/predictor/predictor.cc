#include "predictor/predictor.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "core/paths.h"
#include "predictor/input_encoder.h"
#include "predictor/lexical_baseline.h"
#include "text/words.h"

namespace gesture::predictor {
namespace {

class PerceiverPredictor : public Predictor {
 public:
  PerceiverPredictor(LoadedModel model, PerceiverPredictorOptions options)
      : loaded_(std::move(model)),
        options_(std::move(options)),
        state_(*loaded_.model),
        inputs_encoder_(loaded_.config, loaded_.directory, options_.word_vectors, options_.sentence_encoder) {
    sentence_.resize(static_cast<size_t>(loaded_.config.architecture.sentence_dim));
  }

  std::string name() const override { return "perceiver " + DataRelativePath(loaded_.directory); }
  bool meaningful() const override { return loaded_.config.trained; }
  std::optional<double> placement_threshold() const override { return loaded_.config.placement_threshold; }

  std::vector<WordPrediction> Predict(std::string_view text, Emotion emotion,
                                      std::span<const WordTiming> timings = {}) override {
    const auto& arch = loaded_.config.architecture;
    const auto words = text::SplitWords(text);
    std::vector<WordPrediction> out(words.size());
    const size_t dim = static_cast<size_t>(arch.word_dim);
    const text::SentenceParams split{.max_words = loaded_.config.sentences.max_words,
                                     .pause_ms = loaded_.config.sentences.pause_ms};
    for (const auto& chunk : text::SplitSentences(text, words, split, timings)) {
      inputs_.resize(static_cast<size_t>(chunk.word_count) * dim);
      inputs_encoder_.Encode(
          text.substr(static_cast<size_t>(chunk.char_begin), static_cast<size_t>(chunk.char_end - chunk.char_begin)),
          std::span<const text::TextWord>(words).subspan(static_cast<size_t>(chunk.first_word),
                                                         static_cast<size_t>(chunk.word_count)),
          emotion, sentence_, inputs_);
      placement_.resize(static_cast<size_t>(chunk.word_count));
      intensity_.resize(static_cast<size_t>(chunk.word_count));
      Forward(*loaded_.model, state_, sentence_, inputs_.data(), chunk.word_count, placement_, intensity_);
      for (int k = 0; k < chunk.word_count; ++k) {
        const float values[2] = {placement_[static_cast<size_t>(k)], intensity_[static_cast<size_t>(k)]};
        for (int v = 0; v < 2; ++v) {
          if (std::isfinite(values[v])) continue;
          // finite weights can still overflow in the forward pass: refuse the model rather than place nan
          const int index = chunk.first_word + k;
          throw Error("model.nonfinite_output",
                      std::string("the model's ") + (v == 0 ? "placement probability" : "intensity") + " for word " +
                          std::to_string(index) + " ('" + words[static_cast<size_t>(index)].text + "') is " +
                          (std::isnan(values[v]) ? "nan" : "infinite") +
                          ": its weights overflow in the forward pass; this model cannot be used",
                      {.file = loaded_.directory + "/model.safetensors"});
        }
      }
      for (int k = 0; k < chunk.word_count; ++k) {
        const int index = chunk.first_word + k;
        auto& p = out[static_cast<size_t>(index)];
        p.word = words[static_cast<size_t>(index)].text;
        p.word_index = index;
        p.placement_probability = placement_[static_cast<size_t>(k)];
        p.placement = p.placement_probability >= loaded_.config.placement_threshold;
        p.intensity = intensity_[static_cast<size_t>(k)];
      }
    }
    return out;
  }

 private:
  LoadedModel loaded_;
  PerceiverPredictorOptions options_;
  PerceiverState state_;
  InputEncoder inputs_encoder_;
  std::vector<float> sentence_, inputs_, placement_, intensity_;
};

}  // namespace

std::string ResolveModelPath(const std::string& model_directory, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  const std::string local = model_directory + "/" + path;
  if (std::filesystem::exists(local)) return local;
  return DataPath(path);
}

std::unique_ptr<Predictor> MakePerceiverPredictor(LoadedModel model, PerceiverPredictorOptions options) {
  return std::make_unique<PerceiverPredictor>(std::move(model), std::move(options));
}

std::unique_ptr<Predictor> LoadPerceiverPredictor(const std::string& directory, PerceiverPredictorOptions options) {
  return MakePerceiverPredictor(LoadModelDirectory(directory), std::move(options));
}

namespace {

bool IsTrainedModelDirectory(const std::string& dir) {
  const std::string config = dir + "/config.json";
  if (!std::filesystem::exists(config)) return false;
  const auto j = nlohmann::json::parse(ReadFile(config), nullptr, false);
  return j.is_object() && j.contains("trained") && j["trained"] == true;  // no bare type_error
}

}  // namespace

std::string DefaultModelSpecFrom(const std::string& default_file) {
  if (!std::filesystem::exists(default_file)) {
    const std::string dir = DataPath("models/predictor");
    return IsTrainedModelDirectory(dir) ? dir : "baseline";
  }
  const auto j = ParseJsonText(ReadFile(default_file), default_file, "model.default");
  if (!j.is_object() || !j.contains("predictor") || !j["predictor"].is_string())
    throw Error("model.default", "expected an object with a \"predictor\" string (\"baseline\" or a model directory)",
                {.file = default_file, .field = "predictor"});
  const std::string spec = j["predictor"].get<std::string>();
  if (spec == "baseline" || spec == "lexical") return "baseline";
  const std::string dir = std::filesystem::path(spec).is_absolute() ? spec : DataPath(spec);
  if (!IsTrainedModelDirectory(dir))
    throw Error("model.default", "'" + spec + "' is not a trained model directory (config.json with \"trained\": true)",
                {.file = default_file, .field = "predictor"});
  return dir;
}

std::string DefaultModelSpec() { return DefaultModelSpecFrom(DataPath("models/default.json")); }

std::unique_ptr<Predictor> LoadPredictor(const std::string& spec) {
  const std::string resolved = spec.empty() ? DefaultModelSpec() : spec;
  if (resolved == "baseline" || resolved == "lexical") return MakeLexicalBaseline();
  if (!std::filesystem::is_directory(resolved))
    throw Error("model.not_found",
                "'" + resolved + "' is neither 'baseline' nor a model directory (config.json + model.safetensors)",
                {.file = resolved});
  return LoadPerceiverPredictor(resolved);
}

}  // namespace gesture::predictor
