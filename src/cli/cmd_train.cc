// gesture train: train the Perceiver predictor on BEAT2-format data (libtorch; docs/training.md).
// gesture corpus: write a BEAT-format corpus (planted rule, or weak labels on script texts) for training runs.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/dataset_options.h"
#include "cli/number_option.h"
#include "cli/usage_error.h"
#include "core/error.h"
#include "core/file_util.h"
#include "predictor/config.h"
#include "train/beat2.h"
#include "train/corpus_generator.h"
#include "train/features.h"
#include "train/trainer.h"

namespace gesture::cli {
namespace {

struct TrainOptions {
  std::string data, output, config, description;
  train::TrainParams params;  // the flags that set a field directly; RunTrain adds the rest
  DatasetOptions dataset;
  int depth = 0, self_blocks = 0, max_recordings = 0;
  std::string init = "attend";
  bool class_weighting = false, no_class_weighting = false, quiet = false;
};

void RunTrain(const TrainOptions& o) {
  if (!train::kTrainerAvailable)
    throw Error("train.unavailable",
                "this gesture was built without libtorch; install libtorch-dev libopenblas0-openmp and configure with "
                "-DGESTURE_WITH_TORCH=ON (docs/training.md)");
  predictor::ModelConfig config;
  if (!o.config.empty()) config = predictor::LoadModelConfig(o.config);
  if (o.depth > 0) config.architecture.depth = o.depth;
  if (o.self_blocks > 0) config.architecture.self_blocks_per_depth = o.self_blocks;
  config.architecture.Validate(o.config);
  config.description = o.description.empty() ? "trained by gesture train on " + o.data : o.description;
  train::DatasetParams dp = o.dataset.ToParams();
  dp.max_recordings = o.max_recordings;
  config.sentences = train::SentenceSplitOf(dp.sentences);  // inference cuts sentences as this data was cut
  const auto data = train::LoadBeat2Dataset(o.data, dp);
  for (const auto& issue : data.issues) std::cerr << "warning: " << issue.Format() << "\n";
  std::cerr << "data: " << data.train_stats.sentences << " training sentences (" << data.train_stats.words << " words, "
            << data.train_stats.positive_words << " positive), " << data.test_stats.sentences
            << " test sentences held out; " << data.issues.size() << " issues\n";
  const train::FeatureExtractor features(
      config, o.config.empty() ? std::string() : std::filesystem::path(o.config).parent_path().string());
  train::TrainParams tp = o.params;
  tp.positive_classes = o.dataset.positive_classes;
  tp.class_weighting = o.class_weighting && !o.no_class_weighting;
  if (o.init == "random") {  // predictor::RandomWeights as they are (the engine's test initialisation)
    tp.init_attention_logit = 0.0;
    tp.init_value_gain = 1.0;
  }
  tp.progress = !o.quiet;
#ifdef GESTURE_HAVE_TORCH
  const auto report = train::TrainModel(data.train, config, features, o.output, tp);
  std::cout << "wrote " << o.output << " (best epoch " << report.best_epoch << ", validation loss "
            << report.best_validation_loss << ", validation F1 " << report.validation_f1_at_threshold
            << " at placement threshold " << report.placement_threshold << ", "
            << static_cast<long>(report.words_per_second) << " training words/s)\n";
#endif
}

struct CorpusOptions {
  std::string output, from_script, rule = "gated";
  train::CorpusParams planted;       // the planted corpus's flags; RunCorpus adds rule and formats
  train::ScriptCorpusParams script;  // --from-script's
  bool single_format = false;
};

void RunCorpus(const CorpusOptions& o) {
  train::CorpusSummary s;
  if (!o.from_script.empty()) {
    s = train::GenerateScriptCorpus(o.from_script, o.output, o.script);
  } else {
    train::CorpusParams p = o.planted;
    p.mixed_formats = !o.single_format;
    p.rule = o.rule == "arousal" ? train::PlantedRuleKind::kArousal : train::PlantedRuleKind::kGated;
    s = train::GeneratePlantedCorpus(o.output, p);
  }
  std::cout << "wrote " << o.output << ": " << s.recordings << " recordings, " << s.sentences << " sentences, "
            << s.words << " words (" << s.positive_words << " positive)\n";
}

void AddTrainOptions(CLI::App& command, TrainOptions& o) {
  command.description(
      "Train the Perceiver predictor on BEAT2-format data (textgrid/ + sem/) and write a model "
      "directory (needs a -DGESTURE_WITH_TORCH=ON build)");
  train::TrainParams& p = o.params;
  command.add_option("--data", o.data, "BEAT2 root holding textgrid/ and sem/ (real BEAT2 or `gesture corpus`)")
      ->required();
  command
      .add_option("-o,--output", o.output,
                  "model directory to write (config.json, model.safetensors, train_report.json)")
      ->required();
  command.add_option("--config", o.config,
                     "model config.json to start from (architecture, embeddings); default: "
                     "the paper's selected configuration with the offline GloVe providers");
  AddTrainingOptions(command, p);
  AddNumber(command, "--batch", p.batch_words, "words per batch (default 64)", {1, 1000000});
  AddNumber(command, "--warmup", p.warmup_steps,
            "linear learning-rate warm-up steps (default 100, at most a tenth of all steps)", {0, 1e9});
  RequireOneOf(
      command.add_option("--schedule", p.schedule,
                         "learning rate after warm-up: cosine (decay to 5 % at the last step; default) or constant"),
      {"cosine", "constant"});
  AddNumber(command, "--clip", p.gradient_clip, "max global gradient norm (default 1; 0: no clipping)", {0, 1e9});
  RequireOneOf(command.add_option("--init", o.init,
                                  "initial weights: attend (default: first cross-attention reads positions "
                                  "spread over the input; docs/training.md) or random (predictor::RandomWeights)"),
               {"attend", "random"});
  AddNumber(command, "--init-word-share", p.init_word_share,
            "with --init attend: share of the first cross-attention's latents that start on word positions (the "
            "rest on sentence positions)",
            {0, 1});
  RequireOneOf(command.add_option("--device", p.device, "cpu (default) or cuda (needs a CUDA build of libtorch)"),
               {"cpu", "cuda"});
  AddNumber(command, "--weight-decay", p.weight_decay, "AdamW weight decay (default 0.01)", {0, 10});
  command.add_flag("--class-weighting", o.class_weighting,
                   "weigh positive words in the BCE (default off: plain BCE, and the placement threshold is chosen "
                   "on validation)");
  AddNumber(command, "--pos-weight", p.pos_weight,
            "with --class-weighting: BCE weight of positive words; default: negatives/positives (capped at 20)",
            {0, 1e6});
  command.add_flag("--no-class-weighting", o.no_class_weighting, "plain BCE (positive weight 1; the default)");
  AddNumber(command, "--patience", p.patience, "early stopping: epochs without validation improvement (default 3)",
            {1, 100000});
  AddNumber(command, "--validation-percent", p.validation_percent,
            "training recordings held out for validation (default 10)", {0, 99});
  RequireOneOf(command.add_option(
                   "--validation-split", p.validation_split,
                   "how validation recordings are chosen: stratified (default: the same share of every emotion's "
                   "recordings) or hash (one hash over all recordings; reproduces models trained with that split, "
                   "as train_report.json records)"),
               {"stratified", "hash"});
  o.dataset.AddTo(command, {.positive_classes = "recorded in train_report.json"});
  AddNumber(command, "--depth", o.depth, "override the config's depth (cross-attention layers)", {1, 1024});
  AddNumber(command, "--self-blocks", o.self_blocks, "override the config's self-attention blocks per layer",
            {0, 1024});
  AddNumber(command, "--max-seconds", p.max_seconds, "stop after the epoch that passes this time budget", {0, 1e9});
  AddNumber(command, "--max-recordings", o.max_recordings, "use only the first N recordings (quick runs)",
            {0, 100000000});
  command.add_option("--description", o.description, "description written into config.json");
  command.add_flag("-q,--quiet", o.quiet, "no progress bar");
}

void AddCorpusOptions(CLI::App& command, CorpusOptions& o) {
  command.description(
      "Write a BEAT-format corpus (textgrid/ + sem/): the planted-rule corpus, or weakly labelled "
      "script texts (docs/training.md)");
  command.add_option("-o,--output", o.output, "corpus root to write")->required();
  command.add_option("--from-script", o.from_script,
                     "script text file, one script per line (e.g. tests/data/beat2/beat_words.txt): weak labels "
                     "from the lexical baseline, every script read in all 8 emotions");
  AddNumber(command, "--max-scripts", o.script.max_scripts, "with --from-script: only the first N scripts",
            {0, 100000000});
  AddNumber(command, "--speakers", o.planted.speakers, "planted corpus: speakers (default 25)", {1, 10000});
  AddNumber(command, "--recordings", o.planted.recordings_per_speaker,
            "planted corpus: recordings per speaker, <= 48 (default 48)", {1, 48});
  AddNumber(command, "--sentences", o.planted.sentences_per_recording,
            "planted corpus: sentences per recording (default 15; 25 x 48 x 15 = 18,000 = BEAT2's size)", {1, 100000});
  AddNumber(command, "--seed", o.planted.seed, "planted corpus: random seed (default 7)", {0, 9007199254740992.0});
  command.add_flag("--single-format", o.single_format, "planted corpus: long-form UTF-8 TextGrids only");
  RequireOneOf(
      command.add_option("--rule", o.rule,
                         "planted corpus: gated (default: planted words placed only in high-arousal emotions) or "
                         "arousal (a third of them placed in every emotion, the rest only in high arousal; intensity "
                         "scales with arousal; docs/training.md)"),
      {"gated", "arousal"});
  AddNumber(command, "--planted-rate", o.planted.planted_rate,
            "planted corpus: share of words drawn from the planted words (default 0.2)", {0, 1});
}

const Registrar kRegistrar("train", "train the Perceiver predictor on BEAT2-format data (libtorch builds)",
                           &AddTrainOptions, &RunTrain);

const Registrar kCorpusRegistrar(
    "corpus", "write a BEAT-format corpus (planted rule, or weak labels on script texts) for training runs",
    &AddCorpusOptions, &RunCorpus);

}  // namespace
}  // namespace gesture::cli
