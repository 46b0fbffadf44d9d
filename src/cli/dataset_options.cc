#include "cli/dataset_options.h"

#include "cli/number_option.h"

namespace gesture::cli {
namespace {

std::string WithNote(const std::string& help, const std::string& note) {
  return note.empty() ? help : help + " (" + note + ")";
}

}  // namespace

void DatasetOptions::AddTo(CLI::App& command, const DatasetHelp& help) {
  AddNumber(command, "--pause", pause_s, "pause in seconds that ends a sentence (default 0.2)", {0, 10});
  AddNumber(command, "--train-percent", train_percent,
            WithNote("train share of the train/test split (default 80)", help.split), {1, 99});
  command.add_flag("--speaker-disjoint", speaker_disjoint,
                   WithNote("split by speaker instead of by recording", help.split));
  command
      .add_option_function<std::string>(
          "--positive-classes",
          [this](const std::string& name) {
            train::ParsePositiveClasses(name);  // throws Error "beat2.positive_classes"
            positive_classes = name;
          },
          "which sem classes label a word: iconic+metaphoric (default: the paper's score > 0.5 rule) or iconic "
          "(docs/beat2-reader.md); " +
              help.positive_classes)
      ->type_name("TEXT:{iconic+metaphoric,iconic}")
      ->default_str(positive_classes);
}

void AddTrainingOptions(CLI::App& command, train::TrainParams& params) {
  AddNumber(command, "--epochs", params.epochs, "maximum epochs of each model", {1, 100000});
  AddNumber(command, "--seed", params.seed, "seed for weights, shuffling and the validation split",
            {0, 9007199254740992.0});
  AddNumber(command, "--lr", params.learning_rate, "AdamW peak learning rate", {1e-12, 10});
  AddNumber(command, "--threads", params.threads, "torch threads for training (0: all cores)", {0, 1024});
  AddNumber(command, "--max-words-per-epoch", params.max_words_per_epoch,
            "cap on training words per epoch (quick runs; 0: all)", {0, 1e12});
}

train::DatasetParams DatasetOptions::ToParams() const {
  train::DatasetParams params;
  params.sentences.pause_s = pause_s;
  params.split.train_percent = train_percent;
  params.split.speaker_disjoint = speaker_disjoint;
  params.positive_classes = train::ParsePositiveClasses(positive_classes);
  return params;
}

}  // namespace gesture::cli
