// gesture train: train the Perceiver predictor on BEAT2-format data (libtorch; docs/training.md).
// gesture corpus: write a BEAT-format corpus (planted rule, or weak labels on script texts) for training runs.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/positive_classes_option.h"
#include "core/error.h"
#include "core/file_util.h"
#include "predictor/config.h"
#include "train/beat2.h"
#include "train/corpus_generator.h"
#include "train/trainer.h"

namespace {

struct TrainOptions {
  std::string data, output, config, description;
  int epochs = 10, batch = 64, patience = 3, threads = 0, validation_percent = 10, train_percent = 80;
  int depth = 0, self_blocks = 0, max_recordings = 0;
  uint64_t seed = 1;
  std::string positive_classes = "iconic+metaphoric";
  double learning_rate = 5e-4, weight_decay = 0.01, pos_weight = 0.0, max_seconds = 0.0, pause = 0.2, clip = 1.0;
  double init_word_share = gesture::train::TrainParams{}.init_word_share;
  int warmup = 100;
  std::string schedule = "cosine", init = "attend", device = "cpu", validation_split = "stratified";
  long max_words_per_epoch = 0;
  bool class_weighting = false, no_class_weighting = false, speaker_disjoint = false, quiet = false;
};

void RunTrain(const TrainOptions& o) {
  using namespace gesture;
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
  train::DatasetParams dp;
  dp.sentences.pause_s = o.pause;
  dp.positive_classes = train::ParsePositiveClasses(o.positive_classes);
  // inference cuts sentences as this data was cut (config.json "sentences")
  config.sentences.pause_ms = o.pause * 1000.0;
  config.sentences.max_words = dp.sentences.max_words;
  dp.split.train_percent = o.train_percent;
  dp.split.speaker_disjoint = o.speaker_disjoint;
  dp.max_recordings = o.max_recordings;
  const auto data = train::LoadBeat2Dataset(o.data, dp);
  for (const auto& issue : data.issues) std::cerr << "warning: " << issue.Format() << "\n";
  std::cerr << "data: " << data.train_stats.sentences << " training sentences (" << data.train_stats.words
            << " words, " << data.train_stats.positive_words << " positive), " << data.test_stats.sentences
            << " test sentences held out; " << data.issues.size() << " issues\n";
  const train::FeatureExtractor features(config, o.config.empty() ? std::string() :
                                                     std::filesystem::path(o.config).parent_path().string());
  train::TrainParams tp;
  tp.epochs = o.epochs;
  tp.positive_classes = o.positive_classes;
  tp.batch_words = o.batch;
  tp.learning_rate = o.learning_rate;
  tp.weight_decay = o.weight_decay;
  tp.pos_weight = o.pos_weight;
  tp.class_weighting = o.class_weighting && !o.no_class_weighting;
  tp.warmup_steps = o.warmup;
  tp.schedule = o.schedule;
  tp.gradient_clip = o.clip;
  tp.device = o.device;
  if (o.init == "random") {  // predictor::RandomWeights as they are (the engine's test initialisation)
    tp.init_attention_logit = 0.0;
    tp.init_value_gain = 1.0;
  }
  tp.init_word_share = o.init_word_share;
  tp.validation_percent = o.validation_percent;
  tp.validation_split = o.validation_split;
  tp.patience = o.patience;
  tp.seed = o.seed;
  tp.threads = o.threads;
  tp.progress = !o.quiet;
  tp.max_words_per_epoch = o.max_words_per_epoch;
  tp.max_seconds = o.max_seconds;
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
  double planted_rate = 0.2;
  int speakers = 25, recordings = 48, sentences = 15, max_scripts = 0;
  uint64_t seed = 7;
  bool single_format = false;
};

void RunCorpus(const CorpusOptions& o) {
  using namespace gesture;
  train::CorpusSummary s;
  if (!o.from_script.empty()) {
    train::ScriptCorpusParams p;
    p.max_scripts = o.max_scripts;
    s = train::GenerateScriptCorpus(o.from_script, o.output, p);
  } else {
    train::CorpusParams p;
    p.speakers = o.speakers;
    p.recordings_per_speaker = o.recordings;
    p.sentences_per_recording = o.sentences;
    p.seed = o.seed;
    p.mixed_formats = !o.single_format;
    p.planted_rate = o.planted_rate;
    p.rule = o.rule == "arousal" ? train::PlantedRuleKind::kArousal : train::PlantedRuleKind::kGated;
    s = train::GeneratePlantedCorpus(o.output, p);
  }
  std::cout << "wrote " << o.output << ": " << s.recordings << " recordings, " << s.sentences << " sentences, "
            << s.words << " words (" << s.positive_words << " positive)\n";
}

void RegisterTrain(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  auto* cmd = app.add_subcommand("train", "Train the Perceiver predictor on BEAT2-format data (textgrid/ + sem/) "
                                          "and write a model directory (needs a -DGESTURE_WITH_TORCH=ON build)");
  cmd->add_option("--data", o->data, "BEAT2 root holding textgrid/ and sem/ (real BEAT2 or `gesture corpus`)")
      ->required();
  cmd->add_option("-o,--output", o->output, "model directory to write (config.json, model.safetensors, "
                                            "train_report.json)")->required();
  cmd->add_option("--config", o->config, "model config.json to start from (architecture, embeddings); default: "
                                         "the paper's selected configuration with the offline GloVe providers");
  gesture::cli::AddNumber(*cmd, "--epochs", o->epochs, "maximum epochs (default 10)", {1, 100000});
  gesture::cli::AddNumber(*cmd, "--seed", o->seed, "seed for weights, shuffling and the validation split (default 1)", {0, 9007199254740992.0});
  gesture::cli::AddNumber(*cmd, "--batch", o->batch, "words per batch (default 64)", {1, 1000000});
  gesture::cli::AddNumber(*cmd, "--lr", o->learning_rate, "AdamW peak learning rate (default 5e-4)", {1e-12, 10});
  gesture::cli::AddNumber(*cmd, "--warmup", o->warmup, "linear learning-rate warm-up steps (default 100, at most a tenth of all steps)", {0, 1e9});
  cmd->add_option("--schedule", o->schedule, "learning rate after warm-up: cosine (decay to 5 % at the last step; default) or constant")
      ->check(CLI::IsMember({"cosine", "constant"}));
  gesture::cli::AddNumber(*cmd, "--clip", o->clip, "max global gradient norm (default 1; 0: no clipping)", {0, 1e9});
  cmd->add_option("--init", o->init, "initial weights: attend (default: first cross-attention reads positions spread "
                                     "over the input; docs/training.md) or random (predictor::RandomWeights)")
      ->check(CLI::IsMember({"attend", "random"}));
  gesture::cli::AddNumber(*cmd, "--init-word-share", o->init_word_share,
                          "with --init attend: share of the first cross-attention's latents that start on word "
                          "positions (the rest on sentence positions)", {0, 1});
  cmd->add_option("--device", o->device, "cpu (default) or cuda (needs a CUDA build of libtorch)")
      ->check(CLI::IsMember({"cpu", "cuda"}));
  gesture::cli::AddNumber(*cmd, "--weight-decay", o->weight_decay, "AdamW weight decay (default 0.01)", {0, 10});
  cmd->add_flag("--class-weighting", o->class_weighting, "weigh positive words in the BCE (default off: plain BCE, "
                                                          "and the placement threshold is chosen on validation)");
  gesture::cli::AddNumber(*cmd, "--pos-weight", o->pos_weight, "with --class-weighting: BCE weight of positive words; default: negatives/positives (capped at 20)", {0, 1e6});
  cmd->add_flag("--no-class-weighting", o->no_class_weighting, "plain BCE (positive weight 1; the default)");
  gesture::cli::AddNumber(*cmd, "--patience", o->patience, "early stopping: epochs without validation improvement (default 3)", {1, 100000});
  gesture::cli::AddNumber(*cmd, "--validation-percent", o->validation_percent,
                          "training recordings held out for validation (default 10)", {0, 99});
  cmd->add_option("--validation-split", o->validation_split,
                  "how validation recordings are chosen: stratified (default: the same share of every emotion's "
                  "recordings) or hash (one hash over all recordings, as before 2026-12-16; reproduces older models)")
      ->check(CLI::IsMember({"stratified", "hash"}));
  gesture::cli::AddNumber(*cmd, "--train-percent", o->train_percent, "train share of the train/test split (default 80)", {1, 99});
  cmd->add_flag("--speaker-disjoint", o->speaker_disjoint, "split by speaker instead of by recording");
  gesture::cli::AddPositiveClassesOption(*cmd, o->positive_classes, "recorded in train_report.json");
  gesture::cli::AddNumber(*cmd, "--pause", o->pause, "pause in seconds that ends a sentence (default 0.2)", {0, 10});
  gesture::cli::AddNumber(*cmd, "--depth", o->depth, "override the config's depth (cross-attention layers)", {1, 1024});
  gesture::cli::AddNumber(*cmd, "--self-blocks", o->self_blocks, "override the config's self-attention blocks per layer", {0, 1024});
  gesture::cli::AddNumber(*cmd, "--threads", o->threads, "torch threads (default: all cores)", {0, 1024});
  gesture::cli::AddNumber(*cmd, "--max-words-per-epoch", o->max_words_per_epoch, "cap on training words per epoch (quick runs)", {0, 1e12});
  gesture::cli::AddNumber(*cmd, "--max-seconds", o->max_seconds, "stop after the epoch that passes this time budget", {0, 1e9});
  gesture::cli::AddNumber(*cmd, "--max-recordings", o->max_recordings, "use only the first N recordings (quick runs)", {0, 100000000});
  cmd->add_option("--description", o->description, "description written into config.json");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { RunTrain(*o); });
}

void RegisterCorpus(CLI::App& app) {
  auto o = std::make_shared<CorpusOptions>();
  auto* cmd = app.add_subcommand("corpus", "Write a BEAT-format corpus (textgrid/ + sem/): the planted-rule "
                                           "corpus, or weakly labelled script texts (docs/training.md)");
  cmd->add_option("-o,--output", o->output, "corpus root to write")->required();
  cmd->add_option("--from-script", o->from_script, "script text file, one script per line (e.g. "
                                                   "tests/data/beat2/beat_words.txt): weak labels from the lexical "
                                                   "baseline, every script read in all 8 emotions");
  gesture::cli::AddNumber(*cmd, "--max-scripts", o->max_scripts, "with --from-script: only the first N scripts", {0, 100000000});
  gesture::cli::AddNumber(*cmd, "--speakers", o->speakers, "planted corpus: speakers (default 25)", {1, 10000});
  gesture::cli::AddNumber(*cmd, "--recordings", o->recordings, "planted corpus: recordings per speaker, <= 48 (default 48)", {1, 48});
  gesture::cli::AddNumber(*cmd, "--sentences", o->sentences,
                          "planted corpus: sentences per recording (default 15; 25 x 48 x 15 = 18,000 = BEAT2's size)",
                          {1, 100000});
  gesture::cli::AddNumber(*cmd, "--seed", o->seed, "planted corpus: random seed (default 7)", {0, 9007199254740992.0});
  cmd->add_flag("--single-format", o->single_format, "planted corpus: long-form UTF-8 TextGrids only");
  cmd->add_option("--rule", o->rule, "planted corpus: gated (default: planted words placed only in high-arousal "
                                     "emotions) or arousal (a third of them placed in every emotion, the rest only in "
                                     "high arousal; intensity scales with arousal; docs/training.md)")
      ->check(CLI::IsMember({"gated", "arousal"}));
  gesture::cli::AddNumber(*cmd, "--planted-rate", o->planted_rate, "planted corpus: share of words drawn from the planted words (default 0.2)", {0, 1});
  cmd->callback([o] { RunCorpus(*o); });
}

}  // namespace

static const gesture::cli::Registrar kRegistrar("train", &RegisterTrain);
static const gesture::cli::Registrar kCorpusRegistrar("corpus", &RegisterCorpus);
