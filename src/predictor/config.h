// The model directory's config.json: architecture hyperparameters, embedding providers, thresholds.
//
// Usage:
//   auto config = gesture::predictor::LoadModelConfig("models/untrained-tiny/config.json");
//   config.architecture.num_latents;   // 8 for the tiny model, 128 in the paper
//
// Fields and an example: docs/model-format.md. Errors: "model.config" naming the file and the field.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace gesture::predictor {

// Every hyperparameter of the Perceiver-style model. Defaults are the paper's selected configuration plus the
// project's interpretation (predictor-spec.md): one input token per input number, pre-LayerNorm, FFN 4 d.
struct ArchitectureConfig {
  int sentence_dim = 384;  // h_s
  int word_dim = 100;      // e_n
  int num_latents = 128;   // N
  int latent_dim = 256;    // d
  int cross_heads = 1;
  int cross_head_dim = 256;       // inner width of cross-attention = cross_heads * cross_head_dim
  int self_heads = 8;             // head dim = latent_dim / self_heads
  int depth = 1;                  // cross-attention layers
  int self_blocks_per_depth = 1;  // self-attention blocks after each cross-attention
  int fourier_bands = 32;         // K
  double max_frequency = 484.0;   // frequencies w_k = linspace(1, max_frequency / 2, K)
  int ffn_width = 1024;           // hidden width of every FFN (4 d)
  double layer_norm_eps = 1e-5;   // PyTorch default

  // Documented limits (docs/model-format.md): every width (dims, heads, latents, ffn_width, cross_heads x
  // cross_head_dim) within [1, kMaxDim]; depth within [1, kMaxLayers], self_blocks_per_depth within
  // [0, kMaxLayers]; fourier_bands within [1, kMaxFourierBands]. The weights must also be in model.safetensors
  // (WeightCount), so no config allocates more than its file holds.
  static constexpr int kMaxDim = 65536;
  static constexpr int kMaxLayers = 1024;
  static constexpr int kMaxFourierBands = 4096;

  int input_tokens() const { return sentence_dim + word_dim; }  // M = 484
  int token_dim() const { return 2 * fourier_bands + 2; }       // C: value, sin x K, cos x K, position
  int cross_inner() const { return cross_heads * cross_head_dim; }
  int self_head_dim() const { return latent_dim / self_heads; }
  // Throws Error "model.config" naming the offending field.
  void Validate(const std::string& file = {}) const;
};

struct WordEmbeddingConfig {
  std::string format = "gwvc";                          // gwvc | word2vec-binary | text
  std::string path = "models/cache/glove-6b-100d.bin";  // relative: to the model directory, then DataRoot()
};

struct SentenceEmbeddingConfig {
  std::string type = "projected-word-vectors";  // projected-word-vectors | precomputed | bert
  uint64_t seed = 0x5EED5E27E7CE5ULL;           // projected-word-vectors only
  std::string path;                             // precomputed: JSON Lines file; bert: Hugging Face folder
};

// How utterances are cut into model inputs (text::SplitSentences): the trainer stores what its data used, so
// inference cuts sentences the same way.
struct SentenceSplitConfig {
  int max_words = 40;       // the paper's cap; longer sentences become near-equal chunks
  double pause_ms = 200.0;  // with word timings, a gap this long ends a sentence (0: pauses ignored)
};

struct ModelConfig {
  std::string format = "gesture-perceiver";
  int version = 1;
  bool trained = false;  // false: random weights, for tests only; predictions mean nothing
  std::string description;
  ArchitectureConfig architecture;
  double placement_threshold = 0.5;  // placement = probability >= threshold (the trainer calibrates it)
  SentenceSplitConfig sentences;
  WordEmbeddingConfig word_embeddings;
  SentenceEmbeddingConfig sentence_embeddings;
};

ModelConfig ParseModelConfig(const nlohmann::json& json, const std::string& file);
ModelConfig LoadModelConfig(const std::string& path);
// The same for a config.json already in memory (tests, fuzzing); `file` only names it in errors.
ModelConfig ParseModelConfigText(const std::string& text, const std::string& file);
nlohmann::json ModelConfigToJson(const ModelConfig& config);

}  // namespace gesture::predictor
