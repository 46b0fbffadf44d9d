// The Perceiver-style predictor network: weights, an immutable model, a mutable workspace, the fast batched
// forward pass and a plain reference forward of the same math.
//
// Usage:
//   PerceiverModel model(config.architecture, LoadWeights(...));   // or LoadPerceiverModel(dir), model_io.h
//   PerceiverState state(model);                                    // workspace (one word per tile and thread)
//   // one sentence (chunk): h_s [sentence_dim], e_n rows [num_words x word_dim]
//   Forward(model, state, h_s, e_n_rows, num_words, placement_probability, intensity);
//
// Math (docs/model-format.md has the exact definitions and tensor names, PyTorch conventions):
//   input p_n = (h_s, e_n), M = sentence_dim + word_dim numbers; token t = [p_t, sin(pi w_k x_t), cos(pi w_k x_t),
//   x_t] with x_t = -1 + 2t/(M-1) and w_k = linspace(1, max_frequency/2, K); Linear y = x W^T + b;
//   LayerNorm eps from the config; GELU exact (erf). Per layer: z += CrossAttn(LN(z), LN(tokens)); z += FFN(LN(z));
//   then self_blocks_per_depth x { z += SelfAttn(LN(z)); z += FFN(LN(z)) }; finally LN, mean over latents,
//   placement = sigmoid(placement_head), intensity = sigmoid(intensity_head).
//
// Speed: the words of a tile go through the network as one batch (latents stacked to [tile*N x d] for every
// projection and FFN). Word-independent work is hoisted: the first layer's latent queries once per model; the sentence
// tokens' keys/values, and in the first layer their whole attention contribution (scores, row max, exp-sum,
// weighted values, merged per word with the online-softmax rule), once per sentence; with one cross head the first
// layer and its FFN's fc1 are folded through the projections and the LayerNorm (PerceiverModel; exact algebra,
// other rounding). Threads split the words (PerceiverState). The workspace lives in PerceiverState and is sized at
// construction (one tile of words per thread); Forward allocates nothing (Eigen's GEMM may still take blocking buffers
// for large products). Every Linear layer runs on src/gemm's kernel with weights packed at model construction
// (PerceiverModel::packed()), and so do every attention product of a word's pass (its keys/values packed per word into
// the tile), so a latent row's result does not depend on how many rows a product has.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gemm/gemm.h"
#include "predictor/config.h"

namespace gesture::predictor {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVector = Eigen::Matrix<float, 1, Eigen::Dynamic>;
using ColVector = Eigen::Matrix<float, Eigen::Dynamic, 1>;

struct LinearWeights {
  Matrix weight;   // [out, in], as nn.Linear
  RowVector bias;  // [out]
};
struct LayerNormWeights {
  RowVector weight, bias;  // [features]
};
struct CrossAttentionWeights {
  LayerNormWeights norm_latents, norm_inputs;
  LinearWeights q_proj, k_proj, v_proj, out_proj;
};
struct SelfAttentionWeights {
  LayerNormWeights norm;
  LinearWeights q_proj, k_proj, v_proj, out_proj;
};
struct FeedForwardWeights {
  LayerNormWeights norm;
  LinearWeights fc1, fc2;
};
struct SelfBlockWeights {
  SelfAttentionWeights attn;
  FeedForwardWeights ffn;
};
struct LayerWeights {
  CrossAttentionWeights cross_attn;
  FeedForwardWeights cross_ffn;
  std::vector<SelfBlockWeights> self_blocks;
};
struct PerceiverWeights {
  Matrix latents;  // [N, d]
  std::vector<LayerWeights> layers;
  LayerNormWeights final_norm;
  LinearWeights placement_head, intensity_head;  // [1, d], [1]
};

// Zero-filled weights with the shapes `config` implies.
PerceiverWeights AllocateWeights(const ArchitectureConfig& config);
// How many floats AllocateWeights(config) holds, computed without allocating (a double: exact below 2^53, and
// no int overflow for any config within the documented limits). Loaders compare it with the weight file first.
double WeightCount(const ArchitectureConfig& config);

// Every tensor with its PyTorch state_dict name ("layers.0.cross_attn.q_proj.weight") and shape, in a fixed order.
using TensorVisitor = std::function<void(const std::string& name, const std::vector<int64_t>& shape, float* data)>;
void ForEachTensor(PerceiverWeights& weights, const ArchitectureConfig& config, const TensorVisitor& visit);

// Deterministic random weights (untrained models, tests): Linear weights and biases uniform in
// +-1/sqrt(in_features) (PyTorch's default bound), LayerNorm weight 1 +- 0.1 and bias +- 0.1, latents +- 0.5.
PerceiverWeights RandomWeights(const ArchitectureConfig& config, uint64_t seed);

// Every Linear weight of Forward's path packed once for gemm::LinearForward (src/gemm/gemm.h), mirroring
// PerceiverWeights; biases stay in PerceiverWeights. first_value_out packs PerceiverModel::first_value_out().
struct PackedFeedForward {
  gemm::PackedWeights fc1, fc2;
};
struct PackedSelfBlock {
  gemm::PackedWeights q_proj;  // W_q / sqrt(head_dim): the scores' scale folded in
  RowVector q_bias;            // b_q / sqrt(head_dim)
  gemm::PackedWeights k_proj, v_proj, out_proj;
  PackedFeedForward ffn;
};
struct PackedLayer {
  gemm::PackedWeights q_proj;  // W_q / sqrt(cross_head_dim), as the self blocks' (layers after the first use it)
  RowVector q_bias;            // b_q / sqrt(cross_head_dim)
  gemm::PackedWeights k_proj, v_proj, out_proj;
  PackedFeedForward cross_ffn;
  std::vector<PackedSelfBlock> self_blocks;
};
struct PackedPerceiver {
  std::vector<PackedLayer> layers;
  // One cross head only: W_o W_v [d x C] and the folded FFN product P [f x C] (PerceiverModel). The first layer's
  // q/k/v/out projections and its FFN's fc1 are then not packed (the folded path never multiplies with them).
  gemm::PackedWeights first_value_out, first_hidden_tokens;
};

class PerceiverModel {
 public:
  // Throws Error "model.shape" when a weight does not match the config.
  PerceiverModel(ArchitectureConfig config, PerceiverWeights weights);

  const ArchitectureConfig& config() const { return config_; }
  const PerceiverWeights& weights() const { return weights_; }
  // [M x (2K + 1)]: sin x K, cos x K, position, of each input token.
  const Matrix& position_features() const { return positions_; }
  // First layer's queries LN(latents) W_q^T + b_q, pre-scaled by 1/sqrt(cross_head_dim): [N x cross_inner].
  const Matrix& first_queries() const { return first_queries_; }
  // With one cross head, the first layer's word attention folded through the projections (exact algebra, other
  // rounding): scores = first_query_keys LN(tokens)^T + first_query_bias, values already through out_proj:
  // (first_queries W_k) [N x C], (first_queries b_k) [N], (W_o W_v) [d x C], W_o b_v [d]. Empty otherwise.
  const Matrix& first_query_keys() const { return first_query_keys_; }
  const ColVector& first_query_bias() const { return first_query_bias_; }
  const Matrix& first_value_out() const { return first_value_out_; }
  const RowVector& first_value_out_bias() const { return first_value_out_bias_; }
  // With one cross head the first layer's output per latent is z1_i = first_latents_out_i + Y_i (W_o W_v)^T, Y_i the
  // attention-weighted mean of the normalized tokens ([C] numbers), so its FFN's first product folds through the
  // LayerNorm as well (exact algebra: the norm's centring is linear, its 1/sigma a per-row scale):
  // fc1(LN(z1_i)) = (first_hidden_latents_i + Y_i P^T) / sigma_i + first_hidden_bias, with G = W1 diag(gamma),
  // P = G C (W_o W_v) [f x C] (packed().first_hidden_tokens), first_hidden_latents = (C z0') G^T [N x f] and
  // first_hidden_bias = W1 beta + b1, C the centring of d numbers. Empty otherwise.
  const Matrix& first_latents_out() const { return first_latents_out_; }
  const Matrix& first_hidden_latents() const { return first_hidden_latents_; }
  const RowVector& first_hidden_bias() const { return first_hidden_bias_; }
  // The weights above packed for the GEMM kernel (what Forward multiplies with).
  const PackedPerceiver& packed() const { return packed_; }

 private:
  ArchitectureConfig config_;
  PerceiverWeights weights_;
  Matrix positions_;
  Matrix first_queries_;
  Matrix first_query_keys_;
  ColVector first_query_bias_;
  Matrix first_value_out_;
  RowVector first_value_out_bias_;
  Matrix first_latents_out_;
  Matrix first_hidden_latents_;
  RowVector first_hidden_bias_;
  PackedPerceiver packed_;
};

// The workspace of Forward. One per caller (Forward is not re-entrant on one state); reusable for any number of
// sentences of any length. Forward runs on min(Eigen::nbThreads(), threads()) threads: the sentence part is split
// across them, then the threads take the words one at a time and pass each through the network on their own tile
// workspace (one parallel region, two barriers per call; the matrix products inside run single-threaded). The
// last `threads` words of a call are cut into (segment, half of the latents) tasks that any thread may take, so
// a thread out of words helps with a word still running instead of waiting for it: a word's latent rows are
// independent except in self-attention's core, where the segments meet. Measured on 2 threads, without and with
// the split: the threads' end times ~1.1 and ~0.25 ms apart; 20 words 19.9 and 19.5 ms; one word 1.90 and
// 1.13 ms, three 3.88 and 3.16 ms. Results are those of one thread, bit for bit. With tile_words > 1 each claim
// is a tile of that many words instead (no split). Default one word per tile: its FFN hidden layer (128 latents x
// 1040 floats, 0.5 MiB) stays in a Zen 5 core's 1 MiB L2; measured on 2 threads, 20 words, medians of 6
// alternations: tiles of 1 word 18.9-20.8 ms, 2 words 20.1-21.4, 4 words 19.9-22.9 (1 thread: within noise).
inline constexpr int kDefaultTileWords = 1;

class PerceiverState {
 public:
  // threads 0: as many tile workspaces as OpenMP/Eigen may use (max(omp_get_max_threads(), Eigen::nbThreads())).
  explicit PerceiverState(const PerceiverModel& model, int tile_words = kDefaultTileWords, int threads = 0);
  int tile_words() const { return tile_words_; }
  int threads() const { return static_cast<int>(tiles_.size()); }

  // One thread's activations for a tile of words ([tile*N x ...] rows) and its attention scratch. Latents,
  // queries, keys, values and partial are also the slot of a word whose rows several threads share (Forward).
  struct Tile {
    Matrix word_tokens, word_normed, word_keys, word_values;  // [T*E x C | I]
    Matrix latents, normed, queries, keys, values, attention, hidden;
    Matrix keys_odd, values_odd;  // the odd self-attention blocks' (with more than one block)
    Matrix partial;               // [2 x d] the mean pool's sums over latent rows [0, N/2) and [N/2, N) of one word
    Matrix scores;
    ColVector row_max, row_scale, row_sum;
    ColVector inv_std;           // [T*N] 1/sigma of each latent row (the folded first FFN)
    std::vector<float> operand;  // one attention operand (keys, values) packed for gemm (gemm::Pack), +64 B slack
  };

 private:
  friend void Forward(const PerceiverModel&, PerceiverState&, std::span<const float>, const float*, int,
                      std::span<float>, std::span<float>);

  // Forward's words on several threads: a shared word counter, and per thread a word whose tasks (segment x half
  // of the latent rows) any thread may claim (perceiver_scheduler.cc, RunWordsSplittingTheLast).
  struct Split {
    std::atomic<int64_t> claim{kNoWord};  // (word << 32) | next task to claim; word -1: none published
    std::atomic<int> done{0};             // tasks finished
    static constexpr int64_t kNoWord = -(int64_t{1} << 32);
    static int Word(int64_t claim) { return static_cast<int>(claim >> 32); }
    static int Task(int64_t claim) { return static_cast<int>(claim & 0xFFFFFFFF); }
  };
  struct WordQueue {
    std::atomic<int> next_word{0}, published{0};
    std::unique_ptr<Split[]> splits;
  };
  void RunWordsSplittingTheLast(const PerceiverModel& model, int tid, int nt, const float* words, int num_words,
                                float* placement_probability, float* intensity);

  int tile_words_ = 0;
  std::unique_ptr<WordQueue> queue_;  // behind a pointer: the state stays movable
  // per sentence
  Matrix sentence_tokens_;
  std::vector<Matrix> sentence_normed_;                  // per (layer, K|V) job [S x C]
  std::vector<Matrix> sentence_keys_, sentence_values_;  // per layer [S x I]
  Matrix first_max_, first_sum_;                         // [N x cross_heads]
  Matrix first_weighted_values_;                         // [N x I]; one cross head: the sentence part of Y,
                                                         // exp(S_s - m_s) LN(T_s) [N x C] (PerceiverModel)
  // one cross head: LN(T_s) packed for the kernel once per call, as the keys of the folded scores and transposed
  // as the values of Y (the sentence attention's two products)
  std::vector<float> sentence_operands_;
  gemm::PackedView sentence_score_operand_, sentence_value_operand_;
  std::vector<Tile> tiles_;  // one per thread
};

// One sentence (at most 40 words in the paper, any number here): h_s = `sentence` [sentence_dim], e_n rows
// `words` [num_words x word_dim] row-major. Writes num_words placement probabilities and intensities.
void Forward(const PerceiverModel& model, PerceiverState& state, std::span<const float> sentence, const float* words,
             int num_words, std::span<float> placement_probability, std::span<float> intensity);

// The straightforward computation, word by word, with nothing cached or merged: inputs [W x M] rows p_n =
// (h_s, e_n); returns [W x 2] (placement probability, intensity). For tests and the trainer's cross-check.
Matrix ReferenceForward(const PerceiverModel& model, const Matrix& inputs);

// Matrix-product FLOPs per word (2 per multiply-add; LayerNorm, softmax, GELU not counted).
struct FlopCount {
  double model = 0.0;     // the network as defined (what ReferenceForward computes)
  double executed = 0.0;  // what Forward computes: sentence work shared by `words_per_sentence` words, the first
                          // layer folded when it has one cross head (per-model precomputation not counted)
};
FlopCount CountFlops(const ArchitectureConfig& config, int words_per_sentence);

}  // namespace gesture::predictor
