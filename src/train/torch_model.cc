#include "train/torch_model.h"

#include <cmath>

namespace gesture::train {

TorchPerceiver::TorchPerceiver(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& init)
    : arch_(arch) {
  predictor::PerceiverWeights copy = init;
  predictor::ForEachTensor(copy, arch_, [&](const std::string& name, const std::vector<int64_t>& shape, float* data) {
    auto t = torch::from_blob(data, shape, torch::kFloat32).clone();
    t.set_requires_grad(true);
    names_.push_back(name);
    parameters_.push_back(t);
    by_name_[name] = t;
  });
  // the engine's own position features, so both sides use bit-identical numbers
  const predictor::PerceiverModel model(arch_, init);
  const auto& pf = model.position_features();
  positions_ = torch::from_blob(const_cast<float*>(pf.data()), {pf.rows(), pf.cols()}, torch::kFloat32).clone();
}

torch::Tensor TorchPerceiver::LayerNorm(const torch::Tensor& x, const std::string& name) const {
  return torch::layer_norm(x, {x.size(-1)}, P(name + ".weight"), P(name + ".bias"), arch_.layer_norm_eps);
}

torch::Tensor TorchPerceiver::Linear(const torch::Tensor& x, const std::string& name) const {
  return torch::linear(x, P(name + ".weight"), P(name + ".bias"));
}

torch::Tensor TorchPerceiver::Ffn(const torch::Tensor& z, const std::string& name) const {
  return Linear(torch::gelu(Linear(LayerNorm(z, name + ".norm"), name + ".fc1")), name + ".fc2");
}

// softmax(Q_h K_h^T / sqrt(dh)) V_h per head, heads concatenated: q [B x N x I], k, v [B x T x I].
torch::Tensor TorchPerceiver::Attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                                        int heads) const {
  const int64_t b = q.size(0), n = q.size(1), t = k.size(1), inner = q.size(2), dh = inner / heads;
  auto qh = q.view({b, n, heads, dh}).transpose(1, 2);
  auto kh = k.view({b, t, heads, dh}).transpose(1, 2);
  auto vh = v.view({b, t, heads, dh}).transpose(1, 2);
  auto scores = torch::matmul(qh, kh.transpose(-2, -1)) / std::sqrt(static_cast<double>(dh));
  auto out = torch::matmul(torch::softmax(scores, -1), vh);  // [B x h x N x dh]
  return out.transpose(1, 2).reshape({b, n, inner});
}

std::pair<torch::Tensor, torch::Tensor> TorchPerceiver::Forward(const torch::Tensor& inputs) const {
  const int64_t b = inputs.size(0), m = inputs.size(1);
  auto tokens = torch::cat({inputs.unsqueeze(-1), positions_.unsqueeze(0).expand({b, m, positions_.size(1)})}, -1);
  auto z = P("latents").unsqueeze(0).expand({b, arch_.num_latents, arch_.latent_dim});
  for (int l = 0; l < arch_.depth; ++l) {
    const std::string p = "layers." + std::to_string(l) + ".";
    const std::string x = p + "cross_attn.";
    auto kv_in = LayerNorm(tokens, x + "norm_inputs");
    auto q = Linear(LayerNorm(z, x + "norm_latents"), x + "q_proj");
    auto attn = Attention(q, Linear(kv_in, x + "k_proj"), Linear(kv_in, x + "v_proj"), arch_.cross_heads);
    z = z + Linear(attn, x + "out_proj");
    z = z + Ffn(z, p + "cross_ffn");
    for (int s = 0; s < arch_.self_blocks_per_depth; ++s) {
      const std::string q_name = p + "self_blocks." + std::to_string(s) + ".";
      auto h = LayerNorm(z, q_name + "attn.norm");
      auto a = Attention(Linear(h, q_name + "attn.q_proj"), Linear(h, q_name + "attn.k_proj"),
                         Linear(h, q_name + "attn.v_proj"), arch_.self_heads);
      z = z + Linear(a, q_name + "attn.out_proj");
      z = z + Ffn(z, q_name + "ffn");
    }
  }
  auto pooled = LayerNorm(z, "final_norm").mean(1);  // [B x d]
  return {Linear(pooled, "placement_head").squeeze(-1), Linear(pooled, "intensity_head").squeeze(-1)};
}

predictor::PerceiverWeights TorchPerceiver::ExportWeights() const {
  predictor::PerceiverWeights out = predictor::AllocateWeights(arch_);
  predictor::ForEachTensor(out, arch_, [&](const std::string& name, const std::vector<int64_t>& shape, float* data) {
    const auto t = by_name_.at(name).detach().contiguous();
    int64_t count = 1;
    for (auto s : shape) count *= s;
    TORCH_CHECK(t.numel() == count, "shape mismatch for ", name);
    std::memcpy(data, t.data_ptr<float>(), static_cast<size_t>(count) * sizeof(float));
  });
  return out;
}

std::vector<torch::Tensor> TorchPerceiver::Snapshot() const {
  std::vector<torch::Tensor> out;
  for (const auto& p : parameters_) out.push_back(p.detach().clone());
  return out;
}

void TorchPerceiver::Restore(const std::vector<torch::Tensor>& snapshot) {
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < parameters_.size(); ++i) parameters_[i].copy_(snapshot[i]);
}

}  // namespace gesture::train
