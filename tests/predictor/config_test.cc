// config.json parsing in memory: defaults, derived fields, every error's field and message, and the writer.
// (model_io_test covers loading it from a model directory and the integer range checks.)
#include "predictor/config.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/error_id.h"

namespace gesture::predictor {
namespace {

using gesture::testing::ErrorWhat;

// A config.json with `architecture` and `extra` (members after it, e.g. R"("trained": 1)").
std::string Config(const std::string& architecture = "{}", const std::string& extra = "") {
  return R"({"format": "gesture-perceiver", "version": 1, "architecture": )" + architecture +
         (extra.empty() ? "" : ", " + extra) + "}";
}

std::string WhatOf(const std::string& text) {
  return ErrorWhat([&] { ParseModelConfigText(text, "c.json"); });
}

TEST(ConfigTest, AbsentFieldsKeepTheirDefaults) {
  const ModelConfig c = ParseModelConfigText(Config(), "c.json");
  const ModelConfig defaults;
  EXPECT_EQ(ModelConfigToJson(c), ModelConfigToJson(defaults));
  EXPECT_EQ(c.architecture.cross_head_dim, 256);
  EXPECT_FALSE(c.trained);
  EXPECT_EQ(c.placement_threshold, 0.5);
  EXPECT_EQ(c.word_embeddings.path, "models/cache/glove-6b-100d.bin");
  EXPECT_EQ(c.sentence_embeddings.type, "projected-word-vectors");
  EXPECT_EQ(c.sentence_embeddings.seed, 0x5EED5E27E7CE5ULL);
}

// cross_head_dim absent: latent_dim / cross_heads (one head set spans the latent width).
TEST(ConfigTest, CrossHeadDimDefaultsToLatentDimOverHeads) {
  auto cross_head_dim = [](const std::string& architecture) {
    return ParseModelConfigText(Config(architecture), "c.json").architecture.cross_head_dim;
  };
  EXPECT_EQ(cross_head_dim(R"({"latent_dim": 64, "cross_heads": 2})"), 32);
  EXPECT_EQ(cross_head_dim(R"({"latent_dim": 64, "cross_head_dim": 12})"), 12);
  EXPECT_EQ(cross_head_dim(R"({"latent_dim": 64, "cross_head_dim": 1})"), 1);
}

// Given, cross_head_dim is a width in [1, 65536] as docs/errors.md says: 0 is no longer "derive it".
TEST(ConfigTest, CrossHeadDimZeroIsRefused) {
  EXPECT_EQ(WhatOf(Config(R"({"latent_dim": 64, "cross_heads": 4, "cross_head_dim": 0})")),
            "[gesture.model.config] c.json: architecture.cross_head_dim: expected an integer in [1, 65536], got 0");
  EXPECT_EQ(WhatOf(Config(R"({"cross_head_dim": -3})")),
            "[gesture.model.config] c.json: architecture.cross_head_dim: expected an integer in [1, 65536], got -3");
  EXPECT_EQ(WhatOf(Config(R"({"latent_dim": 4, "cross_heads": 8})")),
            "[gesture.model.config] c.json: architecture.cross_head_dim: absent, so latent_dim / cross_heads = 4 / 8, "
            "which leaves no width; give cross_head_dim in [1, 65536]");
}

TEST(ConfigTest, DocumentErrors) {
  EXPECT_EQ(WhatOf("[1, 2]"), "[gesture.model.config] c.json: config must be a JSON object");
  EXPECT_EQ(WhatOf(R"({"format": "onnx", "architecture": {}})"),
            "[gesture.model.config] c.json: format: expected \"gesture-perceiver\", got \"onnx\"");
  EXPECT_EQ(WhatOf(R"({"format": 3, "architecture": {}})"), "[gesture.model.config] c.json: format: expected a string");
  EXPECT_EQ(WhatOf(R"({"format": "gesture-perceiver", "version": 2, "architecture": {}})"),
            "[gesture.model.config] c.json: version: unsupported version 2 (expected 1)");
  EXPECT_EQ(WhatOf(R"({"format": "gesture-perceiver", "architecture": []})"),
            "[gesture.model.config] c.json: architecture: missing object");
  EXPECT_EQ(WhatOf(Config("{}", R"("trained": 1)")), "[gesture.model.config] c.json: trained: expected true or false");
  EXPECT_EQ(WhatOf(Config("{}", R"("description": null)")),
            "[gesture.model.config] c.json: description: expected a string");
  EXPECT_EQ(WhatOf(Config("{}", R"("placement_threshold": 1.5)")),
            "[gesture.model.config] c.json: placement_threshold: must be within [0, 1]");
  EXPECT_EQ(WhatOf(Config("{}", R"("placement_threshold": "0.5")")),
            "[gesture.model.config] c.json: placement_threshold: expected a number");
  EXPECT_EQ(WhatOf(Config("{}", R"("sentences": {"pause_ms": 2e6})")),
            "[gesture.model.config] c.json: sentences.pause_ms: must be within [0, 1e6] milliseconds");
}

TEST(ConfigTest, ArchitectureErrors) {
  EXPECT_EQ(WhatOf(Config(R"({"latent_dim": 64, "self_heads": 3})")),
            "[gesture.model.config] c.json: architecture.self_heads: latent_dim 64 is not divisible by self_heads 3");
  EXPECT_EQ(WhatOf(Config(R"({"max_frequency": 1})")),
            "[gesture.model.config] c.json: architecture.max_frequency: must be within [2, 1e6]");
  EXPECT_EQ(WhatOf(Config(R"({"max_frequency": "high"})")),
            "[gesture.model.config] c.json: architecture.max_frequency: expected a number");
  EXPECT_EQ(WhatOf(Config(R"({"layer_norm_eps": 0})")),
            "[gesture.model.config] c.json: architecture.layer_norm_eps: must be within (0, 1]");
  EXPECT_EQ(WhatOf(Config(R"({"layer_norm_eps": 2})")),
            "[gesture.model.config] c.json: architecture.layer_norm_eps: must be within (0, 1]");
  EXPECT_EQ(WhatOf(Config(R"({"fourier_bands": 5000})")),
            "[gesture.model.config] c.json: architecture.fourier_bands: expected an integer in [1, 4096], got 5000");
  EXPECT_EQ(WhatOf(Config(R"({"self_blocks_per_depth": 0})")), "(no error)");
}

// Validate() also guards configs built in code (trainer presets), with the same field names.
TEST(ConfigTest, ValidateNamesTheField) {
  ArchitectureConfig a;
  a.depth = 0;
  EXPECT_EQ(ErrorWhat([&] { a.Validate("preset"); }),
            "[gesture.model.config] preset: architecture.depth: must be >= 1, got 0");
  a = {};
  a.self_blocks_per_depth = -1;
  EXPECT_EQ(ErrorWhat([&] { a.Validate(); }),
            "[gesture.model.config] architecture.self_blocks_per_depth: must be >= 0");
  a = {};
  a.cross_heads = 300;
  a.cross_head_dim = 300;
  EXPECT_EQ(ErrorWhat([&] { a.Validate(); }),
            "[gesture.model.config] architecture.cross_head_dim: cross_heads x cross_head_dim = 90000 exceeds 65536");
  EXPECT_EQ(ErrorWhat([] { ArchitectureConfig{}.Validate(); }), "(no error)");
}

TEST(ConfigTest, EmbeddingErrors) {
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": 1)")),
            "[gesture.model.config] c.json: embeddings: expected an object");
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": {"word": "glove"})")),
            "[gesture.model.config] c.json: embeddings.word: expected an object");
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": {"word": {"format": "fasttext"}})")),
            "[gesture.model.config] c.json: embeddings.word.format: expected gwvc, word2vec-binary or text");
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": {"sentence": {"type": "sbert"}})")),
            "[gesture.model.config] c.json: embeddings.sentence.type: expected projected-word-vectors, precomputed or "
            "bert");
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": {"sentence": {"seed": -1}})")),
            "[gesture.model.config] c.json: embeddings.sentence.seed: expected a non-negative integer");
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": {"sentence": {"seed": 1.5}})")),
            "[gesture.model.config] c.json: embeddings.sentence.seed: expected a non-negative integer");
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": {"sentence": {"type": "precomputed"}})")),
            "[gesture.model.config] c.json: embeddings.sentence.path: precomputed sentence embeddings need a path");
  EXPECT_EQ(WhatOf(Config("{}", R"("embeddings": {"sentence": {"type": "bert", "path": ""}})")),
            "[gesture.model.config] c.json: embeddings.sentence.path: bert sentence embeddings need the path of a "
            "Hugging Face folder");
}

// The writer stores the seed for projected word vectors and the path for the other two types, never both.
TEST(ConfigTest, WriterKeepsEveryFieldAndOnlyTheSentenceTypesOwn) {
  ModelConfig c;
  c.trained = true;
  c.description = "d";
  c.architecture.latent_dim = 64;
  c.architecture.cross_heads = 2;
  c.architecture.cross_head_dim = 48;
  c.architecture.self_heads = 4;
  c.architecture.max_frequency = 100.5;
  c.architecture.layer_norm_eps = 1e-6;
  c.placement_threshold = 0.375;
  c.sentences = {.max_words = 12, .pause_ms = 350.0};
  c.word_embeddings = {.format = "text", .path = "vectors.txt"};
  c.sentence_embeddings.seed = 18446744073709551615ULL;
  const nlohmann::json j = ModelConfigToJson(c);
  EXPECT_EQ(j["embeddings"]["sentence"],
            nlohmann::json::parse(R"({"type": "projected-word-vectors", "seed": 18446744073709551615})"));
  const ModelConfig back = ParseModelConfig(j, "round-trip");
  EXPECT_EQ(ModelConfigToJson(back), j);
  EXPECT_EQ(back.sentence_embeddings.seed, 18446744073709551615ULL);
  EXPECT_EQ(back.architecture.cross_head_dim, 48);

  c.sentence_embeddings = {.type = "precomputed", .seed = 7, .path = "sentences.jsonl"};
  EXPECT_EQ(ModelConfigToJson(c)["embeddings"]["sentence"],
            nlohmann::json::parse(R"({"type": "precomputed", "path": "sentences.jsonl"})"));
  c.sentence_embeddings = {.type = "bert", .seed = 7, .path = "sbert"};
  EXPECT_EQ(ModelConfigToJson(c)["embeddings"]["sentence"],
            nlohmann::json::parse(R"({"type": "bert", "path": "sbert"})"));
}

}  // namespace
}  // namespace gesture::predictor
