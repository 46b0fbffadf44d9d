#include "predictor/perceiver.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include "core/error.h"
#include "predictor/row_math.h"

#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__x86_64__) || defined(_M_X64)
#include <immintrin.h>
#endif

namespace gesture::predictor {
namespace {

int MaxThreads() {
#ifdef _OPENMP
  return std::max(omp_get_max_threads(), Eigen::nbThreads());
#else
  return 1;
#endif
}

uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

float Uniform(uint64_t& state, float bound) {
  const float u = static_cast<float>(SplitMix64(state) >> 40) * (1.0f / 16777216.0f);
  return (2.0f * u - 1.0f) * bound;
}

void AllocLinear(LinearWeights& l, int out, int in) {
  l.weight = Matrix::Zero(out, in);
  l.bias = RowVector::Zero(out);
}
void AllocNorm(LayerNormWeights& n, int features) {
  n.weight = RowVector::Ones(features);
  n.bias = RowVector::Zero(features);
}
void AllocFfn(FeedForwardWeights& f, int d, int hidden) {
  AllocNorm(f.norm, d);
  AllocLinear(f.fc1, hidden, d);
  AllocLinear(f.fc2, d, hidden);
}

// --- building blocks shared by both forwards --------------------------------------------------------------------

// Row-major blocks (rows contiguous), row by row through row_math.h.
template <typename In, typename Out>
void LayerNormRows(const In& x, const LayerNormWeights& w, float eps, Out&& out) {
  const int cols = static_cast<int>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    rows::LayerNorm(x.row(r).data(), cols, w.weight.data(), w.bias.data(), eps, out.row(r).data());
}

template <typename In, typename Out>
void LinearRows(const In& x, const LinearWeights& l, Out&& out) {
  out.noalias() = x * l.weight.transpose();
  out.rowwise() += l.bias;
}

template <typename M>
void GeluInPlace(M&& x) {
  const int cols = static_cast<int>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) rows::GeluInPlace(x.row(r).data(), cols);
}

// x.row(r) /= divisors(r)
template <typename M, typename V>
void DivideRows(M&& x, const V& divisors) {
  const int cols = static_cast<int>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) rows::Scale(x.row(r).data(), cols, 1.0f / divisors(r));
}


// s = exp(s - rowmax), row_max and row_sum = each row's maximum and the sum of its new values: the softmax without
// the division, which callers apply to the (narrower) product P V instead.
template <typename M, typename V>
void ExpRowsInPlace(M&& s, V& row_max, V& row_sum) {
  const int cols = static_cast<int>(s.cols());
  for (Eigen::Index r = 0; r < s.rows(); ++r) {
    float* row = s.row(r).data();
    row_max(r) = rows::Max(row, cols);
    row_sum(r) = rows::ExpShiftedInPlace(row, cols, row_max(r));
  }
}

template <typename M, typename V>
void SoftmaxRowsInPlace(M&& s, V& row_max, V& row_sum) {
  ExpRowsInPlace(s, row_max, row_sum);
  DivideRows(s, row_sum);
}

void CheckShape(const std::string& name, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows, Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols)
    throw Error("model.shape", name + " is [" + std::to_string(rows) + ", " + std::to_string(cols) + "], expected [" +
                                   std::to_string(want_rows) + ", " + std::to_string(want_cols) + "]",
                {.field = name});
}

Matrix PositionFeatures(const ArchitectureConfig& c) {
  const int m = c.input_tokens(), k = c.fourier_bands;
  Matrix f(m, 2 * k + 1);
  for (int t = 0; t < m; ++t) {
    const double x = m == 1 ? 0.0 : -1.0 + 2.0 * t / (m - 1);
    for (int b = 0; b < k; ++b) {
      const double w = k == 1 ? 1.0 : 1.0 + (c.max_frequency / 2.0 - 1.0) * b / (k - 1);
      f(t, b) = static_cast<float>(std::sin(std::numbers::pi * w * x));
      f(t, k + b) = static_cast<float>(std::cos(std::numbers::pi * w * x));
    }
    f(t, 2 * k) = static_cast<float>(x);
  }
  return f;
}

}  // namespace

PerceiverWeights AllocateWeights(const ArchitectureConfig& c) {
  PerceiverWeights w;
  const int d = c.latent_dim, inner = c.cross_inner(), tokens = c.token_dim();
  w.latents = Matrix::Zero(c.num_latents, d);
  w.layers.resize(static_cast<size_t>(c.depth));
  for (auto& layer : w.layers) {
    auto& x = layer.cross_attn;
    AllocNorm(x.norm_latents, d);
    AllocNorm(x.norm_inputs, tokens);
    AllocLinear(x.q_proj, inner, d);
    AllocLinear(x.k_proj, inner, tokens);
    AllocLinear(x.v_proj, inner, tokens);
    AllocLinear(x.out_proj, d, inner);
    AllocFfn(layer.cross_ffn, d, c.ffn_width);
    layer.self_blocks.resize(static_cast<size_t>(c.self_blocks_per_depth));
    for (auto& block : layer.self_blocks) {
      AllocNorm(block.attn.norm, d);
      AllocLinear(block.attn.q_proj, d, d);
      AllocLinear(block.attn.k_proj, d, d);
      AllocLinear(block.attn.v_proj, d, d);
      AllocLinear(block.attn.out_proj, d, d);
      AllocFfn(block.ffn, d, c.ffn_width);
    }
  }
  AllocNorm(w.final_norm, d);
  AllocLinear(w.placement_head, 1, d);
  AllocLinear(w.intensity_head, 1, d);
  return w;
}

double WeightCount(const ArchitectureConfig& c) {
  const double d = c.latent_dim, inner = static_cast<double>(c.cross_heads) * c.cross_head_dim, tokens = c.token_dim();
  auto linear = [](double out, double in) { return out * in + out; };
  auto norm = [](double features) { return 2.0 * features; };
  auto ffn = [&](double hidden) { return norm(d) + linear(hidden, d) + linear(d, hidden); };
  const double cross = norm(d) + norm(tokens) + linear(inner, d) + 2.0 * linear(inner, tokens) + linear(d, inner) +
                       ffn(c.ffn_width);
  const double self = norm(d) + 4.0 * linear(d, d) + ffn(c.ffn_width);
  return static_cast<double>(c.num_latents) * d + c.depth * (cross + c.self_blocks_per_depth * self) + norm(d) +
         2.0 * linear(1, d);
}

void ForEachTensor(PerceiverWeights& w, const ArchitectureConfig& c, const TensorVisitor& visit) {
  auto matrix = [&](const std::string& name, Matrix& m) { visit(name, {m.rows(), m.cols()}, m.data()); };
  auto vector = [&](const std::string& name, RowVector& v) { visit(name, {v.cols()}, v.data()); };
  auto linear = [&](const std::string& name, LinearWeights& l) {
    matrix(name + ".weight", l.weight);
    vector(name + ".bias", l.bias);
  };
  auto norm = [&](const std::string& name, LayerNormWeights& n) {
    vector(name + ".weight", n.weight);
    vector(name + ".bias", n.bias);
  };
  auto ffn = [&](const std::string& name, FeedForwardWeights& f) {
    norm(name + ".norm", f.norm);
    linear(name + ".fc1", f.fc1);
    linear(name + ".fc2", f.fc2);
  };
  (void)c;
  matrix("latents", w.latents);
  for (size_t l = 0; l < w.layers.size(); ++l) {
    const std::string p = "layers." + std::to_string(l) + ".";
    auto& x = w.layers[l].cross_attn;
    norm(p + "cross_attn.norm_latents", x.norm_latents);
    norm(p + "cross_attn.norm_inputs", x.norm_inputs);
    linear(p + "cross_attn.q_proj", x.q_proj);
    linear(p + "cross_attn.k_proj", x.k_proj);
    linear(p + "cross_attn.v_proj", x.v_proj);
    linear(p + "cross_attn.out_proj", x.out_proj);
    ffn(p + "cross_ffn", w.layers[l].cross_ffn);
    for (size_t b = 0; b < w.layers[l].self_blocks.size(); ++b) {
      const std::string q = p + "self_blocks." + std::to_string(b) + ".";
      auto& block = w.layers[l].self_blocks[b];
      norm(q + "attn.norm", block.attn.norm);
      linear(q + "attn.q_proj", block.attn.q_proj);
      linear(q + "attn.k_proj", block.attn.k_proj);
      linear(q + "attn.v_proj", block.attn.v_proj);
      linear(q + "attn.out_proj", block.attn.out_proj);
      ffn(q + "ffn", block.ffn);
    }
  }
  norm("final_norm", w.final_norm);
  linear("placement_head", w.placement_head);
  linear("intensity_head", w.intensity_head);
}

PerceiverWeights RandomWeights(const ArchitectureConfig& c, uint64_t seed) {
  PerceiverWeights w = AllocateWeights(c);
  uint64_t state = seed;
  int64_t in_features = 1;  // of the last Linear weight visited; its bias follows it in visit order
  ForEachTensor(w, c, [&](const std::string& name, const std::vector<int64_t>& shape, float* data) {
    const int64_t count = shape.size() == 2 ? shape[0] * shape[1] : shape[0];
    const bool is_norm = name.find("norm") != std::string::npos;
    const bool is_bias = name.size() > 5 && name.compare(name.size() - 5, 5, ".bias") == 0;
    float bound = 0.5f, offset = 0.0f;
    if (is_norm) {
      bound = 0.1f;
      offset = is_bias ? 0.0f : 1.0f;
    } else if (name != "latents") {
      if (!is_bias) in_features = shape[1];
      bound = 1.0f / std::sqrt(static_cast<float>(in_features));
    }
    for (int64_t i = 0; i < count; ++i) data[i] = offset + Uniform(state, bound);
  });
  return w;
}

PerceiverModel::PerceiverModel(ArchitectureConfig config, PerceiverWeights weights)
    : config_(std::move(config)), weights_(std::move(weights)) {
  config_.Validate();
  // shapes against a freshly allocated reference
  PerceiverWeights expected = AllocateWeights(config_);
  if (weights_.layers.size() != expected.layers.size())
    throw Error("model.shape", "weights have " + std::to_string(weights_.layers.size()) + " layers, config depth is " +
                                   std::to_string(expected.layers.size()));
  for (size_t l = 0; l < expected.layers.size(); ++l) {
    if (weights_.layers[l].self_blocks.size() != expected.layers[l].self_blocks.size())
      throw Error("model.shape", "layer " + std::to_string(l) + " has the wrong number of self-attention blocks");
  }
  std::vector<std::pair<std::string, std::vector<int64_t>>> want;
  ForEachTensor(expected, config_, [&](const std::string& n, const std::vector<int64_t>& s, float*) { want.emplace_back(n, s); });
  size_t i = 0;
  ForEachTensor(weights_, config_, [&](const std::string& n, const std::vector<int64_t>& s, float*) {
    const auto& [wn, ws] = want[i++];
    if (s != ws) {
      CheckShape(n, s.size() == 2 ? s[0] : 1, s.size() == 2 ? s[1] : s[0], ws.size() == 2 ? ws[0] : 1,
                 ws.size() == 2 ? ws[1] : ws[0]);
    }
    (void)wn;
  });

  positions_ = PositionFeatures(config_);
  const auto& x = weights_.layers[0].cross_attn;
  Matrix normed(config_.num_latents, config_.latent_dim);
  LayerNormRows(weights_.latents, x.norm_latents, static_cast<float>(config_.layer_norm_eps), normed);
  first_queries_.resize(config_.num_latents, config_.cross_inner());
  LinearRows(normed, x.q_proj, first_queries_);
  first_queries_ *= 1.0f / std::sqrt(static_cast<float>(config_.cross_head_dim));
  Matrix first_hidden_tokens;  // packed below
  if (config_.cross_heads == 1) {
    first_query_keys_ = first_queries_ * x.k_proj.weight;                       // [N x C]
    first_query_bias_ = first_queries_ * x.k_proj.bias.transpose();             // [N]
    first_value_out_ = x.out_proj.weight * x.v_proj.weight;                     // [d x C]
    first_value_out_bias_ = x.v_proj.bias * x.out_proj.weight.transpose();      // [d]
    first_latents_out_ = weights_.latents;                                      // z0' = z0 + b_o + W_o b_v
    first_latents_out_.rowwise() += x.out_proj.bias + first_value_out_bias_;
    // The first FFN's fc1 through its LayerNorm (header), in double: G = W1 diag(gamma); rows of z0' centred;
    // columns of W_o W_v centred over the d features.
    using MatrixD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const auto& f = weights_.layers[0].cross_ffn;
    const MatrixD g = f.fc1.weight.cast<double>() * f.norm.weight.cast<double>().asDiagonal();  // [f x d]
    MatrixD z0 = first_latents_out_.cast<double>();
    z0.colwise() -= z0.rowwise().mean();
    first_hidden_latents_ = (z0 * g.transpose()).cast<float>();                                  // [N x f]
    MatrixD value_out = first_value_out_.cast<double>();
    value_out.rowwise() -= value_out.colwise().mean();
    first_hidden_tokens = (g * value_out).cast<float>();                                        // [f x C]
    first_hidden_bias_ =
        (f.norm.bias.cast<double>() * f.fc1.weight.cast<double>().transpose() + f.fc1.bias.cast<double>()).cast<float>();
  }
  auto pack = [](const Matrix& w) {
    return gemm::PackedWeights(w.data(), static_cast<int>(w.rows()), static_cast<int>(w.cols()), static_cast<int>(w.cols()));
  };
  const bool folded = config_.cross_heads == 1;
  for (size_t l = 0; l < weights_.layers.size(); ++l) {
    const auto& layer = weights_.layers[l];
    const auto& a = layer.cross_attn;
    PackedLayer& p = packed_.layers.emplace_back();
    if (!(l == 0 && folded)) {
      const float cross_query_scale = 1.0f / std::sqrt(static_cast<float>(config_.cross_head_dim));
      p.q_proj = pack(a.q_proj.weight * cross_query_scale);
      p.q_bias = a.q_proj.bias * cross_query_scale;
      p.k_proj = pack(a.k_proj.weight);
      p.v_proj = pack(a.v_proj.weight);
      p.out_proj = pack(a.out_proj.weight);
      p.cross_ffn.fc1 = pack(layer.cross_ffn.fc1.weight);
    }
    p.cross_ffn.fc2 = pack(layer.cross_ffn.fc2.weight);
    const float query_scale = 1.0f / std::sqrt(static_cast<float>(config_.self_head_dim()));
    for (const auto& block : layer.self_blocks)
      p.self_blocks.push_back({pack(block.attn.q_proj.weight * query_scale), block.attn.q_proj.bias * query_scale,
                               pack(block.attn.k_proj.weight), pack(block.attn.v_proj.weight),
                               pack(block.attn.out_proj.weight), {pack(block.ffn.fc1.weight), pack(block.ffn.fc2.weight)}});
  }
  if (folded) {
    packed_.first_value_out = pack(first_value_out_);
    packed_.first_hidden_tokens = pack(first_hidden_tokens);
  }
}

// --- optimized forward --------------------------------------------------------------------------------------------

PerceiverState::PerceiverState(const PerceiverModel& model, int tile_words, int threads) {
  const auto& c = model.config();
  const int n = c.num_latents, d = c.latent_dim, inner = c.cross_inner(), tokens = c.token_dim();
  const int e = c.word_dim, words = std::max(1, tile_words);
  tile_words_ = words;
  sentence_tokens_.resize(c.sentence_dim, tokens);
  sentence_tokens_.rightCols(tokens - 1) = model.position_features().topRows(c.sentence_dim);
  sentence_normed_.assign(static_cast<size_t>(2 * c.depth), Matrix(c.sentence_dim, tokens));
  sentence_keys_.assign(static_cast<size_t>(c.depth), Matrix(c.sentence_dim, inner));
  sentence_values_.assign(static_cast<size_t>(c.depth), Matrix(c.sentence_dim, inner));
  first_max_.resize(n, c.cross_heads);
  first_sum_.resize(n, c.cross_heads);
  first_weighted_values_.resize(n, c.cross_heads == 1 ? tokens : inner);
  if (c.cross_heads == 1)
    sentence_operands_.resize(gemm::PackedSize(c.sentence_dim, tokens) + gemm::PackedSize(tokens, c.sentence_dim) + 32);
  // score rows 64-byte aligned (a multiple of 16 floats), so the softmax's vector loops need no scalar head or tail
  const int widest = (std::max({c.input_tokens(), n, c.sentence_dim}) + 15) / 16 * 16;
  tiles_.resize(static_cast<size_t>(threads > 0 ? threads : MaxThreads()));
  queue_ = std::make_unique<WordQueue>();
  queue_->splits = std::make_unique<Split[]>(tiles_.size());
  for (Tile& t : tiles_) {
    t.word_tokens.resize(words * e, tokens);
    for (int w = 0; w < words; ++w) t.word_tokens.block(w * e, 1, e, tokens - 1) = model.position_features().bottomRows(e);
    t.word_normed.resize(words * e, tokens);
    t.word_keys.resize(words * e, inner);
    t.word_values.resize(words * e, inner);
    t.latents.resize(words * n, d);
    t.normed.resize(words * n, d);
    t.queries.resize(words * n, std::max(d, inner));
    t.keys.resize(words * n, d);
    t.values.resize(words * n, d);
    if (c.depth * c.self_blocks_per_depth > 1) {
      t.keys_odd.resize(words * n, d);
      t.values_odd.resize(words * n, d);
    }
    t.attention.resize(words * n, std::max(d, inner));
    // row stride padded past a multiple of 4 KiB, so the kernel reads fc2's rows in place (gemm.cc)
    const int hidden_stride = (c.ffn_width + 15) / 16 * 16;
    t.hidden.resize(words * n, hidden_stride + (hidden_stride % 1024 == 0 ? 16 : 0));
    t.partial.resize(2, d);
    t.scores.resize(n, widest);
    t.row_max.resize(n);
    t.row_scale.resize(n);
    t.row_sum.resize(n);
    t.inv_std.resize(words * n);
    const int dh = c.self_head_dim();
    const int dh_x = c.cross_head_dim, s = c.sentence_dim;
    t.operand.resize(std::max({gemm::PackedSize(n, dh), gemm::PackedSize(dh, n), gemm::PackedSize(e, tokens),
                               gemm::PackedSize(tokens, e), gemm::PackedSize(s, dh_x), gemm::PackedSize(dh_x, s),
                               gemm::PackedSize(e, dh_x), gemm::PackedSize(dh_x, e)}) +
                     16);
  }
}

namespace {

// out = x W^T + b (accumulate: out += x W^T + b; no bias when `bias` is null or empty) on the packed kernel; x and
// out are row-major blocks (rows contiguous, any row stride) of matching shapes. W: packed once (the model's
// weights) or per call (attention operands, PackBlock).
template <typename In, typename Out>
void Product(const In& x, const gemm::PackedView& w, Out&& out, bool accumulate = false, const RowVector* bias = nullptr) {
  eigen_assert(x.cols() == w.in && out.cols() == w.out && out.rows() == x.rows());
  gemm::LinearForward({x.data(), static_cast<int>(x.rows()), static_cast<int>(x.outerStride())}, w,
                      bias && bias->size() ? bias->data() : nullptr, {out.data(), static_cast<int>(out.outerStride())},
                      accumulate);
}
template <typename In, typename Out>
void Linear(const In& x, const gemm::PackedWeights& w, const RowVector& bias, Out&& out, bool accumulate = false) {
  Product(x, w.view(), std::forward<Out>(out), accumulate, &bias);
}

// The first 64-byte aligned float of `buffer` (its owner allocates at least 15 floats of slack for this).
float* Aligned64(std::vector<float>& buffer) {
  const auto p = reinterpret_cast<uintptr_t>(buffer.data());
  return reinterpret_cast<float*>((p + 63) / 64 * 64);
}
// The tile's operand buffer, 64-byte aligned.
float* Operand(PerceiverState::Tile& t) { return Aligned64(t.operand); }

// Packs a row-major block (transposed: as its transpose) for Product.
template <typename B>
gemm::PackedView PackBlock(const B& b, bool transposed, float* buffer) {
  const int rows = static_cast<int>(b.rows()), cols = static_cast<int>(b.cols());
  return transposed ? gemm::Pack(b.data(), cols, rows, static_cast<int>(b.outerStride()), true, buffer)
                    : gemm::Pack(b.data(), rows, cols, static_cast<int>(b.outerStride()), false, buffer);
}

// z += FFN(LN(z)) for the rows of z (a latent block); the tile's normed and hidden rows are scratch.
template <typename Z>
void FeedForward(const FeedForwardWeights& f, const PackedFeedForward& p, float eps, Z&& z, PerceiverState::Tile& t) {
  const Eigen::Index rows = z.rows();
  auto nr = t.normed.topRows(rows);
  auto hr = t.hidden.topRows(rows).leftCols(f.fc1.weight.rows());
  LayerNormRows(z, f.norm, eps, nr);
  Linear(nr, p.fc1, f.fc1.bias, hr);
  GeluInPlace(hr);
  Linear(hr, p.fc2, f.fc2.bias, z, true);
}

// The word block of a first-layer softmax whose sentence block is cached (row max m_s, exp-sum l_s): with
// m = max(m_s, row max of S_w), scores become exp(S_w - m), row_scale = exp(m_s - m) and
// row_sum = rowsum exp(S_w - m) + row_scale l_s (the online-softmax merge). Vectors sized as the score rows.
template <typename S, typename C, typename V>
void MergeWithSentence(S&& scores, const C& sentence_max, const C& sentence_sum, V&& row_max, V&& row_scale,
                       V&& row_sum) {
  const int cols = static_cast<int>(scores.cols());
  for (Eigen::Index r = 0; r < scores.rows(); ++r) {
    float* row = scores.row(r).data();
    row_max(r) = std::max(rows::Max(row, cols), sentence_max(r));
    row_scale(r) = std::exp(sentence_max(r) - row_max(r));
    row_sum(r) = rows::ExpShiftedInPlace(row, cols, row_max(r)) + row_scale(r) * sentence_sum(r);
  }
}

// Which part of the words' pass ForwardTile runs. The pass is cut at every self-attention core (which needs the
// keys and values of all latent rows of a word) into segments; everything else is row-wise. A part is one segment
// (or all of them) for latent rows [row_begin, row_end) of each word.
struct PassPart {
  int segment = -1;  // -1: every segment
  int row_begin = 0, row_end = 0;
};

int PassSegments(const ArchitectureConfig& c) { return c.depth * c.self_blocks_per_depth + 1; }

// The latent rows whose LayerNorm outputs one partial sum of the mean pool covers: [0, N/2) and [N/2, N). Both the
// whole pass and the split one (Forward) sum the same rows in the same order, so results do not depend on which.
int PoolHalf(const ArchitectureConfig& c) { return c.num_latents / 2; }

// placement probability and intensity from the mean pool's two partial sums (rows of `partial`)
template <typename P>
void FinishWord(const PerceiverModel& model, const P& partial, float* placement_probability, float* intensity) {
  const auto& wt = model.weights();
  const float inv_n = 1.0f / static_cast<float>(model.config().num_latents);
  float p = wt.placement_head.bias(0), i = wt.intensity_head.bias(0);
  for (Eigen::Index k = 0; k < partial.cols(); ++k) {
    const float pooled = (partial(0, k) + partial(1, k)) * inv_n;
    p += pooled * wt.placement_head.weight(0, k);
    i += pooled * wt.intensity_head.weight(0, k);
  }
  *placement_probability = 1.0f / (1.0f + std::exp(-p));
  *intensity = 1.0f / (1.0f + std::exp(-i));
}

// Column sums of rows [begin, end) of x into `sum`, row by row (a fixed order).
template <typename X, typename S>
void SumRows(const X& x, Eigen::Index begin, Eigen::Index end, S&& sum) {
  sum.setZero();
  for (Eigen::Index r = begin; r < end; ++r) sum += x.row(r);
}

// One part of the pass for the words of one tile (the sentence part is in the caller's arrays). `slot` holds what
// crosses segments (latents, queries, keys, values, the pool's partial sums); `t` is this thread's scratch (the
// same tile when one thread runs the whole pass). A part of fewer rows than N is for a single word. The whole
// pass (segment -1) writes the outputs; a split one leaves its pool partial in slot.partial.row(half) for
// FinishWord.
void ForwardTile(const PerceiverModel& model, const Matrix& first_max, const Matrix& first_sum,
                 const Matrix& first_weighted_values, const std::vector<Matrix>& sentence_keys,
                 const std::vector<Matrix>& sentence_values, PerceiverState::Tile& slot, PerceiverState::Tile& t,
                 const float* words, int num_words, PassPart part, float* placement_probability, float* intensity) {
  const auto& c = model.config();
  const auto& wt = model.weights();
  const float eps = static_cast<float>(c.layer_norm_eps);
  const int n = c.num_latents, d = c.latent_dim, e = c.word_dim, s = c.sentence_dim;
  const int heads_x = c.cross_heads, dh_x = c.cross_head_dim, heads_s = c.self_heads, dh_s = c.self_head_dim();
  const int r0 = part.row_begin, nr = part.row_end - part.row_begin;  // latent rows of each word
  eigen_assert(nr == n || num_words == 1);
  const Eigen::Index rows = static_cast<Eigen::Index>(num_words) * nr;
  const Eigen::Index word_rows = static_cast<Eigen::Index>(num_words) * e;
  int segment = 0;
  auto active = [&] { return part.segment < 0 || part.segment == segment; };

  // Word tokens of the tile (position columns were filled once by the state).
  for (int w = 0; w < num_words; ++w) {
    for (int k = 0; k < e; ++k) t.word_tokens(w * e + k, 0) = words[static_cast<size_t>(w) * e + k];
  }
  auto row_max = t.row_max.head(nr);
  auto row_scale = t.row_scale.head(nr);
  auto row_sum = t.row_sum.head(nr);

  // slot rows of these parts: word w's latent r0 + i is row w * nr + i of the views (nr == N for several words)
  auto z = slot.latents.middleRows(r0, rows);
  for (int l = 0; l < c.depth; ++l) {
    const auto& layer = wt.layers[static_cast<size_t>(l)];
    const auto& x = layer.cross_attn;
    const auto& pl = model.packed().layers[static_cast<size_t>(l)];
    if (active()) {
      auto word_tokens = t.word_tokens.topRows(word_rows);
      auto word_normed = t.word_normed.topRows(word_rows);
      LayerNormRows(word_tokens, x.norm_inputs, eps, word_normed);
      auto attention = t.attention.topRows(rows).leftCols(c.cross_inner());

      if (l == 0 && heads_x == 1) {
        // One cross head (PerceiverModel): per latent only Y, the attention-weighted mean of the normalized
        // tokens, is formed (scores folded through the projections, the cached sentence part merged by the
        // online-softmax rule); z1 and the FFN's first product follow from Y through the folded weights.
        const int tokens = c.token_dim();
        auto weighted = t.attention.topRows(rows).leftCols(tokens);
        auto scores = t.scores.topRows(nr).leftCols(e);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          const auto word_w = word_normed.middleRows(w * e, e);
          Product(model.first_query_keys().middleRows(r0, nr), PackBlock(word_w, false, operand), scores);
          scores.colwise() += model.first_query_bias().segment(r0, nr);
          MergeWithSentence(scores, first_max.col(0).segment(r0, nr), first_sum.col(0).segment(r0, nr), row_max,
                            row_scale, row_sum);
          auto yw = weighted.middleRows(w * nr, nr);
          yw = row_scale.asDiagonal() * first_weighted_values.middleRows(r0, nr);
          Product(scores, PackBlock(word_w, true, operand), yw, true);
          DivideRows(yw, row_sum);
          z.middleRows(w * nr, nr) = model.first_latents_out().middleRows(r0, nr);
        }
        Linear(weighted, model.packed().first_value_out, RowVector(), z, true);
        // z1 += FFN(LN(z1)) with fc1 folded: hidden = GELU((first_hidden_latents + Y P^T) / sigma + first_hidden_bias)
        for (Eigen::Index r = 0; r < rows; ++r) {
          float mean = 0.0f;
          t.inv_std(r) = rows::MeanInvStd(z.row(r).data(), d, eps, mean);
        }
        auto hidden = t.hidden.topRows(rows).leftCols(c.ffn_width);
        Linear(weighted, model.packed().first_hidden_tokens, RowVector(), hidden);
        const Matrix& hidden_latents = model.first_hidden_latents();
        for (Eigen::Index r = 0; r < rows; ++r)
          rows::ShiftScaleGeluInPlace(hidden.row(r).data(), hidden_latents.row(r0 + r % nr).data(), t.inv_std(r),
                                      model.first_hidden_bias().data(), c.ffn_width);
        Linear(hidden, pl.cross_ffn.fc2, layer.cross_ffn.fc2.bias, z, true);
      } else if (l == 0) {
        Linear(word_normed, pl.k_proj, x.k_proj.bias, t.word_keys.topRows(word_rows));
        Linear(word_normed, pl.v_proj, x.v_proj.bias, t.word_values.topRows(word_rows).leftCols(c.cross_inner()));
        // Merge the cached sentence part with each word's part: softmax over [sentence | word] tokens computed
        // as two blocks sharing one row maximum.
        // products on the kernel, as all of this pass's: a row's result then does not depend on how many rows
        // the part has (PassPart)
        auto scores = t.scores.topRows(nr).leftCols(e);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          for (int h = 0; h < heads_x; ++h) {
            Product(model.first_queries().block(r0, h * dh_x, nr, dh_x),
                    PackBlock(t.word_keys.block(w * e, h * dh_x, e, dh_x), false, operand), scores);
            MergeWithSentence(scores, first_max.col(h).segment(r0, nr), first_sum.col(h).segment(r0, nr), row_max,
                              row_scale, row_sum);
            auto out = attention.block(w * nr, h * dh_x, nr, dh_x);
            out = row_scale.asDiagonal() * first_weighted_values.block(r0, h * dh_x, nr, dh_x);
            Product(scores, PackBlock(t.word_values.block(w * e, h * dh_x, e, dh_x), true, operand), out, true);
            DivideRows(out, row_sum);
          }
        }
        for (int w = 0; w < num_words; ++w) z.middleRows(w * nr, nr) = wt.latents.middleRows(r0, nr);
        Linear(attention, pl.out_proj, x.out_proj.bias, z, true);
      } else {
        Linear(word_normed, pl.k_proj, x.k_proj.bias, t.word_keys.topRows(word_rows));
        Linear(word_normed, pl.v_proj, x.v_proj.bias, t.word_values.topRows(word_rows).leftCols(c.cross_inner()));
        auto normed = t.normed.topRows(rows);
        auto queries = slot.queries.middleRows(r0, rows).leftCols(c.cross_inner());  // the word's: t's may be a slot
        LayerNormRows(z, x.norm_latents, eps, normed);
        Linear(normed, pl.q_proj, pl.q_bias, queries);  // pre-scaled by 1/sqrt(head_dim)
        const auto& sk = sentence_keys[static_cast<size_t>(l)];
        const auto& sv = sentence_values[static_cast<size_t>(l)];
        auto scores = t.scores.topRows(nr).leftCols(s + e);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          for (int h = 0; h < heads_x; ++h) {
            auto q = queries.block(w * nr, h * dh_x, nr, dh_x);
            Product(q, PackBlock(sk.middleCols(h * dh_x, dh_x), false, operand), scores.leftCols(s));
            Product(q, PackBlock(t.word_keys.block(w * e, h * dh_x, e, dh_x), false, operand), scores.rightCols(e));
            SoftmaxRowsInPlace(scores, row_max, row_sum);
            auto out = attention.block(w * nr, h * dh_x, nr, dh_x);
            Product(scores.leftCols(s), PackBlock(sv.middleCols(h * dh_x, dh_x), true, operand), out);
            Product(scores.rightCols(e), PackBlock(t.word_values.block(w * e, h * dh_x, e, dh_x), true, operand), out,
                    true);
          }
        }
        Linear(attention, pl.out_proj, x.out_proj.bias, z, true);
      }
      if (!(l == 0 && heads_x == 1)) FeedForward(layer.cross_ffn, pl.cross_ffn, eps, z, t);
    }

    for (size_t b = 0; b < layer.self_blocks.size(); ++b) {
      const auto& block = layer.self_blocks[b];
      const auto& pb = pl.self_blocks[b];
      // queries, keys and values cross into the next segment: they live in the slot. Keys and values alternate
      // between two buffers from block to block: the next block's are written in the segment that still reads these.
      auto queries = slot.queries.middleRows(r0, rows).leftCols(d);
      Matrix& keys = segment % 2 == 0 ? slot.keys : slot.keys_odd;
      Matrix& values = segment % 2 == 0 ? slot.values : slot.values_odd;
      if (active()) {
        auto normed = t.normed.topRows(rows);
        LayerNormRows(z, block.attn.norm, eps, normed);
        Linear(normed, pb.q_proj, pb.q_bias, queries);  // pre-scaled by 1/sqrt(head_dim)
        Linear(normed, pb.k_proj, block.attn.k_proj.bias, keys.middleRows(r0, rows));
        Linear(normed, pb.v_proj, block.attn.v_proj.bias, values.middleRows(r0, rows));
      }
      ++segment;  // the attention core: every latent row's keys and values of the word
      if (active()) {
        auto attention_s = t.attention.topRows(rows).leftCols(d);
        auto scores = t.scores.topRows(nr).leftCols(n);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          for (int h = 0; h < heads_s; ++h) {
            Product(queries.block(w * nr, h * dh_s, nr, dh_s),
                    PackBlock(keys.block(w * n, h * dh_s, n, dh_s), false, operand), scores);
            ExpRowsInPlace(scores, row_max, row_sum);
            auto out = attention_s.block(w * nr, h * dh_s, nr, dh_s);
            Product(scores, PackBlock(values.block(w * n, h * dh_s, n, dh_s), true, operand), out);
            DivideRows(out, row_sum);
          }
        }
        Linear(attention_s, pb.out_proj, block.attn.out_proj.bias, z, true);
        FeedForward(block.ffn, pb.ffn, eps, z, t);
      }
    }
  }
  if (!active()) return;

  // the final LayerNorm and the mean pool's partial sums over the two halves of the latent rows
  auto normed = t.normed.topRows(rows);
  LayerNormRows(z, wt.final_norm, eps, normed);
  const int half = PoolHalf(c);
  if (part.segment >= 0) {  // one segment of one word: its rows are within one half
    SumRows(normed, 0, nr, slot.partial.row(r0 < half ? 0 : 1));
    return;
  }
  for (int w = 0; w < num_words; ++w) {
    SumRows(normed, static_cast<Eigen::Index>(w) * n, static_cast<Eigen::Index>(w) * n + half, t.partial.row(0));
    SumRows(normed, static_cast<Eigen::Index>(w) * n + half, static_cast<Eigen::Index>(w + 1) * n, t.partial.row(1));
    FinishWord(model, t.partial, placement_probability + w, intensity + w);
  }
}

// Splits [0, total) into `parts` contiguous near-equal ranges; returns range `index`.
std::pair<int, int> Share(int total, int parts, int index) {
  const int64_t begin = static_cast<int64_t>(total) * index / parts, end = static_cast<int64_t>(total) * (index + 1) / parts;
  return {static_cast<int>(begin), static_cast<int>(end)};
}

constexpr int kSentenceRowBlocks = 8;  // the first layer's sentence attention, in blocks of latent rows

void CpuRelax() {
#if defined(__x86_64__) || defined(_M_X64)
  _mm_pause();
#endif
}

}  // namespace

// Words of a call on several threads (tile of one word). Words are claimed one at a time from a shared counter,
// as the whole pass on the claiming thread's tile; but the last `nt` words of the call are each cut into tasks,
// (segment, half of the latent rows) in order, published on their owner's slot, so a thread that runs out of
// words takes the next task of a word still running instead of waiting for it at the region's end (with one
// word per thread, the threads ended a 20-word call ~1.1 ms apart on average, 6% of it). A task waits for the
// tasks of the word's previous segment; the task finishing last turns the pool's partial sums into the outputs.
// Results are the same as the whole pass's, bit for bit (ForwardTile; PassPart).
void PerceiverState::RunWordsSplittingTheLast(const PerceiverModel& model, int tid, int nt, const float* words,
                                              int num_words, float* placement_probability, float* intensity) {
  PerceiverState& st = *this;
  const auto& c = model.config();
  const int n = c.num_latents, e = c.word_dim, half = PoolHalf(c);
  const int tasks = 2 * PassSegments(c);
  const int split_from = std::max(0, num_words - nt);
  Tile& own = st.tiles_[static_cast<size_t>(tid)];
  auto pass = [&](Tile& slot, int word, PassPart part, float* p, float* i) {
    ForwardTile(model, st.first_max_, st.first_sum_, st.first_weighted_values_, st.sentence_keys_,
                st.sentence_values_, slot, own, words + static_cast<size_t>(word) * e, 1, part, p, i);
  };
  // split k is thread k's: its word's slot is tiles_[k]
  auto run_task = [&](int k, int word, int task) {
    Split& split = st.queue_->splits[static_cast<size_t>(k)];
    const int segment = task / 2;
    while (split.done.load(std::memory_order_acquire) < 2 * segment) CpuRelax();
    Tile& slot = st.tiles_[static_cast<size_t>(k)];
    pass(slot, word, {segment, task % 2 == 0 ? 0 : half, task % 2 == 0 ? half : n}, nullptr, nullptr);
    if (split.done.fetch_add(1, std::memory_order_acq_rel) == tasks - 1)
      FinishWord(model, slot.partial, placement_probability + word, intensity + word);
  };
  auto open = [&](int64_t claim) { return Split::Word(claim) >= 0 && Split::Task(claim) < tasks; };
  // claims and runs split k's tasks until none is left; false when there was none
  auto drain = [&](int k) {
    Split& split = st.queue_->splits[static_cast<size_t>(k)];
    bool ran = false;
    for (int64_t v = split.claim.load(std::memory_order_acquire); open(v);) {
      if (split.claim.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
        run_task(k, Split::Word(v), Split::Task(v));
        ran = true;
        v = split.claim.load(std::memory_order_acquire);
      }
    }
    return ran;
  };
  for (;;) {
    const int w = st.queue_->next_word.fetch_add(1, std::memory_order_relaxed);
    if (w >= num_words) break;
    if (w < split_from) {
      pass(own, w, {-1, 0, n}, placement_probability + w, intensity + w);
      continue;
    }
    Split& split = st.queue_->splits[static_cast<size_t>(tid)];
    // the slot's buffers are reused: every task of this thread's previous split word must have finished
    if (Split::Word(split.claim.load(std::memory_order_relaxed)) >= 0)
      while (split.done.load(std::memory_order_acquire) < tasks) CpuRelax();
    split.done.store(0, std::memory_order_relaxed);
    split.claim.store(static_cast<int64_t>(w) << 32, std::memory_order_release);
    st.queue_->published.fetch_add(1, std::memory_order_release);
    drain(tid);
  }
  // out of words: help the split words still running until every one is published and fully claimed
  const int splits = num_words - split_from;
  for (;;) {
    bool ran = false;
    for (int k = 1; k <= nt; ++k) ran |= drain((tid + k) % nt);
    if (!ran && st.queue_->published.load(std::memory_order_acquire) == splits) {
      bool any_open = false;
      for (int k = 0; k < nt; ++k)
        any_open |= open(st.queue_->splits[static_cast<size_t>(k)].claim.load(std::memory_order_acquire));
      if (!any_open) return;
    }
    if (!ran) CpuRelax();
  }
}

void Forward(const PerceiverModel& model, PerceiverState& st, std::span<const float> sentence, const float* words,
             int num_words, std::span<float> placement_probability, std::span<float> intensity) {
  const auto& c = model.config();
  const auto& wt = model.weights();
  if (static_cast<int>(sentence.size()) != c.sentence_dim)
    throw Error("predictor.input", "sentence embedding has " + std::to_string(sentence.size()) + " numbers, model expects " +
                                       std::to_string(c.sentence_dim));
  if (num_words < 0 || static_cast<int>(placement_probability.size()) < num_words ||
      static_cast<int>(intensity.size()) < num_words)
    throw Error("predictor.input", "output spans must hold num_words values");
  if (num_words == 0) return;

  const float eps = static_cast<float>(c.layer_norm_eps);
  const int n = c.num_latents, e = c.word_dim, s = c.sentence_dim, heads_x = c.cross_heads, dh_x = c.cross_head_dim;
  const bool folded = heads_x == 1;
  for (int t = 0; t < s; ++t) st.sentence_tokens_(t, 0) = sentence[static_cast<size_t>(t)];

  // One parallel region: (1) the sentence keys/values, one (layer, K|V) job per thread in turn; (2) the first
  // layer's sentence attention, in a fixed number of blocks of latent rows; (3) the words: one at a time from a
  // shared counter, the last ones cut into tasks any thread may take (RunWordsSplittingTheLast), or with tiles of
  // several words, tiles. Work items are taken dynamically (a thread that the OS deschedules on a busy machine
  // does not hold the other back). Every product of a word's pass runs on the gemm kernel, whose rows do not
  // depend on each other, so a call's results depend neither on which thread ran what nor on the thread count or
  // the tile size, bit for bit (perceiver_test).
  auto body = [&](int tid, int nt) {
    PerceiverState::Tile& t = st.tiles_[static_cast<size_t>(tid)];
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (int job = 0; job < 2 * c.depth; ++job) {
      const int l = job / 2;
      const auto& x = wt.layers[static_cast<size_t>(l)].cross_attn;
      Matrix& normed = st.sentence_normed_[static_cast<size_t>(job)];
      if (l == 0 && folded) {  // the folded first layer needs only the normalized tokens, packed for both products
        if (job == 0) {
          LayerNormRows(st.sentence_tokens_, x.norm_inputs, eps, normed);
          float* keys = Aligned64(st.sentence_operands_);
          const size_t keys_size = (gemm::PackedSize(s, c.token_dim()) + 15) / 16 * 16;
          st.sentence_score_operand_ = PackBlock(normed, false, keys);
          st.sentence_value_operand_ = PackBlock(normed, true, keys + keys_size);
        }
        continue;
      }
      LayerNormRows(st.sentence_tokens_, x.norm_inputs, eps, normed);
      const auto& pl = model.packed().layers[static_cast<size_t>(l)];
      if (job % 2 == 0) Linear(normed, pl.k_proj, x.k_proj.bias, st.sentence_keys_[static_cast<size_t>(l)]);
      else Linear(normed, pl.v_proj, x.v_proj.bias, st.sentence_values_[static_cast<size_t>(l)]);
    }
    // (implicit barrier) the first layer's sentence attention, in blocks of latent rows
    // as many blocks whatever the thread count, so results do not depend on it (Eigen's products, used with more
    // than one cross head, sum in an order that depends on their shape)
    const int row_blocks = std::min(n, kSentenceRowBlocks);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (int block = 0; block < row_blocks; ++block) {
      const auto [r0, r1] = Share(n, row_blocks, block);
      const Eigen::Index nr = r1 - r0;
      if (nr == 0) continue;
      auto scores = t.scores.topRows(nr).leftCols(s);
      auto row_max = t.row_max.head(nr);
      auto row_sum = t.row_sum.head(nr);
      for (int h = 0; h < heads_x; ++h) {
        if (folded) {  // scores through the folded keys (on the kernel, LN(T_s) packed above)
          Product(model.first_query_keys().middleRows(r0, nr), st.sentence_score_operand_, scores);
          scores.colwise() += model.first_query_bias().segment(r0, nr);
        } else {
          scores.noalias() = model.first_queries().block(r0, h * dh_x, nr, dh_x) *
                             st.sentence_keys_[0].middleCols(h * dh_x, dh_x).transpose();
        }
        ExpRowsInPlace(scores, row_max, row_sum);
        st.first_max_.col(h).segment(r0, nr) = row_max;
        st.first_sum_.col(h).segment(r0, nr) = row_sum;
        if (folded)  // the sentence part of Y: exp(S_s - m_s) LN(T_s)
          Product(scores, st.sentence_value_operand_, st.first_weighted_values_.middleRows(r0, nr));
        else
          st.first_weighted_values_.block(r0, h * dh_x, nr, dh_x).noalias() =
              scores * st.sentence_values_[0].middleCols(h * dh_x, dh_x);
      }
    }
    // (implicit barrier) the words
    if (nt > 1 && st.tile_words_ == 1) {
      st.RunWordsSplittingTheLast(model, tid, nt, words, num_words, placement_probability.data(), intensity.data());
      return;
    }
    // in tiles of at most tile_words; with several threads the tile count is a multiple of the thread count, so
    // the shares are even when every thread runs
    int tiles = (num_words + st.tile_words_ - 1) / st.tile_words_;
    if (nt > 1) tiles = std::min(num_words, (tiles + nt - 1) / nt * nt);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1) nowait
#endif
    for (int k = 0; k < tiles; ++k) {
      const auto [first, end] = Share(num_words, tiles, k);
      ForwardTile(model, st.first_max_, st.first_sum_, st.first_weighted_values_, st.sentence_keys_,
                  st.sentence_values_, t, t, words + static_cast<size_t>(first) * e, end - first, {-1, 0, n},
                  placement_probability.data() + first, intensity.data() + first);
    }
  };
  const int threads = std::clamp(Eigen::nbThreads(), 1, static_cast<int>(st.tiles_.size()));
  st.queue_->next_word.store(0, std::memory_order_relaxed);
  st.queue_->published.store(0, std::memory_order_relaxed);
  for (size_t k = 0; k < st.tiles_.size(); ++k) {
    PerceiverState::Split& split = st.queue_->splits[k];
    split.claim.store(PerceiverState::Split::kNoWord, std::memory_order_relaxed);
    split.done.store(0, std::memory_order_relaxed);
  }
#ifdef _OPENMP
  if (threads > 1 && !omp_in_parallel()) {
#pragma omp parallel num_threads(threads)
    body(omp_get_thread_num(), omp_get_num_threads());
    return;
  }
#endif
  body(0, 1);
}

// --- reference forward ----------------------------------------------------------------------------------------------

namespace {

Matrix RefLayerNorm(const Matrix& x, const LayerNormWeights& w, double eps) {
  Matrix out(x.rows(), x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    double mean = 0.0, var = 0.0;
    for (Eigen::Index k = 0; k < x.cols(); ++k) mean += x(r, k);
    mean /= static_cast<double>(x.cols());
    for (Eigen::Index k = 0; k < x.cols(); ++k) var += (x(r, k) - mean) * (x(r, k) - mean);
    var /= static_cast<double>(x.cols());
    for (Eigen::Index k = 0; k < x.cols(); ++k)
      out(r, k) = static_cast<float>((x(r, k) - mean) / std::sqrt(var + eps)) * w.weight(k) + w.bias(k);
  }
  return out;
}

Matrix RefLinear(const Matrix& x, const LinearWeights& l) {
  Matrix y = x * l.weight.transpose();
  y.rowwise() += l.bias;
  return y;
}

Matrix RefGelu(const Matrix& x) {
  return x.unaryExpr([](float v) { return static_cast<float>(0.5 * v * (1.0 + std::erf(v / std::sqrt(2.0)))); });
}

Matrix RefSoftmaxRows(Matrix s) {
  for (Eigen::Index r = 0; r < s.rows(); ++r) {
    const float m = s.row(r).maxCoeff();
    double sum = 0.0;
    for (Eigen::Index k = 0; k < s.cols(); ++k) {
      s(r, k) = std::exp(s(r, k) - m);
      sum += s(r, k);
    }
    s.row(r) /= static_cast<float>(sum);
  }
  return s;
}

// softmax(Q_h K_h^T / sqrt(dh)) V_h for every head, heads concatenated.
Matrix RefMultiHead(const Matrix& q, const Matrix& k, const Matrix& v, int heads) {
  const int dh = static_cast<int>(q.cols()) / heads;
  Matrix out(q.rows(), q.cols());
  for (int h = 0; h < heads; ++h) {
    Matrix qh = q.middleCols(h * dh, dh), kh = k.middleCols(h * dh, dh), vh = v.middleCols(h * dh, dh);
    Matrix scores = (qh * kh.transpose()) / std::sqrt(static_cast<float>(dh));
    out.middleCols(h * dh, dh) = RefSoftmaxRows(scores) * vh;
  }
  return out;
}

Matrix RefFfn(const Matrix& z, const FeedForwardWeights& f, double eps) {
  return RefLinear(RefGelu(RefLinear(RefLayerNorm(z, f.norm, eps), f.fc1)), f.fc2);
}

}  // namespace

Matrix ReferenceForward(const PerceiverModel& model, const Matrix& inputs) {
  const auto& c = model.config();
  const auto& wt = model.weights();
  const int m = c.input_tokens(), k = c.fourier_bands;
  if (inputs.cols() != m)
    throw Error("predictor.input", "reference inputs have " + std::to_string(inputs.cols()) + " columns, expected " +
                                       std::to_string(m));
  Matrix out(inputs.rows(), 2);
  for (Eigen::Index word = 0; word < inputs.rows(); ++word) {
    // tokens: value, then Fourier features of the normalized index, then the index itself
    Matrix tokens(m, c.token_dim());
    for (int t = 0; t < m; ++t) {
      const double x = m == 1 ? 0.0 : -1.0 + 2.0 * t / (m - 1);
      tokens(t, 0) = inputs(word, t);
      for (int b = 0; b < k; ++b) {
        const double freq = k == 1 ? 1.0 : 1.0 + (c.max_frequency / 2.0 - 1.0) * b / (k - 1);
        tokens(t, 1 + b) = static_cast<float>(std::sin(std::numbers::pi * freq * x));
        tokens(t, 1 + k + b) = static_cast<float>(std::cos(std::numbers::pi * freq * x));
      }
      tokens(t, 1 + 2 * k) = static_cast<float>(x);
    }
    Matrix z = wt.latents;
    for (const auto& layer : wt.layers) {
      const auto& x = layer.cross_attn;
      const Matrix kv_in = RefLayerNorm(tokens, x.norm_inputs, c.layer_norm_eps);
      const Matrix q = RefLinear(RefLayerNorm(z, x.norm_latents, c.layer_norm_eps), x.q_proj);
      const Matrix attn = RefMultiHead(q, RefLinear(kv_in, x.k_proj), RefLinear(kv_in, x.v_proj), c.cross_heads);
      z = z + RefLinear(attn, x.out_proj);
      z = z + RefFfn(z, layer.cross_ffn, c.layer_norm_eps);
      for (const auto& block : layer.self_blocks) {
        const Matrix h = RefLayerNorm(z, block.attn.norm, c.layer_norm_eps);
        const Matrix a = RefMultiHead(RefLinear(h, block.attn.q_proj), RefLinear(h, block.attn.k_proj),
                                      RefLinear(h, block.attn.v_proj), c.self_heads);
        z = z + RefLinear(a, block.attn.out_proj);
        z = z + RefFfn(z, block.ffn, c.layer_norm_eps);
      }
    }
    const Matrix pooled = RefLayerNorm(z, wt.final_norm, c.layer_norm_eps).colwise().mean();
    const Matrix p = RefLinear(pooled, wt.placement_head), i = RefLinear(pooled, wt.intensity_head);
    out(word, 0) = 1.0f / (1.0f + std::exp(-p(0, 0)));
    out(word, 1) = 1.0f / (1.0f + std::exp(-i(0, 0)));
  }
  return out;
}

FlopCount CountFlops(const ArchitectureConfig& c, int words_per_sentence) {
  const double n = c.num_latents, d = c.latent_dim, inner = c.cross_inner(), tokens = c.token_dim();
  const double m = c.input_tokens(), s = c.sentence_dim, e = c.word_dim, f = c.ffn_width;
  const double w = std::max(1, words_per_sentence);
  const double ffn = 2.0 * 2.0 * n * d * f;
  const double self_block = 4.0 * 2.0 * n * d * d + 2.0 * 2.0 * n * n * d + ffn;
  const double blocks = c.self_blocks_per_depth;
  FlopCount out;
  // model: every layer projects all M tokens to K and V, queries, scores + weighted sum, out projection
  const double cross = 2.0 * 2.0 * m * tokens * inner + 2.0 * n * d * inner + 2.0 * 2.0 * n * m * inner + 2.0 * n * inner * d;
  out.model = c.depth * (cross + ffn + blocks * self_block) + 2.0 * 2.0 * d;
  // executed: sentence keys/values (all layers) and first-layer sentence attention shared by w words;
  // first-layer queries once per model (not counted)
  double shared = c.depth * 2.0 * 2.0 * s * tokens * inner + 2.0 * 2.0 * n * s * inner;
  double first = 2.0 * 2.0 * e * tokens * inner + 2.0 * 2.0 * n * e * inner + 2.0 * n * inner * d + ffn;
  if (c.cross_heads == 1) {
    // folded first layer: sentence scores (Q W_k) LN(T_s)^T and its part of Y once per sentence (no first-layer
    // keys/values); per word the scores, Y, z1 = z0' + Y (W_o W_v)^T, and its FFN with fc1 folded to Y P^T
    shared = (c.depth - 1) * 2.0 * 2.0 * s * tokens * inner + 2.0 * 2.0 * n * s * tokens;
    first = 2.0 * 2.0 * n * e * tokens + 2.0 * n * tokens * d + 2.0 * n * tokens * f + 2.0 * n * f * d;
  }
  const double later = 2.0 * 2.0 * e * tokens * inner + 2.0 * n * d * inner + 2.0 * 2.0 * n * m * inner + 2.0 * n * inner * d;
  out.executed = shared / w + first + (c.depth - 1) * (later + ffn) + c.depth * blocks * self_block + 2.0 * 2.0 * d;
  return out;
}

}  // namespace gesture::predictor
