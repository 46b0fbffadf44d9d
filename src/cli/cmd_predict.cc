// gesture predict: per-word gesture placement and intensity for a text and an emotion.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include <Eigen/Core>

#include "cli/command.h"
#include "core/emotion.h"
#include "core/error.h"
#include "predictor/lexical_baseline.h"
#include "predictor/model_io.h"
#include "predictor/prediction_json.h"
#include "predictor/predictor.h"
#include "text/words.h"

namespace {

struct PredictOptions {
  std::string text;
  std::string emotion = "neutral";
  std::string model;
  bool baseline = false;
  bool json = false;
  int threads = 1;
  std::string init_untrained;
  std::string preset = "tiny";
  uint64_t seed = 1;
};

void RunPredict(const PredictOptions& o) {
  using gesture::Error;
  if (!o.init_untrained.empty()) {
    const auto config = gesture::predictor::UntrainedModelConfig(o.preset);
    gesture::predictor::SaveModelDirectory(o.init_untrained, config,
                                           gesture::predictor::RandomWeights(config.architecture, o.seed));
    std::cout << "wrote untrained model (" << o.preset << ", seed " << o.seed << ") to " << o.init_untrained << "\n";
    return;
  }
  if (o.text.empty()) throw Error("cli.usage", "--text is required", {.field = "--text"});
  const gesture::Emotion emotion = gesture::ParseEmotion(o.emotion);
  if (o.baseline && !o.model.empty() && o.model != "baseline")
    throw Error("cli.usage", "--baseline and --model " + o.model + " contradict each other", {.field = "--model"});
  if (o.threads < 1) throw Error("cli.usage", "--threads must be >= 1", {.field = "--threads"});
  Eigen::setNbThreads(o.threads);
  auto predictor = gesture::predictor::LoadPredictor(o.baseline ? "baseline" : o.model);
  const auto predictions = predictor->Predict(o.text, emotion);

  if (o.json) {
    const nlohmann::json j = gesture::predictor::PredictionsToJson(*predictor, emotion, o.text, predictions);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "model:   " << predictor->name() << "\n";
  if (!predictor->meaningful())
    std::cout << "WARNING: untrained model (random weights): predictions are meaningless, for tests only\n";
  std::cout << "emotion: " << gesture::EmotionName(emotion) << "\n\n";
  size_t width = 4;
  for (const auto& p : predictions) width = std::max(width, p.word.size());
  std::cout << std::right << std::setw(4) << "#" << "  " << std::left << std::setw(static_cast<int>(width)) << "word"
            << "  P(gesture)  gesture  intensity\n";
  for (const auto& p : predictions) {
    std::cout << std::right << std::setw(4) << p.word_index << "  " << std::left << std::setw(static_cast<int>(width))
              << p.word << "  " << std::right << std::fixed << std::setprecision(3) << std::setw(10)
              << p.placement_probability << "  " << std::setw(7) << (p.placement ? "yes" : "-") << "  " << std::setw(9)
              << p.intensity << "\n";
  }
}

void RegisterPredict(CLI::App& app) {
  auto options = std::make_shared<PredictOptions>();
  auto* cmd = app.add_subcommand(
      "predict",
      "Predict, for every word of a text, whether the robot makes an iconic gesture and how intensely "
      "(the paper's emotion-aware predictor, or the lexical baseline)");
  cmd->add_option("--text", options->text, "the utterance (UTF-8); words as text::SplitWords segments them");
  cmd->add_option("--emotion", options->emotion, "emotion: " + gesture::ValidEmotionList() + " (default neutral)");
  cmd->add_option("--model", options->model,
                  "model directory (config.json + model.safetensors) or 'baseline'; default: models/predictor if it "
                  "holds a trained model, else the lexical baseline");
  cmd->add_flag("--baseline", options->baseline, "use the lexical baseline (same as --model baseline)");
  cmd->add_flag("--json", options->json, "print JSON instead of a table");
  cmd->add_option("--threads", options->threads, "threads for the Perceiver engine (default 1)");
  cmd->add_option("--init-untrained", options->init_untrained,
                  "write an UNTRAINED model directory (random weights, for tests/benchmarks) and exit");
  cmd->add_option("--preset", options->preset, "architecture for --init-untrained: tiny (default) or paper");
  cmd->add_option("--seed", options->seed, "random seed for --init-untrained (default 1)");
  cmd->callback([options] { RunPredict(*options); });
}

const gesture::cli::Registrar kRegistrar("predict", &RegisterPredict);

}  // namespace
