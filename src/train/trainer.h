// Module train: BEAT2 reader, corpus generator, features, metrics, evaluation; the libtorch trainer (optional).
// Training the Perceiver predictor with libtorch (built only with -DGESTURE_WITH_TORCH=ON; docs/training.md).
// This header has no torch types, so the CLI and other modules include it without torch's compile cost.
//
// Usage:
//   auto data = gesture::train::LoadBeat2Dataset(root);
//   gesture::train::FeatureExtractor features(config, "");            // the config's embedding providers
//   gesture::train::TrainParams params;  params.epochs = 10;
//   auto report = gesture::train::TrainModel(data.train, config, features, "models/my-model", params);
//
// Loss per word: BCE-with-logits on placement (plain by default; with params.class_weighting the positives weigh
// params.pos_weight, <= 0: negatives/positives of the training words capped at max_pos_weight) +
// params.intensity_weight x MSE of sigmoid(intensity logit) against the label. AdamW with linear warm-up and
// cosine decay, gradient-norm clipping, batches of whole shuffled sentences (the sentence tokens' work is shared
// by the sentence's words, train/torch_model.h), a validation split held out from the training sentences by
// recording, early stopping on the validation loss (the best epoch's weights are exported), the placement
// threshold chosen on the validation split (train::ChoosePlacementThreshold) written to config.json, seeds for
// weights, shuffling and split. Initial weights: train::TrainingInitialWeights (docs/training.md).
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
// functions below exist only when it is true (TrainReport::ToJson, train_report.cc, in every build).
#ifdef GESTURE_HAVE_TORCH
inline constexpr bool kTrainerAvailable = true;
#else
inline constexpr bool kTrainerAvailable = false;
#endif

struct TrainParams {
  std::string positive_classes = "iconic+metaphoric";  // recorded in train_report.json (the data is labelled already)
  int epochs = 10;
  int batch_words = 64;         // a batch is whole sentences, closed once it holds this many words
  double learning_rate = 5e-4;  // peak, after warm-up
  double weight_decay = 0.01;
  int warmup_steps = 100;           // linear warm-up from 0 (capped at a tenth of all steps)
  std::string schedule = "cosine";  // cosine: decay to min_lr_fraction x peak at the last step; constant
  double min_lr_fraction = 0.05;
  double gradient_clip = 1.0;    // max global gradient norm; <= 0: none
  bool class_weighting = false;  // true: positives weigh pos_weight in the BCE
  double pos_weight = 0.0;       // with class_weighting; <= 0: automatic (negatives / positives), capped
  double max_pos_weight = 20.0;
  double intensity_weight = 1.0;
  double init_attention_logit = 8.0;  // TrainingInitialWeights; 0 with init_value_gain 1: predictor::RandomWeights
  double init_value_gain = 8.0;
  double init_word_share = 0.5;
  int validation_percent = 10;  // of the training recordings
  // stratified: StratifiedValidationRecordings (every emotion in its share); hash: recordings whose hash of
  // "validation:<seed>:<id>" mod 100 < validation_percent (reproduces models trained with that split)
  std::string validation_split = "stratified";
  int patience = 3;  // epochs without validation improvement before stopping
  uint64_t seed = 1;
  int threads = 0;               // 0: all hardware threads
  std::string device = "cpu";    // cpu | cuda (needs a CUDA libtorch: error "train.device" otherwise)
  bool progress = true;          // progress bar on stderr
  long max_words_per_epoch = 0;  // 0: all training words (a cap shortens epochs for quick runs)
  double max_seconds = 0.0;      // 0: no limit; otherwise stop after the epoch that passes it
};

struct EpochRecord {
  int epoch = 0;
  double train_loss = 0.0, validation_loss = 0.0, seconds = 0.0, words_per_second = 0.0;
  double validation_f1 = 0.0;  // positive-class F1 on the validation split at threshold 0.5
  double learning_rate = 0.0;  // at the epoch's last step
};

struct TrainReport {
  std::string positive_classes = "iconic+metaphoric";  // which sem classes labelled the data (beat2.h), as given
  std::string validation_split = "stratified";  // TrainParams::validation_split, or "sentences" (too few recordings)
  std::vector<EpochRecord> history;
  int best_epoch = 0;
  double best_validation_loss = 0.0;
  double pos_weight = 1.0;
  long train_words = 0, validation_words = 0, steps = 0;
  double words_per_second = 0.0;  // training words (forward + backward + step) per second, all epochs
  // the best epoch's validation probabilities: the F1-maximising threshold (written to config.json)
  double placement_threshold = 0.5;
  double validation_f1_at_half = 0.0, validation_f1_at_threshold = 0.0;
  double validation_predicted_rate = 0.0, validation_label_rate = 0.0;  // at the threshold
  std::string device = "cpu";
  int threads = 0;
  nlohmann::json ToJson() const;
};

// Trains from `config.architecture` (weights from TrainingInitialWeights(arch, params.seed)), writes `out_dir`
// (config.json with "trained": true and the chosen "placement_threshold", model.safetensors, train_report.json).
// Errors: "train.data" when there are no training or validation words; "train.device" for a device other than
// cpu/cuda, or cuda when libtorch has no CUDA device; "train.params" for a schedule other than cosine/constant.
TrainReport TrainModel(const std::vector<Sentence>& train, predictor::ModelConfig config,
                       const FeatureExtractor& features, const std::string& out_dir, const TrainParams& params);

// libtorch forward of `weights` on inputs [W x M] (rows p_n = (h_s, e_n)); returns [W x 2] (placement
// probability, intensity), for the torch == Eigen test.
predictor::Matrix TorchForward(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& weights,
                               const predictor::Matrix& inputs);
// The same through the trainer's sentence-grouped path: h_s rows [S x sentence_dim], e_n rows [W x word_dim],
// sentence_of[w] the row of word w's sentence; returns [W x 2].
predictor::Matrix TorchForwardSentences(const predictor::ArchitectureConfig& arch,
                                        const predictor::PerceiverWeights& weights, const predictor::Matrix& sentences,
                                        const predictor::Matrix& words, const std::vector<int64_t>& sentence_of);

// The gradients of the training loss (placement BCE + intensity MSE against the given labels) with respect to
// every parameter, through the trainer's sentence-grouped forward, once with the trainer's kernels (oneDNN's sgemm
// where the build has it, train/torch_model.cc) and once with libtorch's own linear/matmul: the largest absolute
// difference over all gradient entries divided by the largest gradient magnitude (0: identical). For the
// kernels' test; `has_dnnl` tells whether the first pass used oneDNN at all.
struct GradientComparison {
  double relative_max_difference = 0.0;
  double max_gradient = 0.0;
  bool has_dnnl = false;
};
GradientComparison CompareTorchKernelGradients(const predictor::ArchitectureConfig& arch,
                                               const predictor::PerceiverWeights& weights,
                                               const predictor::Matrix& sentences, const predictor::Matrix& words,
                                               const std::vector<int64_t>& sentence_of,
                                               const std::vector<float>& placement,
                                               const std::vector<float>& intensity);

// The trainer's initial weights (docs/training.md#why-the-paper-configuration-did-not-learn). Starting from
// predictor::RandomWeights(arch, seed), which leaves the first cross-attention uniform (every latent averages
// all M tokens, so the input reaches the latents as one weighted sum and words of a sentence get the same
// output to 3 decimals), it
//  - solves the first layer's query projection (least squares through LN(latents), bias 0) so that head h of
//    latent n (slot j = n heads + h) attends to one input position with a score margin of `attention_logit`
//    over positions whose keys are orthogonal to it: the first word_share of the slots spread evenly over the
//    word_dim word positions, the rest over the sentence_dim sentence positions. So the latents start out
//    reading input numbers, and the word tokens (100 of 484 in the paper, which a uniform attention weighs
//    100/484 in one sum) get their own latents;
//  - scales the value column (the input number's weight) of every cross-attention value projection by
//    `value_gain`, so that in a value vector the input number weighs as much as the 2K+1 position features.
// Only weights change: the network's math, and so the Eigen engine, is untouched.
struct TrainingInit {
  double attention_logit = 8.0;  // <= 0: leave the first cross-attention as RandomWeights made it
  double value_gain = 8.0;       // <= 0 or 1: leave the value projections
  double word_share = 0.5;       // share of the first layer's latent heads that start on word positions
};
predictor::PerceiverWeights TrainingInitialWeights(const predictor::ArchitectureConfig& arch, uint64_t seed,
                                                   const TrainingInit& init = {});

// Whether libtorch sees a CUDA device (TrainParams::device "cuda" needs it).
bool TorchCudaAvailable();

// Training throughput of `arch` on random inputs, batches of `batch_words` words in sentences of
// `words_per_sentence` (the trainer's sentence-shared path): words per second of forward + backward + AdamW step.
double MeasureTrainingThroughput(const predictor::ArchitectureConfig& arch, int batch_words, int batches, int threads,
                                 int words_per_sentence = 16);

}  // namespace gesture::train
