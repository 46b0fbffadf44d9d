#include "train/torch_model.h"

#include <cmath>
#include <algorithm>
#include <cstring>

namespace gesture::train {

TorchPerceiver::TorchPerceiver(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& init,
                               torch::Device device)
    : arch_(arch), device_(device) {
  predictor::PerceiverWeights copy = init;
  predictor::ForEachTensor(copy, arch_, [&](const std::string& name, const std::vector<int64_t>& shape, float* data) {
    auto t = torch::from_blob(data, shape, torch::kFloat32).clone().to(device_);
    t.set_requires_grad(true);
    names_.push_back(name);
    parameters_.push_back(t);
    by_name_[name] = t;
  });
  // the engine's own position features, so both sides use bit-identical numbers
  const predictor::PerceiverModel model(arch_, init);
  const auto& pf = model.position_features();
  positions_ =
      torch::from_blob(const_cast<float*>(pf.data()), {pf.rows(), pf.cols()}, torch::kFloat32).clone().to(device_);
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

torch::Tensor TorchPerceiver::SelfBlocks(torch::Tensor z, int l) const {
  const std::string p = "layers." + std::to_string(l) + ".";
  for (int s = 0; s < arch_.self_blocks_per_depth; ++s) {
    const std::string q_name = p + "self_blocks." + std::to_string(s) + ".";
    auto h = LayerNorm(z, q_name + "attn.norm");
    auto a = Attention(Linear(h, q_name + "attn.q_proj"), Linear(h, q_name + "attn.k_proj"),
                       Linear(h, q_name + "attn.v_proj"), arch_.self_heads);
    z = z + Linear(a, q_name + "attn.out_proj");
    z = z + Ffn(z, q_name + "ffn");
  }
  return z;
}

std::pair<torch::Tensor, torch::Tensor> TorchPerceiver::Heads(const torch::Tensor& z) const {
  auto pooled = LayerNorm(z, "final_norm").mean(1);  // [B x d]
  return {Linear(pooled, "placement_head").squeeze(-1), Linear(pooled, "intensity_head").squeeze(-1)};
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
    z = SelfBlocks(z, l);
  }
  return Heads(z);
}

namespace {

// Heads of [B x T x I] as [B x h x T x dh].
torch::Tensor SplitHeads(const torch::Tensor& t, int64_t heads) {
  return t.view({t.size(0), t.size(1), heads, t.size(2) / heads}).transpose(1, 2);
}

// The first layer's cross-attention with queries shared by every word (they come from the latents only): the
// sentence tokens' part (scores, row max, exp-sum, exp-weighted values) once per sentence, the word tokens' part
// per word, merged per word as softmax over the union: out = (V_s e^{m_s - m} + V_w e^{m_w - m}) /
// (L_s e^{m_s - m} + L_w e^{m_w - m}), m = max(m_s, m_w). The maxima are constants for the gradient (the result
// does not depend on them). q [N x I]; ks, vs [S x sd x I]; kw, vw [W x wd x I] -> [W x N x I].
torch::Tensor SharedQueryAttention(const torch::Tensor& q, const torch::Tensor& ks, const torch::Tensor& vs,
                                   const torch::Tensor& kw, const torch::Tensor& vw, const torch::Tensor& sentence_of,
                                   int64_t heads) {
  const int64_t n = q.size(0), inner = q.size(1), dh = inner / heads, w = kw.size(0);
  auto qh = (q / std::sqrt(static_cast<double>(dh))).view({n, heads, dh}).transpose(0, 1).unsqueeze(0);  // [1 h N dh]
  auto part = [&](const torch::Tensor& k, const torch::Tensor& v) {
    auto scores = torch::matmul(qh, SplitHeads(k, heads).transpose(-2, -1));  // [B h N T]
    auto max = std::get<0>(scores.max(-1, true)).detach();
    auto e = torch::exp(scores - max);
    return std::make_tuple(max, e.sum(-1, true), torch::matmul(e, SplitHeads(v, heads)));  // [B h N 1|1|dh]
  };
  auto [ms, ls, vs_sum] = part(ks, vs);
  auto [mw, lw, vw_sum] = part(kw, vw);
  ms = ms.index_select(0, sentence_of);
  ls = ls.index_select(0, sentence_of);
  vs_sum = vs_sum.index_select(0, sentence_of);
  auto m = torch::maximum(ms, mw);
  auto a = torch::exp(ms - m), b = torch::exp(mw - m);
  auto out = (vs_sum * a + vw_sum * b) / (ls * a + lw * b);  // [W h N dh]
  return out.transpose(1, 2).reshape({w, n, inner});
}

}  // namespace

std::pair<torch::Tensor, torch::Tensor> TorchPerceiver::ForwardSentences(const torch::Tensor& sentences,
                                                                         const torch::Tensor& words,
                                                                         const torch::Tensor& sentence_of) const {
  const int64_t s = sentences.size(0), w = words.size(0), sd = arch_.sentence_dim, wd = arch_.word_dim,
                c = positions_.size(1);
  auto sentence_tokens =
      torch::cat({sentences.unsqueeze(-1), positions_.narrow(0, 0, sd).unsqueeze(0).expand({s, sd, c})}, -1);
  auto word_tokens = torch::cat({words.unsqueeze(-1), positions_.narrow(0, sd, wd).unsqueeze(0).expand({w, wd, c})}, -1);
  torch::Tensor z;
  for (int l = 0; l < arch_.depth; ++l) {
    const std::string p = "layers." + std::to_string(l) + ".";
    const std::string x = p + "cross_attn.";
    auto sn = LayerNorm(sentence_tokens, x + "norm_inputs");
    auto wn = LayerNorm(word_tokens, x + "norm_inputs");
    auto ks = Linear(sn, x + "k_proj"), vs = Linear(sn, x + "v_proj");  // once per sentence
    auto kw = Linear(wn, x + "k_proj"), vw = Linear(wn, x + "v_proj");
    if (l == 0) {
      auto q = Linear(LayerNorm(P("latents"), x + "norm_latents"), x + "q_proj");  // [N x I], once
      auto attn = SharedQueryAttention(q, ks, vs, kw, vw, sentence_of, arch_.cross_heads);
      z = P("latents").unsqueeze(0) + Linear(attn, x + "out_proj");
    } else {
      auto q = Linear(LayerNorm(z, x + "norm_latents"), x + "q_proj");
      auto k = torch::cat({ks.index_select(0, sentence_of), kw}, 1);
      auto v = torch::cat({vs.index_select(0, sentence_of), vw}, 1);
      z = z + Linear(Attention(q, k, v, arch_.cross_heads), x + "out_proj");
    }
    z = z + Ffn(z, p + "cross_ffn");
    z = SelfBlocks(z, l);
  }
  return Heads(z);
}

predictor::PerceiverWeights TorchPerceiver::ExportWeights() const {
  predictor::PerceiverWeights out = predictor::AllocateWeights(arch_);
  predictor::ForEachTensor(out, arch_, [&](const std::string& name, const std::vector<int64_t>& shape, float* data) {
    const auto t = by_name_.at(name).detach().to(torch::kCPU).contiguous();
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

predictor::PerceiverWeights TrainingInitialWeights(const predictor::ArchitectureConfig& arch, uint64_t seed,
                                                   const TrainingInit& init) {
  predictor::PerceiverWeights w = predictor::RandomWeights(arch, seed);
  if (init.value_gain > 0.0 && init.value_gain != 1.0)
    for (auto& layer : w.layers) layer.cross_attn.v_proj.weight.col(0) *= static_cast<float>(init.value_gain);
  if (init.attention_logit <= 0.0) return w;
  torch::NoGradGuard no_grad;
  auto matrix = [](const predictor::Matrix& x) {
    return torch::from_blob(const_cast<float*>(x.data()), {x.rows(), x.cols()}, torch::kFloat32).clone();
  };
  auto row = [](const predictor::RowVector& v) {
    return torch::from_blob(const_cast<float*>(v.data()), {v.cols()}, torch::kFloat32).clone();
  };
  auto& x = w.layers[0].cross_attn;
  const int64_t m = arch.input_tokens(), c = arch.token_dim(), heads = arch.cross_heads, dh = arch.cross_head_dim,
                n = arch.num_latents, d = arch.latent_dim;
  // keys of the M positions with input number 0, centred over positions (a common part cancels in the softmax)
  const predictor::PerceiverModel model(arch, w);
  auto tokens = torch::cat({torch::zeros({m, 1}), matrix(model.position_features())}, 1);
  auto normed = torch::layer_norm(tokens, {c}, row(x.norm_inputs.weight), row(x.norm_inputs.bias), arch.layer_norm_eps);
  auto keys = torch::linear(normed, matrix(x.k_proj.weight), row(x.k_proj.bias));
  keys = keys - keys.mean(0, true);
  // wanted queries: head h of latent n scores its position's key at attention_logit (after 1/sqrt(dh))
  auto target = torch::zeros({n, heads * dh});
  // slots j = n heads + h: the first word_slots spread over the word positions, the rest over the sentence's
  const int64_t slots = n * heads, sd = arch.sentence_dim, wd = arch.word_dim;
  const int64_t word_slots = std::clamp<int64_t>(std::llround(init.word_share * static_cast<double>(slots)), 0, slots);
  auto spread = [](int64_t i, int64_t count, int64_t first, int64_t size) {
    return count <= 1 ? first : first + std::llround(static_cast<double>(i) * (size - 1) / static_cast<double>(count - 1));
  };
  for (int64_t j = 0; j < slots; ++j) {
    const int64_t t = j < word_slots ? spread(j, word_slots, sd, wd) : spread(j - word_slots, slots - word_slots, 0, sd);
    auto key = keys[t].narrow(0, (j % heads) * dh, dh);
    const double norm2 = key.pow(2).sum().item<double>();
    if (norm2 > 0.0)
      target[j / heads].narrow(0, (j % heads) * dh, dh).copy_(key * (init.attention_logit * std::sqrt(double(dh)) / norm2));
  }
  auto latents = torch::layer_norm(matrix(w.latents), {d}, row(x.norm_latents.weight), row(x.norm_latents.bias),
                                   arch.layer_norm_eps);                                    // [N x d]
  auto wq = torch::matmul(torch::linalg::pinv(latents, 1e-6, false), target).t().contiguous();  // [I x d]
  std::memcpy(x.q_proj.weight.data(), wq.data_ptr<float>(), static_cast<size_t>(wq.numel()) * sizeof(float));
  x.q_proj.bias.setZero();
  return w;
}

}  // namespace gesture::train
