#include "predictor/model_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "test_util.h"

namespace gesture::predictor {
namespace {

using tensor::ElementCount;
using testing::ErrorId;
using testing::SmallArchitecture;
using testing::TempDir;

ModelConfig SmallConfig() {
  ModelConfig c;
  c.architecture = SmallArchitecture(2, 1);
  c.description = "test";
  return c;
}

TEST(ModelIoTest, SaveLoadRoundTripGivesTheSameModel) {
  const std::string dir = TempDir() + "/model";
  const ModelConfig config = SmallConfig();
  const PerceiverWeights weights = RandomWeights(config.architecture, 5);
  SaveModelDirectory(dir, config, weights);
  const LoadedModel loaded = LoadModelDirectory(dir);
  EXPECT_EQ(loaded.config.architecture.depth, 2);
  EXPECT_FALSE(loaded.config.trained);
  PerceiverModel original(config.architecture, weights);
  Matrix inputs = Matrix::Random(3, config.architecture.input_tokens());
  EXPECT_EQ(ReferenceForward(original, inputs), ReferenceForward(*loaded.model, inputs));
}

TEST(ModelIoTest, TensorNamesArePyTorchStyle) {
  const ModelConfig config = SmallConfig();
  const TensorMap tensors = WeightsToTensors(RandomWeights(config.architecture, 1), config.architecture);
  EXPECT_EQ(tensors.at("latents").shape, (std::vector<int64_t>{6, 8}));
  EXPECT_EQ(tensors.at("layers.1.cross_attn.k_proj.weight").shape, (std::vector<int64_t>{4, 8}));  // [I, C=2*3+2]
  EXPECT_EQ(tensors.at("layers.0.self_blocks.0.ffn.fc1.weight").shape, (std::vector<int64_t>{16, 8}));
  EXPECT_EQ(tensors.at("placement_head.weight").shape, (std::vector<int64_t>{1, 8}));
  EXPECT_EQ(tensors.at("intensity_head.bias").shape, (std::vector<int64_t>{1}));
  // latents + per layer (cross 12 + ffn 6 + blocks x 16) + final norm 2 + heads 4
  EXPECT_EQ(tensors.size(), 1u + 2 * (12 + 6 + 16) + 2 + 4);
}

TEST(ModelIoTest, PaperConfigurationSizeAsDocumented) {
  const ArchitectureConfig paper;
  const TensorMap tensors = WeightsToTensors(RandomWeights(paper, 1), paper);
  int64_t parameters = 0;
  for (const auto& [name, t] : tensors) parameters += ElementCount(t.shape);
  EXPECT_EQ(tensors.size(), 41u);
  EXPECT_EQ(parameters, 1516166);  // docs/model-format.md
}

TEST(ModelIoTest, EachMalformedWeightFileGivesItsError) {
  const ModelConfig config = SmallConfig();
  const TensorMap good = WeightsToTensors(RandomWeights(config.architecture, 1), config.architecture);
  auto load = [&](TensorMap tensors) { WeightsFromTensors(tensors, config.architecture, "m.safetensors"); };
  EXPECT_EQ(ErrorId([&] { load(good); }), "(no error)");
  TensorMap missing = good;
  missing.erase("layers.0.cross_ffn.fc2.bias");
  EXPECT_EQ(ErrorId([&] { load(missing); }), "model.missing_tensor");
  TensorMap extra = good;
  extra["layers.0.cross_attn.rotary"] = {.shape = {1}, .values = {0}};
  EXPECT_EQ(ErrorId([&] { load(extra); }), "model.unexpected_tensor");
  TensorMap shape = good;
  shape["latents"] = {.shape = {8, 6}, .values = shape["latents"].values};
  EXPECT_EQ(ErrorId([&] { load(shape); }), "model.shape");
  TensorMap nan = good;
  nan["final_norm.weight"].values[3] = std::nanf("");
  EXPECT_EQ(ErrorId([&] { load(nan); }), "model.nonfinite");
  TensorMap inf = good;
  inf["latents"].values[0] = INFINITY;
  EXPECT_EQ(ErrorId([&] { load(inf); }), "model.nonfinite");
  try {
    load(missing);
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "m.safetensors");
    EXPECT_EQ(e.where().field, "layers.0.cross_ffn.fc2.bias");
  }
}

TEST(ModelIoTest, ConfigErrorsNameTheField) {
  const std::string dir = TempDir();
  auto config_error = [&](const std::string& json) -> std::string {
    testing::WriteBytes(dir + "/config.json", json);
    try {
      LoadModelConfig(dir + "/config.json");
    } catch (const Error& e) {
      return e.id() + " " + e.where().field;
    }
    return "(no error)";
  };
  EXPECT_EQ(config_error(R"({"format":"gesture-perceiver","version":1,"architecture":{}})"), "(no error)");
  EXPECT_EQ(config_error("{"), "model.config ");
  EXPECT_EQ(config_error(R"({"format":"onnx","architecture":{}})"), "model.config format");
  EXPECT_EQ(config_error(R"({"format":"gesture-perceiver"})"), "model.config architecture");
  EXPECT_EQ(config_error(R"({"format":"gesture-perceiver","architecture":{"self_heads":3}})"),
            "model.config architecture.self_heads");
  EXPECT_EQ(config_error(R"({"format":"gesture-perceiver","architecture":{"depth":"2"}})"),
            "model.config architecture.depth");
  EXPECT_EQ(config_error(
                R"({"format":"gesture-perceiver","architecture":{},"embeddings":{"sentence":{"type":"precomputed"}}})"),
            "model.config embeddings.sentence.path");
  EXPECT_EQ(config_error(R"({"format":"gesture-perceiver","architecture":{},"sentences":{"pause_ms":-1}})"),
            "model.config sentences.pause_ms");
  EXPECT_EQ(config_error(R"({"format":"gesture-perceiver","architecture":{},"sentences":{"max_words":0}})"),
            "model.config sentences.max_words");
  EXPECT_EQ(config_error(R"({"format":"gesture-perceiver","architecture":{},"sentences":[]})"),
            "model.config sentences");
  // the split the trainer stores round-trips, and an older config without it gets the defaults
  testing::WriteBytes(
      dir + "/config.json",
      R"({"format":"gesture-perceiver","architecture":{},"sentences":{"max_words":12,"pause_ms":350}})");
  const auto c = LoadModelConfig(dir + "/config.json");
  EXPECT_EQ(c.sentences.max_words, 12);
  EXPECT_EQ(c.sentences.pause_ms, 350.0);
  const auto back = ParseModelConfig(ModelConfigToJson(c), "round-trip");
  EXPECT_EQ(back.sentences.max_words, 12);
  EXPECT_EQ(back.sentences.pause_ms, 350.0);
  testing::WriteBytes(dir + "/config.json", R"({"format":"gesture-perceiver","architecture":{}})");
  EXPECT_EQ(LoadModelConfig(dir + "/config.json").sentences.pause_ms, 200.0);
}

TEST(ModelIoTest, ShippedUntrainedTinyModelIsTheDeterministicOne) {
  const std::string dir = std::string(GESTURE_SOURCE_ROOT) + "/models/untrained-tiny";
  const LoadedModel shipped = LoadModelDirectory(dir);
  EXPECT_FALSE(shipped.config.trained);
  const ModelConfig tiny = UntrainedModelConfig("tiny");
  const std::string regenerated = TempDir() + "/tiny";
  SaveModelDirectory(regenerated, tiny, RandomWeights(tiny.architecture, 1));
  EXPECT_EQ(ReadFile(dir + "/model.safetensors"), ReadFile(regenerated + "/model.safetensors"))
      << "regenerate with: gesture predict --init-untrained models/untrained-tiny --preset tiny --seed 1";
  EXPECT_EQ(ErrorId([] { UntrainedModelConfig("huge"); }), "model.config");
}

// Config integers above 2^31 are refused, not wrapped (4294967304 would otherwise become 8).
TEST(ModelIoTest, ConfigNumbersAreRangeCheckedNotWrapped) {
  using gesture::testing::ErrorWhat;
  const std::string dir = TempDir();
  const std::string path = dir + "/config.json";
  auto error = [&](const std::string& json) {
    testing::WriteBytes(path, json);
    return ErrorWhat([&] { LoadModelConfig(path); });
  };
  EXPECT_EQ(error(R"({"format":"gesture-perceiver","version":1,"architecture":{"num_latents":4294967304}})"),
            "[gesture.model.config] " + path +
                ": architecture.num_latents: expected an integer in [1, 65536], got "
                "4294967304");
  EXPECT_EQ(error(R"({"format":"gesture-perceiver","version":4294967297,"architecture":{}})"),
            "[gesture.model.config] " + path + ": version: expected an integer in [0, 1000000], got 4294967297");
  EXPECT_EQ(error(R"({"format":"gesture-perceiver","architecture":{"depth":-1}})"),
            "[gesture.model.config] " + path + ": architecture.depth: expected an integer in [1, 1024], got -1");
  EXPECT_EQ(error(R"({"format":"gesture-perceiver","architecture":{"cross_heads":65536,"cross_head_dim":65536}})"),
            "[gesture.model.config] " + path +
                ": architecture.cross_head_dim: cross_heads x cross_head_dim = "
                "4294967296 exceeds 65536");
  EXPECT_EQ(error("{\"format\":\"gesture-perceiver\",\n\"placement_threshold\": 1e999}"),
            "[gesture.model.config] " + path + ":2:24: number 1e999 is out of range (it does not fit a double)");
}

TEST(ModelIoTest, WeightCountIsWhatAllocateWeightsHolds) {
  ArchitectureConfig paper;
  for (ArchitectureConfig a : {paper, SmallArchitecture(2, 1), SmallArchitecture(3, 2, 2, 4)}) {
    PerceiverWeights w = AllocateWeights(a);
    double sum = 0;
    ForEachTensor(w, a, [&](const std::string&, const std::vector<int64_t>& shape, float*) {
      sum += static_cast<double>(ElementCount(shape));
    });
    EXPECT_EQ(WeightCount(a), sum);
  }
  EXPECT_EQ(WeightCount(paper), 1516166);  // docs/model-format.md
}

// A config.json that claims a huge architecture is refused before its weights are allocated.
TEST(ModelIoTest, AConfigNeedingMoreWeightsThanTheFileHoldsIsRefused) {
  const std::string dir = TempDir() + "/claims";
  const ModelConfig small = SmallConfig();
  SaveModelDirectory(dir, small, RandomWeights(small.architecture, 3));
  ModelConfig big = small;
  big.architecture.ffn_width = 60000;
  big.architecture.depth = 1000;
  testing::WriteBytes(dir + "/config.json", ModelConfigToJson(big).dump());
  EXPECT_EQ(gesture::testing::ErrorWhat([&] { LoadModelDirectory(dir); }),
            "[gesture.model.shape] " + dir + "/model.safetensors: config.json's architecture needs " +
                std::to_string(static_cast<uint64_t>(WeightCount(big.architecture))) + " weights but the file holds " +
                std::to_string(static_cast<uint64_t>(WeightCount(small.architecture))));
}

}  // namespace
}  // namespace gesture::predictor
