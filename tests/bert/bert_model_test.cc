#include "bert/bert_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace gesture::bert {
namespace {

using testing::CaughtError;
using testing::ErrorId;

BertConfig Small() {
  BertConfig c;
  c.vocab_size = 20;
  c.hidden_size = 8;
  c.num_hidden_layers = 2;
  c.num_attention_heads = 2;
  c.intermediate_size = 16;
  c.max_position_embeddings = 10;
  return c;
}

TEST(BertModelTest, ParsesHuggingFaceConfig) {
  const nlohmann::json j = {{"model_type", "bert"},      {"hidden_act", "gelu"},           {"vocab_size", 30522},
                            {"hidden_size", 384},        {"num_hidden_layers", 6},         {"num_attention_heads", 12},
                            {"intermediate_size", 1536}, {"max_position_embeddings", 512}, {"type_vocab_size", 2},
                            {"layer_norm_eps", 1e-12}};
  const BertConfig c = ParseBertConfig(j, "config.json");
  EXPECT_EQ(c.hidden_size, 384);
  EXPECT_EQ(c.head_dim(), 32);
  EXPECT_EQ(c.intermediate_size, 1536);
  EXPECT_DOUBLE_EQ(c.layer_norm_eps, 1e-12);

  auto with = [&](const char* key, nlohmann::json value) {
    nlohmann::json k = j;
    k[key] = value;
    return CaughtError([&] { ParseBertConfig(k, "config.json"); });
  };
  EXPECT_EQ(with("hidden_act", "gelu_new").id(), "bert.config");  // the tanh approximation: not this model
  EXPECT_EQ(with("model_type", "roberta").id(), "bert.config");
  const Error heads = with("num_attention_heads", 5);
  EXPECT_EQ(heads.id(), "bert.config");
  EXPECT_EQ(heads.where().field, "num_attention_heads");
  EXPECT_EQ(with("hidden_size", "384").where().field, "hidden_size");
  nlohmann::json missing = j;
  missing.erase("intermediate_size");
  EXPECT_EQ(CaughtError([&] { ParseBertConfig(missing, "c"); }).where().field, "intermediate_size");
}

TEST(BertModelTest, TensorRoundTripAndHuggingFaceNames) {
  const BertConfig c = Small();
  const BertWeights w = RandomBertWeights(c, 7);
  const tensor::TensorMap t = BertWeightsToTensors(w, c);
  EXPECT_EQ(t.size(), 5u + 16u * 2u);
  EXPECT_EQ(t.at("embeddings.word_embeddings.weight").shape, (std::vector<int64_t>{20, 8}));
  EXPECT_EQ(t.at("encoder.layer.1.intermediate.dense.weight").shape, (std::vector<int64_t>{16, 8}));
  EXPECT_EQ(t.at("encoder.layer.0.output.dense.weight").shape, (std::vector<int64_t>{8, 16}));
  // PyTorch Linear weight [out, in] row-major: element (o, i) at o * in + i.
  EXPECT_EQ(t.at("encoder.layer.0.intermediate.dense.weight").values[3 * 8 + 5], w.layers[0].ffn_in(3, 5));
  EXPECT_EQ(t.at("encoder.layer.1.attention.self.key.weight").values[2 * 8 + 1], w.layers[1].qkv(8 + 2, 1));
  EXPECT_EQ(t.at("embeddings.word_embeddings.weight").values[4 * 8 + 6], w.word(6, 4));

  const BertModel a(c, w), b(c, BertWeightsFromTensors(t, c, "m"));
  const std::vector<int> ids = {1, 5, 7, 2};
  std::vector<float> va(8), vb(8);
  a.Encode(ids, va);
  b.Encode(ids, vb);
  EXPECT_EQ(va, vb);
  double norm = 0;
  for (float v : va) norm += double(v) * v;
  EXPECT_NEAR(std::sqrt(norm), 1.0, 1e-6);
  // Word order matters (position embeddings and attention), unlike a bag of words.
  std::vector<float> swapped(8);
  a.Encode(std::vector<int>{1, 7, 5, 2}, swapped);
  EXPECT_NE(va, swapped);
}

TEST(BertModelTest, MissingAndMisshapenTensorsNameTheTensorAndShapes) {
  const BertConfig c = Small();
  const tensor::TensorMap good = BertWeightsToTensors(RandomBertWeights(c, 1), c);

  tensor::TensorMap missing = good;
  missing.erase("encoder.layer.1.attention.output.LayerNorm.bias");
  const Error m = CaughtError([&] { BertWeightsFromTensors(missing, c, "model.safetensors"); });
  EXPECT_EQ(m.id(), "bert.missing_tensor");
  EXPECT_NE(m.message().find("encoder.layer.1.attention.output.LayerNorm.bias"), std::string::npos) << m.message();
  EXPECT_EQ(m.where().file, "model.safetensors");

  tensor::TensorMap shape = good;
  shape["encoder.layer.0.intermediate.dense.weight"].shape = {8, 16};
  const Error s = CaughtError([&] { BertWeightsFromTensors(shape, c, "model.safetensors"); });
  EXPECT_EQ(s.id(), "bert.shape");
  EXPECT_NE(s.message().find("encoder.layer.0.intermediate.dense.weight"), std::string::npos);
  EXPECT_NE(s.message().find("has shape [8, 16], expected [16, 8]"), std::string::npos) << s.message();

  tensor::TensorMap nan = good;
  nan["embeddings.LayerNorm.weight"].values[3] = std::nanf("");
  EXPECT_EQ(ErrorId([&] { BertWeightsFromTensors(nan, c, "m"); }), "bert.nonfinite");

  // "bert."-prefixed checkpoints (BertForPreTraining and the like) load the same; unrelated tensors are ignored.
  tensor::TensorMap prefixed;
  for (const auto& [name, t] : good) prefixed["bert." + name] = t;
  prefixed["cls.predictions.bias"] = {.shape = {20}, .values = std::vector<float>(20)};
  const BertModel a(c, BertWeightsFromTensors(good, c, "m")), b(c, BertWeightsFromTensors(prefixed, c, "m"));
  std::vector<float> va(8), vb(8);
  a.Encode(std::vector<int>{2, 3}, va);
  b.Encode(std::vector<int>{2, 3}, vb);
  EXPECT_EQ(va, vb);
}

TEST(BertModelTest, RejectsBadInput) {
  const BertConfig c = Small();
  const BertModel model(c, RandomBertWeights(c, 2));
  std::vector<float> out(8);
  EXPECT_EQ(ErrorId([&] { model.Encode(std::vector<int>{}, out); }), "bert.input");
  EXPECT_EQ(ErrorId([&] { model.Encode(std::vector<int>(11, 1), out); }), "bert.input");  // > max positions
  EXPECT_EQ(ErrorId([&] { model.Encode(std::vector<int>{20}, out); }), "bert.input");     // id >= vocab_size
  std::vector<float> short_out(7);
  EXPECT_EQ(ErrorId([&] { model.Encode(std::vector<int>{1}, short_out); }), "bert.input");
}

}  // namespace
}  // namespace gesture::bert
