// gesture predict: per-word gesture placement and intensity for a text and an emotion.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "animation/library.h"
#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/usage_error.h"
#include "core/emotion.h"
#include "core/error.h"
#include "predictor/lexical_baseline.h"
#include "predictor/model_io.h"
#include "predictor/prediction_json.h"
#include "predictor/predictor.h"
#include "predictor/threads.h"
#include "schedule/overrides.h"
#include "text/markup.h"
#include "text/words.h"

namespace {

struct PredictOptions {
  std::string text;
  std::string emotion = "neutral";
  std::string model;
  bool baseline = false;
  bool json = false;
  std::string mapping;  // library for the text's clip= and bin= marks; "" animations/library.json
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
  if (o.text.empty())
    throw Error("cli.required", "not given; gesture predict needs a text (or --init-untrained DIR)",
                {.field = "--text"});
  const gesture::Emotion emotion = gesture::ParseEmotion(o.emotion);
  if (o.baseline && !o.model.empty() && o.model != "baseline")
    throw Error("cli.usage", "--baseline and --model " + o.model + " contradict each other", {.field = "--model"});
  gesture::predictor::SetComputeThreads(o.threads);
  // Gesture marks (docs/markup.md) are removed; the words are those of the plain text, as in words.json.
  const gesture::text::MarkedText marked = gesture::text::ParseMarkup(o.text, {.source = "--text"});
  // as render refuses to speak it: a text without words would print an empty table and exit 0
  if (gesture::text::SplitWords(marked.text).empty())
    throw Error("predict.text", "text has no words to predict (a word is a run of letters or digits)",
                {.field = "--text"});
  auto predictor = gesture::predictor::LoadPredictor(o.baseline ? "baseline" : o.model);
  auto predictions = predictor->Predict(marked.text, emotion);
  if (!marked.overrides.empty()) {
    // The library gives the bins' intensities and checks clip= and bin= names (as gesture render does).
    const auto library = gesture::animation::LoadLibrary({.index_path = o.mapping});
    predictions = gesture::schedule::ApplyOverrides(std::move(predictions), marked.overrides, emotion, library);
  }

  if (o.json) {
    const nlohmann::json j = gesture::predictor::PredictionsToJson(predictor->name(), predictor->meaningful(), emotion,
                                                                   marked.text, predictions, marked.overrides);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "model:   " << predictor->name() << "\n";
  if (!predictor->meaningful())
    std::cout << "WARNING: untrained model (random weights): predictions are meaningless, for tests only\n";
  std::cout << "emotion: " << gesture::EmotionName(emotion) << "\n\n";
  size_t width = 4;
  for (const auto& p : predictions) width = std::max(width, p.word.size());
  std::cout << std::right << std::setw(4) << "#"
            << "  " << std::left << std::setw(static_cast<int>(width)) << "word"
            << "  P(gesture)  gesture  intensity" << (marked.overrides.empty() ? "" : "  mark") << "\n";
  for (const auto& p : predictions) {
    std::cout << std::right << std::setw(4) << p.word_index << "  " << std::left << std::setw(static_cast<int>(width))
              << p.word << "  " << std::right << std::fixed << std::setprecision(3) << std::setw(10)
              << p.placement_probability << "  " << std::setw(7) << (p.placement ? "yes" : "-") << "  " << std::setw(9)
              << p.intensity;
    for (const auto& m : marked.overrides) {
      if (m.word_index != p.word_index) continue;
      std::cout << " ";
      if (m.action != gesture::text::GestureAction::kPredicted) {
        std::cout << " " << gesture::text::GestureActionName(m.action);
      }
      if (!m.clip.empty()) std::cout << " clip=" << m.clip;
      if (!m.bin.empty()) std::cout << " bin=" << m.bin;
      if (m.lead_ms) std::cout << " lead=" << *m.lead_ms;
    }
    std::cout << "\n";
  }
}

void AddPredictOptions(CLI::App& command, PredictOptions& o) {
  command.description(
      "Predict, for every word of a text, whether the robot makes an iconic gesture and how intensely "
      "(the paper's emotion-aware predictor, or the lexical baseline)");
  command.add_option("--text", o.text,
                     "the utterance (UTF-8); words as text::SplitWords segments them; may carry gesture marks "
                     "(<mark name=\"gesture:force\"/>, docs/markup.md)");
  command.add_option(
      "--mapping", o.mapping,
      "animation library that the text's clip= and bin= marks refer to (default animations/library.json)");
  gesture::cli::RequireEmotion(
      command.add_option("--emotion", o.emotion, "emotion: " + gesture::ValidEmotionList() + " (default neutral)"));
  command.add_option("--model", o.model,
                     "model directory (config.json + model.safetensors) or 'baseline'; default: the predictor "
                     "models/default.json names (the lexical baseline; models/README.md says why)");
  command.add_flag("--baseline", o.baseline, "use the lexical baseline (same as --model baseline)");
  command.add_flag("--json", o.json, "print JSON instead of a table");
  gesture::cli::AddNumber(command, "--threads", o.threads, "threads for the Perceiver engine (default 1)", {1, 256});
  command.add_option("--init-untrained", o.init_untrained,
                     "write an UNTRAINED model directory (random weights, for tests/benchmarks) and exit");
  command.add_option("--preset", o.preset, "architecture for --init-untrained: tiny (default) or paper");
  gesture::cli::AddNumber(command, "--seed", o.seed, "random seed for --init-untrained (default 1)",
                          {0, 9007199254740992.0});
}

const gesture::cli::Registrar kRegistrar("predict", "per-word gesture placement and intensity of a text for an emotion",
                                         &AddPredictOptions, &RunPredict);

}  // namespace
