// PerceiverModel: the shape check, the position features, the first layer folded through its projections and
// LayerNorm, and every Linear weight packed for the gemm kernel (work done once per model, not per call).
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "predictor/perceiver.h"
#include "predictor/perceiver_kernels.h"

namespace gesture::predictor {
namespace {

template <typename In, typename Out>
void LinearRows(const In& x, const LinearWeights& l, Out&& out) {
  out.noalias() = x * l.weight.transpose();
  out.rowwise() += l.bias;
}

void CheckShape(const std::string& name, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols)
    throw Error("model.shape",
                name + " is [" + std::to_string(rows) + ", " + std::to_string(cols) + "], expected [" +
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
  ForEachTensor(expected, config_,
                [&](const std::string& n, const std::vector<int64_t>& s, float*) { want.emplace_back(n, s); });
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
  detail::LayerNormRows(weights_.latents, x.norm_latents, static_cast<float>(config_.layer_norm_eps), normed);
  first_queries_.resize(config_.num_latents, config_.cross_inner());
  LinearRows(normed, x.q_proj, first_queries_);
  first_queries_ *= 1.0f / std::sqrt(static_cast<float>(config_.cross_head_dim));
  Matrix first_hidden_tokens;  // packed below
  if (config_.cross_heads == 1) {
    first_query_keys_ = first_queries_ * x.k_proj.weight;                   // [N x C]
    first_query_bias_ = first_queries_ * x.k_proj.bias.transpose();         // [N]
    first_value_out_ = x.out_proj.weight * x.v_proj.weight;                 // [d x C]
    first_value_out_bias_ = x.v_proj.bias * x.out_proj.weight.transpose();  // [d]
    first_latents_out_ = weights_.latents;                                  // z0' = z0 + b_o + W_o b_v
    first_latents_out_.rowwise() += x.out_proj.bias + first_value_out_bias_;
    // The first FFN's fc1 through its LayerNorm (header), in double: G = W1 diag(gamma); rows of z0' centred;
    // columns of W_o W_v centred over the d features.
    using MatrixD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const auto& f = weights_.layers[0].cross_ffn;
    const MatrixD g = f.fc1.weight.cast<double>() * f.norm.weight.cast<double>().asDiagonal();  // [f x d]
    MatrixD z0 = first_latents_out_.cast<double>();
    z0.colwise() -= z0.rowwise().mean();
    first_hidden_latents_ = (z0 * g.transpose()).cast<float>();  // [N x f]
    MatrixD value_out = first_value_out_.cast<double>();
    value_out.rowwise() -= value_out.colwise().mean();
    first_hidden_tokens = (g * value_out).cast<float>();  // [f x C]
    first_hidden_bias_ =
        (f.norm.bias.cast<double>() * f.fc1.weight.cast<double>().transpose() + f.fc1.bias.cast<double>())
            .cast<float>();
  }
  auto pack = [](const Matrix& w) {
    return gemm::PackedWeights(w.data(), static_cast<int>(w.rows()), static_cast<int>(w.cols()),
                               static_cast<int>(w.cols()));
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
      p.self_blocks.push_back({pack(block.attn.q_proj.weight * query_scale),
                               block.attn.q_proj.bias * query_scale,
                               pack(block.attn.k_proj.weight),
                               pack(block.attn.v_proj.weight),
                               pack(block.attn.out_proj.weight),
                               {pack(block.ffn.fc1.weight), pack(block.ffn.fc2.weight)}});
  }
  if (folded) {
    packed_.first_value_out = pack(first_value_out_);
    packed_.first_hidden_tokens = pack(first_hidden_tokens);
  }
}

}  // namespace gesture::predictor
