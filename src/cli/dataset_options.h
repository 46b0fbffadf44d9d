// The flags that `gesture train`, `eval` and `sweep` share. The BEAT2 dataset flags, and the one place their
// values become a train::DatasetParams:
//   --pause S            a pause this long ends a sentence (default 0.2)
//   --train-percent P    train share of the train/test split (default 80)
//   --speaker-disjoint   split by speaker instead of by recording
//   --positive-classes   which sem classes label a word (iconic+metaphoric | iconic); checked by
//                        train::ParsePositiveClasses itself, so the accepted names live in src/train/beat2.cc:
//   error: [gesture.beat2.positive_classes] --positive-classes: unknown positive classes 'x': expected ...
//
// and the training flags of train and sweep (AddTrainingOptions): --epochs, --seed, --lr, --threads,
// --max-words-per-epoch, straight into a train::TrainParams.
//
// Usage (in a cmd_<name>.cc):
//   o.dataset.AddTo(command, {.positive_classes = "recorded in train_report.json"});
//   AddTrainingOptions(command, o.train_params);
//   const train::DatasetParams params = o.dataset.ToParams();
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "train/beat2.h"
#include "train/trainer.h"

namespace gesture::cli {

// What a command adds to the shared help texts.
struct DatasetHelp {
  std::string positive_classes;  // ends --positive-classes' help, e.g. "recorded in train_report.json"
  std::string split;             // ends the split flags' help, e.g. "use what the model was trained with"; "" none
};

struct DatasetOptions {
  double pause_s = train::SentenceParams{}.pause_s;
  int train_percent = train::SplitParams{}.train_percent;
  bool speaker_disjoint = false;
  std::string positive_classes = "iconic+metaphoric";

  void AddTo(CLI::App& command, const DatasetHelp& help);
  // Throws Error "beat2.positive_classes" (already checked while parsing).
  train::DatasetParams ToParams() const;
};

// The TrainParams flags train and sweep share (each shows `params`' value as its default).
void AddTrainingOptions(CLI::App& command, train::TrainParams& params);

}  // namespace gesture::cli
