// ReferenceForward: the network's math word by word, nothing cached, merged or folded (what Forward is tested
// against, and the trainer's cross-check).
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "predictor/perceiver.h"

namespace gesture::predictor {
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
    throw Error("predictor.input",
                "reference inputs have " + std::to_string(inputs.cols()) + " columns, expected " + std::to_string(m));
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

}  // namespace gesture::predictor
