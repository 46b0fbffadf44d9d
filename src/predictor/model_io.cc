#include "predictor/model_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::predictor {

using tensor::ElementCount;
using tensor::ReadSafetensors;
using tensor::SafetensorsFile;
using tensor::ShapeString;
using tensor::WriteSafetensors;

TensorMap WeightsToTensors(const PerceiverWeights& weights, const ArchitectureConfig& config) {
  TensorMap out;
  // ForEachTensor visits mutable storage; copying keeps the caller's weights const.
  PerceiverWeights copy = weights;
  ForEachTensor(copy, config, [&](const std::string& name, const std::vector<int64_t>& shape, float* data) {
    Tensor t;
    t.shape = shape;
    t.values.assign(data, data + ElementCount(shape));
    out.emplace(name, std::move(t));
  });
  return out;
}

PerceiverWeights WeightsFromTensors(const TensorMap& tensors, const ArchitectureConfig& config,
                                    const std::string& file) {
  PerceiverWeights weights = AllocateWeights(config);
  std::vector<std::string> expected;
  ForEachTensor(weights, config,
                [&](const std::string& name, const std::vector<int64_t>&, float*) { expected.push_back(name); });
  for (const auto& name : expected) {
    if (!tensors.count(name))
      throw Error("model.missing_tensor",
                  "tensor '" + name + "' is missing (" + std::to_string(expected.size()) +
                      " tensors expected for this config; see docs/model-format.md)",
                  {.file = file, .field = name});
  }
  if (tensors.size() != expected.size()) {
    for (const auto& [name, t] : tensors) {
      if (std::find(expected.begin(), expected.end(), name) == expected.end())
        throw Error("model.unexpected_tensor", "tensor '" + name + "' is not part of this architecture",
                    {.file = file, .field = name});
    }
  }
  ForEachTensor(weights, config, [&](const std::string& name, const std::vector<int64_t>& shape, float* data) {
    const Tensor& t = tensors.at(name);
    if (t.shape != shape)
      throw Error("model.shape",
                  "tensor '" + name + "' has shape " + ShapeString(t.shape) + ", expected " + ShapeString(shape),
                  {.file = file, .field = name});
    for (size_t i = 0; i < t.values.size(); ++i) {
      if (!std::isfinite(t.values[i]))
        throw Error("model.nonfinite",
                    "tensor '" + name + "' has a non-finite value at flat index " + std::to_string(i),
                    {.file = file, .field = name});
    }
    std::copy(t.values.begin(), t.values.end(), data);
  });
  return weights;
}

LoadedModel LoadModelDirectory(const std::string& directory) {
  LoadedModel out;
  out.directory = directory;
  out.config = LoadModelConfig(directory + "/config.json");
  const std::string weights_path = directory + "/model.safetensors";
  const SafetensorsFile file = ReadSafetensors(weights_path);
  // The config's shapes are only allocated when the file holds that many weights (a config cannot claim more).
  double held = 0.0;
  for (const auto& [name, t] : file.tensors) held += static_cast<double>(t.values.size());
  const double needed = WeightCount(out.config.architecture);
  if (needed > held)
    throw Error("model.shape",
                "config.json's architecture needs " + std::to_string(static_cast<uint64_t>(needed)) +
                    " weights but the file holds " + std::to_string(static_cast<uint64_t>(held)),
                {.file = weights_path});
  out.model = std::make_shared<const PerceiverModel>(
      out.config.architecture, WeightsFromTensors(file.tensors, out.config.architecture, weights_path));
  return out;
}

ModelConfig UntrainedModelConfig(const std::string& preset) {
  ModelConfig c;
  c.trained = false;
  if (preset == "tiny") {
    auto& a = c.architecture;
    a.num_latents = 8;
    a.latent_dim = 16;
    a.cross_heads = 1;
    a.cross_head_dim = 16;
    a.self_heads = 2;
    a.depth = 2;
    a.self_blocks_per_depth = 2;
    a.fourier_bands = 4;
    a.ffn_width = 64;
  } else if (preset != "paper") {
    throw Error("model.config", "unknown preset '" + preset + "'; expected tiny or paper", {.field = "preset"});
  }
  c.description = "UNTRAINED: deterministic random weights (preset " + preset +
                  "), for tests and benchmarks only; its predictions are meaningless.";
  return c;
}

void SaveModelDirectory(const std::string& directory, const ModelConfig& config, const PerceiverWeights& weights) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw Error("io.write", "cannot create directory: " + ec.message(), {.file = directory});
  WriteFileAtomic(directory + "/config.json", ModelConfigToJson(config).dump(2) + "\n");
  WriteSafetensors(directory + "/model.safetensors", WeightsToTensors(weights, config.architecture),
                   {{"format", "pt"}, {"producer", "gesture"}});
}

}  // namespace gesture::predictor
