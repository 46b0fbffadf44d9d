// Training the Perceiver predictor with libtorch (built only with -DGESTURE_WITH_TORCH=ON; docs/training.md).
// This header has no torch types, so the CLI and other modules include it without torch's compile cost.
//
// Usage:
//   auto data = gesture::train::LoadBeat2Dataset(root);
//   gesture::train::FeatureExtractor features(config, "");            // the config's embedding providers
//   gesture::train::TrainParams params;  params.epochs = 10;
//   auto report = gesture::train::TrainModel(data.train, config, features, "models/my-model", params);
//
// Loss per word: BCE-with-logits on placement (positive weight params.pos_weight; <= 0: negatives/positives of
// the training words) + params.intensity_weight x MSE of sigmoid(intensity logit) against the label. AdamW,
// shuffled word batches, a validation split held out from the training sentences by recording, early stopping
// on the validation loss (the best epoch's weights are exported), seeds for weights, shuffling and split.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "predictor/config.h"
#include "predictor/perceiver.h"
#include "train/beat2.h"
#include "train/features.h"

namespace gesture::train {

// Whether this build has the libtorch trainer (gesture_train defines GESTURE_HAVE_TORCH for its users); the
// functions below exist only when it is true.
#ifdef GESTURE_HAVE_TORCH
inline constexpr bool kTrainerAvailable = true;
#else
inline constexpr bool kTrainerAvailable = false;
#endif

struct TrainParams {
  int epochs = 10;
  int batch_words = 64;
  double learning_rate = 3e-4;
  double weight_decay = 0.01;
  double pos_weight = 0.0;        // <= 0: automatic (negatives / positives), capped at max_pos_weight
  double max_pos_weight = 20.0;
  bool class_weighting = true;    // false: pos_weight 1
  double intensity_weight = 1.0;
  int validation_percent = 10;    // of the training recordings
  int patience = 3;               // epochs without validation improvement before stopping
  uint64_t seed = 1;
  int threads = 0;                // 0: all hardware threads
  bool progress = true;           // progress bar on stderr
  long max_words_per_epoch = 0;   // 0: all training words (a cap shortens epochs for quick runs)
  double max_seconds = 0.0;       // 0: no limit; otherwise stop after the epoch that passes it
};

struct EpochRecord {
  int epoch = 0;
  double train_loss = 0.0, validation_loss = 0.0, seconds = 0.0, words_per_second = 0.0;
};

struct TrainReport {
  std::vector<EpochRecord> history;
  int best_epoch = 0;
  double best_validation_loss = 0.0;
  double pos_weight = 1.0;
  long train_words = 0, validation_words = 0;
  double words_per_second = 0.0;  // training words (forward + backward + step) per second, all epochs
  nlohmann::json ToJson() const;
};

// Trains from `config.architecture` (weights initialized with predictor::RandomWeights(arch, params.seed)),
// writes `out_dir` (config.json with "trained": true + model.safetensors, and train_report.json).
// Errors: "train.data" when there are no training or validation words.
TrainReport TrainModel(const std::vector<Sentence>& train, predictor::ModelConfig config,
                       const FeatureExtractor& features, const std::string& out_dir, const TrainParams& params);

// libtorch forward of `weights` on inputs [W x M] (rows p_n = (h_s, e_n)); returns [W x 2] (placement
// probability, intensity), for the torch == Eigen test.
predictor::Matrix TorchForward(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& weights,
                               const predictor::Matrix& inputs);

// Training throughput of `arch` on random inputs: words per second of forward + backward + AdamW step.
double MeasureTrainingThroughput(const predictor::ArchitectureConfig& arch, int batch_words, int batches, int threads);

}  // namespace gesture::train
