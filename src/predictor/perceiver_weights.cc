// The weight tensors: allocation with the config's shapes, the float count, the named-tensor walk, random init.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"
#include "predictor/perceiver.h"

namespace gesture::predictor {
namespace {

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

}  // namespace gesture::predictor
