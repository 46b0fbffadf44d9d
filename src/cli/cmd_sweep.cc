// gesture sweep: train and evaluate the paper's Table I grid (depth x self-attention blocks) on BEAT2-format data;
// the sweep is train::RunSweep (src/train/sweep.h) with train::TrainModel as its training step.
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/dataset_options.h"
#include "cli/number_option.h"
#include "core/error.h"
#include "predictor/threads.h"
#include "train/sweep.h"
#include "train/trainer.h"

namespace gesture::cli {
namespace {

struct SweepOptions {
  train::SweepParams params;  // the flags that set a field directly; RunSweepCommand adds the rest
  std::string depths = "1,2", self_blocks = "1,2,4,8";
  DatasetOptions dataset;
  bool json = false;
};

void RunSweepCommand(const SweepOptions& o) {
  if (!train::kTrainerAvailable)
    throw Error("train.unavailable",
                "gesture sweep trains models: build with -DGESTURE_WITH_TORCH=ON (docs/training.md)");
  train::SweepParams params = o.params;
  params.depths = ParseIntegerList(o.depths, "--depths", {1, 1024});
  params.self_blocks = ParseIntegerList(o.self_blocks, "--self-blocks", {0, 1024});
  params.dataset = o.dataset.ToParams();
#ifdef GESTURE_HAVE_TORCH
  predictor::SetComputeThreads(1);  // the engine's latency column is one thread's
  const train::SweepResult result = train::RunSweep(params, &train::TrainModel, std::cerr);
  if (o.json) std::cout << result.ToJson().dump(2) << "\n";
  else std::cout << result.Markdown();
#endif
}

void AddSweepOptions(CLI::App& command, SweepOptions& o) {
  command.description(
      "Train and evaluate the Table I grid (depth x self-attention blocks): accuracy, precision, F1, "
      "GFLOPs and latency per configuration");
  train::SweepParams& p = o.params;
  command.add_option("--data", p.data, "BEAT2 root holding textgrid/ and sem/")->required();
  command.add_option("-o,--output", p.output_dir, "folder for the models and sweep.md / sweep.json")->required();
  command.add_option("--config", p.config, "base model config.json (default: the paper's selected configuration)");
  command.add_option("--depths", o.depths, "comma-separated depths (default 1,2)");
  command.add_option("--self-blocks", o.self_blocks, "comma-separated self-attention blocks (default 1,2,4,8)");
  AddTrainingOptions(command, p.train);
  AddNumber(command, "--latency-words", p.latency_words, "words per sentence for GFLOPs and latency (default 20)",
            {1, 10000});
  AddNumber(command, "--latency-runs", p.latency_runs, "timed engine runs per configuration (median; default 20)",
            {1, 100000});
  o.dataset.AddTo(command, {.positive_classes = "recorded in each train_report.json"});
  command.add_flag("--json", o.json, "JSON instead of a markdown table");
}

const Registrar kRegistrar("sweep", "train and evaluate the Table I grid (depth x self-attention blocks)",
                           &AddSweepOptions, &RunSweepCommand);

}  // namespace
}  // namespace gesture::cli
