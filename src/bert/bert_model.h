// A BERT encoder (the MiniLM family: all-MiniLM-L6-v2 and relatives) in Eigen, with the sentence-transformers
// head: mean pooling over the tokens, then L2 normalisation (docs/embeddings.md).
//
// Usage:
//   auto config = gesture::bert::LoadBertConfig("models/all-MiniLM-L6-v2/config.json");
//   auto file = gesture::tensor::ReadSafetensors("models/all-MiniLM-L6-v2/model.safetensors");
//   gesture::bert::BertModel model(config, gesture::bert::BertWeightsFromTensors(file.tensors, config, path));
//   std::vector<float> v(model.dim());
//   model.Encode(token_ids, v);     // ids from WordPieceTokenizer::Encode
//
// Forward (post-LN, as Hugging Face BertModel; token type 0 everywhere, one unpadded sequence so the attention
// mask is all ones): x_t = LN(word[id_t] + position[t] + token_type[0]); per layer
// a = LN(x + O(MultiHead(Qx, Kx, Vx))) with softmax(q k^T / sqrt(head_dim)), x = LN(a + W2 GELU(W1 a)) with the
// exact GELU 0.5 z (1 + erf(z / sqrt 2)); pooled = mean_t x_t, output = pooled / max(||pooled||, 1e-12).
// The four weight products of each layer run in PackedLinear (weights packed once, in the constructor).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "bert/packed_linear.h"
#include "tensor/safetensors.h"

namespace gesture::bert {

// config.json of a Hugging Face BERT folder. Defaults: all-MiniLM-L6-v2.
struct BertConfig {
  int vocab_size = 30522;
  int hidden_size = 384;
  int num_hidden_layers = 6;
  int num_attention_heads = 12;
  int intermediate_size = 1536;
  int max_position_embeddings = 512;
  int type_vocab_size = 2;
  double layer_norm_eps = 1e-12;

  int head_dim() const { return hidden_size / num_attention_heads; }
  // Throws "bert.config" naming the field.
  void Validate(const std::string& file = {}) const;
};

// Reads the fields above; "model_type" must be "bert" when given, "hidden_act" "gelu" (the exact GELU).
// Errors "bert.config" naming the file and field.
BertConfig ParseBertConfig(const nlohmann::json& json, const std::string& file);
BertConfig LoadBertConfig(const std::string& path);

struct BertLayerWeights {
  Eigen::MatrixXf qkv;       // [3H x H]: query, key, value weights stacked (each [out x in] as PyTorch)
  Eigen::VectorXf qkv_bias;  // [3H]
  Eigen::MatrixXf attn_out;  // [H x H]
  Eigen::VectorXf attn_out_bias, attn_norm_weight, attn_norm_bias;
  Eigen::MatrixXf ffn_in;  // [I x H]
  Eigen::VectorXf ffn_in_bias;
  Eigen::MatrixXf ffn_out;  // [H x I]
  Eigen::VectorXf ffn_out_bias, out_norm_weight, out_norm_bias;
};

struct BertWeights {
  Eigen::MatrixXf word;        // [H x vocab]: column = one token's embedding
  Eigen::MatrixXf position;    // [H x max_positions]
  Eigen::MatrixXf token_type;  // [H x type_vocab]
  Eigen::VectorXf embed_norm_weight, embed_norm_bias;
  std::vector<BertLayerWeights> layers;
};

// The Hugging Face tensor names (embeddings.word_embeddings.weight, encoder.layer.N.attention.self.query.weight,
// ... : docs/embeddings.md), optionally all prefixed with "bert.". Other tensors (pooler, position_ids) are
// ignored. Errors: "bert.missing_tensor" (names it), "bert.shape" (names it, the expected and the found shape),
// "bert.nonfinite"; all name `file`.
BertWeights BertWeightsFromTensors(const tensor::TensorMap& tensors, const BertConfig& config, const std::string& file);
// Inverse of BertWeightsFromTensors (no prefix): every tensor under its Hugging Face name, F32.
tensor::TensorMap BertWeightsToTensors(const BertWeights& weights, const BertConfig& config);
// Deterministic random weights of the config's shapes (benchmarks and tests): N(0, scale^2) matrices and
// embeddings, LayerNorm weights 1 + N(0, 0.1^2), biases N(0, 0.1^2).
BertWeights RandomBertWeights(const BertConfig& config, uint64_t seed, float scale = 0.05f);

class BertModel {
 public:
  BertModel(BertConfig config, BertWeights weights);
  int dim() const { return config_.hidden_size; }
  const BertConfig& config() const { return config_; }

  // The last layer's hidden states, [H x tokens]. ids: 1 .. max_position_embeddings token ids < vocab_size.
  // Errors "bert.input" otherwise.
  Eigen::MatrixXf HiddenStates(std::span<const int> ids) const;
  // Mean-pooled, L2-normalised sentence vector (dim() numbers).
  void Encode(std::span<const int> ids, std::span<float> out) const;

 private:
  struct PackedLayer {
    PackedLinear qkv, attn_out, ffn_in, ffn_out;
  };
  BertConfig config_;
  BertWeights weights_;  // embeddings and LayerNorms; the layers' matrices live in packed_
  std::vector<PackedLayer> packed_;
};

}  // namespace gesture::bert
