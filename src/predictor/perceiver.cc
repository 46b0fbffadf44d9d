#include "predictor/perceiver.h"

#include <cmath>
#include <numbers>
#include <unsupported/Eigen/SpecialFunctions>

#include "core/error.h"

#ifdef _OPENMP
#include <omp.h>
#define GESTURE_OMP_PARALLEL_FOR _Pragma("omp parallel for schedule(static) num_threads(Eigen::nbThreads())")
#else
#define GESTURE_OMP_PARALLEL_FOR
#endif

namespace gesture::predictor {
namespace {

int ThreadIndex() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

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

template <typename In, typename Out>
void LayerNormRows(const In& x, const LayerNormWeights& w, float eps, Out&& out) {
  const float inv_n = 1.0f / static_cast<float>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const float mean = x.row(r).sum() * inv_n;
    const float var = (x.row(r).array() - mean).square().sum() * inv_n;
    const float inv_std = 1.0f / std::sqrt(var + eps);
    out.row(r) = ((x.row(r).array() - mean) * inv_std * w.weight.array() + w.bias.array()).matrix();
  }
}

template <typename In, typename Out>
void LinearRows(const In& x, const LinearWeights& l, Out&& out) {
  out.noalias() = x * l.weight.transpose();
  out.rowwise() += l.bias;
}

// Exact GELU, 0.5 x (1 + erf(x / sqrt 2)), vectorized erf from Eigen's SpecialFunctions.
template <typename M>
void GeluInPlace(M&& x) {
  x.array() = 0.5f * x.array() * (1.0f + (x.array() * static_cast<float>(1.0 / std::numbers::sqrt2)).erf());
}

template <typename M, typename V>
void SoftmaxRowsInPlace(M&& s, V& row_max, V& row_sum) {
  row_max = s.rowwise().maxCoeff();
  s.array().colwise() -= row_max.array();
  s.array() = s.array().exp();
  row_sum = s.rowwise().sum();
  s.array().colwise() /= row_sum.array();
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
}

// --- optimized forward --------------------------------------------------------------------------------------------

PerceiverState::PerceiverState(const PerceiverModel& model, int tile_words) {
  const auto& c = model.config();
  const int n = c.num_latents, inner = c.cross_inner(), tokens = c.token_dim();
  sentence_tokens_.resize(c.sentence_dim, tokens);
  sentence_tokens_.rightCols(tokens - 1) = model.position_features().topRows(c.sentence_dim);
  sentence_normed_.resize(c.sentence_dim, tokens);
  sentence_keys_.assign(static_cast<size_t>(c.depth), Matrix(c.sentence_dim, inner));
  sentence_values_.assign(static_cast<size_t>(c.depth), Matrix(c.sentence_dim, inner));
  first_max_.resize(n, c.cross_heads);
  first_sum_.resize(n, c.cross_heads);
  first_weighted_values_.resize(n, inner);
  const int threads = MaxThreads();
  const int widest = std::max({c.input_tokens(), n, c.sentence_dim});
  scores_.assign(static_cast<size_t>(threads), Matrix(n, widest));
  row_max_.assign(static_cast<size_t>(threads), ColVector(n));
  row_scale_.assign(static_cast<size_t>(threads), ColVector(n));
  row_sum_.assign(static_cast<size_t>(threads), ColVector(n));
  Reserve(model, std::max(1, tile_words));
}

void PerceiverState::Reserve(const PerceiverModel& model, int words) {
  if (words <= capacity_) return;
  const auto& c = model.config();
  const int n = c.num_latents, d = c.latent_dim, inner = c.cross_inner(), tokens = c.token_dim();
  const int e = c.word_dim;
  capacity_ = words;
  word_tokens_.resize(words * e, tokens);
  for (int w = 0; w < words; ++w)
    word_tokens_.block(w * e, 1, e, tokens - 1) = model.position_features().bottomRows(e);
  word_normed_.resize(words * e, tokens);
  word_keys_.resize(words * e, inner);
  word_values_.resize(words * e, inner);
  latents_.resize(words * n, d);
  normed_.resize(words * n, d);
  queries_.resize(words * n, std::max(d, inner));
  keys_.resize(words * n, d);
  values_.resize(words * n, d);
  attention_.resize(words * n, std::max(d, inner));
  hidden_.resize(words * n, c.ffn_width);
  pooled_.resize(words, d);
}

namespace {

void FeedForward(const FeedForwardWeights& f, float eps, Eigen::Index rows, Matrix& z, Matrix& normed, Matrix& hidden) {
  auto zr = z.topRows(rows);
  auto nr = normed.topRows(rows);
  auto hr = hidden.topRows(rows);
  LayerNormRows(zr, f.norm, eps, nr);
  LinearRows(nr, f.fc1, hr);
  GeluInPlace(hr);
  zr.noalias() += hr * f.fc2.weight.transpose();
  zr.rowwise() += f.fc2.bias;
}

}  // namespace

void ForwardTile(const PerceiverModel& model, PerceiverState& st, const float* words, int num_words,
                 std::span<float> placement_probability, std::span<float> intensity);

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
  const int e = c.word_dim, s = c.sentence_dim, heads_x = c.cross_heads, dh_x = c.cross_head_dim;

  // Sentence part: tokens, per-layer keys/values, first layer's partial attention.
  for (int t = 0; t < s; ++t) st.sentence_tokens_(t, 0) = sentence[static_cast<size_t>(t)];
  for (int l = 0; l < c.depth; ++l) {
    const auto& x = wt.layers[static_cast<size_t>(l)].cross_attn;
    LayerNormRows(st.sentence_tokens_, x.norm_inputs, eps, st.sentence_normed_);
    LinearRows(st.sentence_normed_, x.k_proj, st.sentence_keys_[static_cast<size_t>(l)]);
    LinearRows(st.sentence_normed_, x.v_proj, st.sentence_values_[static_cast<size_t>(l)]);
  }
  for (int h = 0; h < heads_x; ++h) {
    auto scores = st.scores_[0].leftCols(s);
    scores.noalias() = model.first_queries().middleCols(h * dh_x, dh_x) *
                       st.sentence_keys_[0].middleCols(h * dh_x, dh_x).transpose();
    st.row_max_[0] = scores.rowwise().maxCoeff();
    scores.array().colwise() -= st.row_max_[0].array();
    scores.array() = scores.array().exp();
    st.first_max_.col(h) = st.row_max_[0];
    st.first_sum_.col(h) = scores.rowwise().sum();
    st.first_weighted_values_.middleCols(h * dh_x, dh_x).noalias() =
        scores * st.sentence_values_[0].middleCols(h * dh_x, dh_x);
  }

  // The words go through the network in tiles of tile_words: words are independent, and a tile's activations
  // ([tile*N x ffn_width] at most) stay in cache where a whole 40-word batch would not.
  for (int begin = 0; begin < num_words; begin += st.capacity_) {
    const int count = std::min(st.capacity_, num_words - begin);
    ForwardTile(model, st, words + static_cast<size_t>(begin) * e, count,
                placement_probability.subspan(static_cast<size_t>(begin)), intensity.subspan(static_cast<size_t>(begin)));
  }
}

void ForwardTile(const PerceiverModel& model, PerceiverState& st, const float* words, int num_words,
                 std::span<float> placement_probability, std::span<float> intensity) {
  const auto& c = model.config();
  const auto& wt = model.weights();
  const float eps = static_cast<float>(c.layer_norm_eps);
  const int n = c.num_latents, d = c.latent_dim, e = c.word_dim, s = c.sentence_dim;
  const int heads_x = c.cross_heads, dh_x = c.cross_head_dim, heads_s = c.self_heads, dh_s = c.self_head_dim();
  const Eigen::Index rows = static_cast<Eigen::Index>(num_words) * n;
  const Eigen::Index word_rows = static_cast<Eigen::Index>(num_words) * e;
  const float scale_x = 1.0f / std::sqrt(static_cast<float>(dh_x));
  const float scale_s = 1.0f / std::sqrt(static_cast<float>(dh_s));

  // Word tokens of the tile (position columns were filled once by the state).
  for (int w = 0; w < num_words; ++w) {
    for (int t = 0; t < e; ++t) st.word_tokens_(w * e + t, 0) = words[static_cast<size_t>(w) * e + t];
  }

  auto z = st.latents_.topRows(rows);
  for (int l = 0; l < c.depth; ++l) {
    const auto& layer = wt.layers[static_cast<size_t>(l)];
    const auto& x = layer.cross_attn;
    auto word_tokens = st.word_tokens_.topRows(word_rows);
    auto word_normed = st.word_normed_.topRows(word_rows);
    LayerNormRows(word_tokens, x.norm_inputs, eps, word_normed);
    LinearRows(word_normed, x.k_proj, st.word_keys_.topRows(word_rows));
    LinearRows(word_normed, x.v_proj, st.word_values_.topRows(word_rows));
    auto attention = st.attention_.topRows(rows).leftCols(c.cross_inner());

    if (l == 0) {
      // Merge the cached sentence part with each word's part: softmax over [sentence | word] tokens computed
      // as two blocks sharing one row maximum.
      GESTURE_OMP_PARALLEL_FOR
      for (int w = 0; w < num_words; ++w) {
        const int tid = ThreadIndex();
        auto scores = st.scores_[static_cast<size_t>(tid)].leftCols(e);
        auto& row_max = st.row_max_[static_cast<size_t>(tid)];
        auto& row_scale = st.row_scale_[static_cast<size_t>(tid)];
        auto& row_sum = st.row_sum_[static_cast<size_t>(tid)];
        for (int h = 0; h < heads_x; ++h) {
          scores.noalias() = model.first_queries().middleCols(h * dh_x, dh_x) *
                             st.word_keys_.block(w * e, h * dh_x, e, dh_x).transpose();
          row_max = scores.rowwise().maxCoeff().cwiseMax(st.first_max_.col(h));
          scores.array().colwise() -= row_max.array();
          scores.array() = scores.array().exp();
          row_scale = (st.first_max_.col(h) - row_max).array().exp().matrix();
          row_sum = scores.rowwise().sum() + row_scale.cwiseProduct(st.first_sum_.col(h));
          auto out = attention.block(w * n, h * dh_x, n, dh_x);
          out.noalias() = scores * st.word_values_.block(w * e, h * dh_x, e, dh_x);
          out += row_scale.asDiagonal() * st.first_weighted_values_.middleCols(h * dh_x, dh_x);
          out.array().colwise() /= row_sum.array();
        }
      }
      LinearRows(attention, x.out_proj, z);
      for (int w = 0; w < num_words; ++w) z.middleRows(w * n, n) += wt.latents;
    } else {
      auto normed = st.normed_.topRows(rows);
      auto queries = st.queries_.topRows(rows).leftCols(c.cross_inner());
      LayerNormRows(z, x.norm_latents, eps, normed);
      LinearRows(normed, x.q_proj, queries);
      queries *= scale_x;
      const auto& sk = st.sentence_keys_[static_cast<size_t>(l)];
      const auto& sv = st.sentence_values_[static_cast<size_t>(l)];
      GESTURE_OMP_PARALLEL_FOR
      for (int w = 0; w < num_words; ++w) {
        const int tid = ThreadIndex();
        auto scores = st.scores_[static_cast<size_t>(tid)].leftCols(s + e);
        for (int h = 0; h < heads_x; ++h) {
          auto q = queries.block(w * n, h * dh_x, n, dh_x);
          scores.leftCols(s).noalias() = q * sk.middleCols(h * dh_x, dh_x).transpose();
          scores.rightCols(e).noalias() = q * st.word_keys_.block(w * e, h * dh_x, e, dh_x).transpose();
          SoftmaxRowsInPlace(scores, st.row_max_[static_cast<size_t>(tid)], st.row_sum_[static_cast<size_t>(tid)]);
          auto out = attention.block(w * n, h * dh_x, n, dh_x);
          out.noalias() = scores.leftCols(s) * sv.middleCols(h * dh_x, dh_x);
          out.noalias() += scores.rightCols(e) * st.word_values_.block(w * e, h * dh_x, e, dh_x);
        }
      }
      z.noalias() += attention * x.out_proj.weight.transpose();
      z.rowwise() += x.out_proj.bias;
    }
    FeedForward(layer.cross_ffn, eps, rows, st.latents_, st.normed_, st.hidden_);

    for (const auto& block : layer.self_blocks) {
      auto normed = st.normed_.topRows(rows);
      auto queries = st.queries_.topRows(rows).leftCols(d);
      auto keys = st.keys_.topRows(rows);
      auto values = st.values_.topRows(rows);
      auto attention_s = st.attention_.topRows(rows).leftCols(d);
      LayerNormRows(z, block.attn.norm, eps, normed);
      LinearRows(normed, block.attn.q_proj, queries);
      queries *= scale_s;
      LinearRows(normed, block.attn.k_proj, keys);
      LinearRows(normed, block.attn.v_proj, values);
      GESTURE_OMP_PARALLEL_FOR
      for (int w = 0; w < num_words; ++w) {
        const int tid = ThreadIndex();
        auto scores = st.scores_[static_cast<size_t>(tid)].leftCols(n);
        for (int h = 0; h < heads_s; ++h) {
          scores.noalias() = queries.block(w * n, h * dh_s, n, dh_s) * keys.block(w * n, h * dh_s, n, dh_s).transpose();
          SoftmaxRowsInPlace(scores, st.row_max_[static_cast<size_t>(tid)], st.row_sum_[static_cast<size_t>(tid)]);
          attention_s.block(w * n, h * dh_s, n, dh_s).noalias() = scores * values.block(w * n, h * dh_s, n, dh_s);
        }
      }
      z.noalias() += attention_s * block.attn.out_proj.weight.transpose();
      z.rowwise() += block.attn.out_proj.bias;
      FeedForward(block.ffn, eps, rows, st.latents_, st.normed_, st.hidden_);
    }
  }

  auto normed = st.normed_.topRows(rows);
  LayerNormRows(z, wt.final_norm, eps, normed);
  for (int w = 0; w < num_words; ++w) st.pooled_.row(w) = normed.middleRows(w * n, n).colwise().mean();
  for (int w = 0; w < num_words; ++w) {
    const float p = st.pooled_.row(w).dot(wt.placement_head.weight.row(0)) + wt.placement_head.bias(0);
    const float i = st.pooled_.row(w).dot(wt.intensity_head.weight.row(0)) + wt.intensity_head.bias(0);
    placement_probability[static_cast<size_t>(w)] = 1.0f / (1.0f + std::exp(-p));
    intensity[static_cast<size_t>(w)] = 1.0f / (1.0f + std::exp(-i));
  }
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
  const double shared = c.depth * 2.0 * 2.0 * s * tokens * inner + 2.0 * 2.0 * n * s * inner;
  const double first = 2.0 * 2.0 * e * tokens * inner + 2.0 * 2.0 * n * e * inner + 2.0 * n * inner * d;
  const double later = 2.0 * 2.0 * e * tokens * inner + 2.0 * n * d * inner + 2.0 * 2.0 * n * m * inner + 2.0 * n * inner * d;
  out.executed = shared / w + first + (c.depth - 1) * later + c.depth * (ffn + blocks * self_block) + 2.0 * 2.0 * d;
  return out;
}

}  // namespace gesture::predictor
