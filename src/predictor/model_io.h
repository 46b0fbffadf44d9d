// Model directories: config.json + model.safetensors (docs/model-format.md).
//
// Usage:
//   auto loaded = gesture::predictor::LoadModelDirectory("models/untrained-tiny");
//   gesture::predictor::PerceiverState state(*loaded.model);
//   gesture::predictor::SaveModelDirectory("out/my-model", loaded.config, loaded.model->weights());
#pragma once

#include <memory>
#include <string>

#include "predictor/config.h"
#include "predictor/perceiver.h"
#include "tensor/safetensors.h"

namespace gesture::predictor {

using tensor::Tensor;  // model directories store their weights as safetensors
using tensor::TensorMap;

struct LoadedModel {
  std::string directory;
  ModelConfig config;
  std::shared_ptr<const PerceiverModel> model;
};

// Checks, in this order, each with its error id: config ("model.config"), the safetensors container
// ("safetensors.*"), every expected tensor present ("model.missing_tensor"), no other tensors
// ("model.unexpected_tensor"), shapes ("model.shape"), finite values ("model.nonfinite"). Messages name the file
// and the tensor.
LoadedModel LoadModelDirectory(const std::string& directory);

// The weights as a tensor map with state_dict names (F32).
TensorMap WeightsToTensors(const PerceiverWeights& weights, const ArchitectureConfig& config);
// Builds weights from a tensor map with the checks of LoadModelDirectory; `file` names the source in errors.
PerceiverWeights WeightsFromTensors(const TensorMap& tensors, const ArchitectureConfig& config,
                                    const std::string& file);

// Configs of the untrained models this project generates (deterministic RandomWeights): "tiny" (8 latents x 16,
// 1 cross head, 2 self heads, depth 2, 2 self blocks, 4 bands, FFN 64: models/untrained-tiny) and "paper" (the
// paper's selected configuration, 128 x 256). Both are marked "trained": false. Error "model.config" otherwise.
ModelConfig UntrainedModelConfig(const std::string& preset);

// Writes config.json and model.safetensors (atomically each; creates the directory).
void SaveModelDirectory(const std::string& directory, const ModelConfig& config, const PerceiverWeights& weights);

}  // namespace gesture::predictor
