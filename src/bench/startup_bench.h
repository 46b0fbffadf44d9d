// The "startup" section of `gesture bench`: what `gesture predict` (and `gesture render`, which loads the
// predictor the same way, through predictor::LoadPredictor) spends before and on its first prediction of a short
// sentence, timed in-process step by step, plus the wall time of whole child processes of this executable.
#pragma once

#include <string>
#include <vector>

#include "bench/bench.h"

namespace gesture::bench {

struct StartupTiming {
  std::string model;             // the resolved spec: a model directory or "baseline"
  double model_load_ms = 0.0;    // LoadModelDirectory (config, safetensors, PerceiverModel) or the lexical baseline
  double word_vectors_ms = 0.0;  // LoadWordVectors of the configured file (0 for the baseline)
  double encoder_ms = 0.0;       // the rest of the predictor: sentence encoder, emotion vectors, workspace
  double first_predict_ms = 0.0;
  double total_ms = 0.0;
  std::string word_vectors_path;
};
// In this process: the steps of LoadPredictor(spec) for `spec` ("" the default model) and one Predict call.
StartupTiming TimeStartup(const std::string& spec, const std::string& text, const std::string& emotion);

struct ProcessTiming {
  std::vector<std::string> argv;  // without the binary
  std::vector<double> samples_ms;
  double median_ms = 0.0;
  int exit_status = 0;  // of the last run; figures are only meaningful when 0
};
// Runs `binary argv...` `repeats` times (stdout and stderr to /dev/null), wall clock from spawn to exit.
ProcessTiming TimeProcess(const std::string& binary, const std::vector<std::string>& argv, int repeats);

Section StartupSection();

}  // namespace gesture::bench
