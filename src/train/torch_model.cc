#include "train/torch_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#ifdef GESTURE_HAVE_DNNL
#include <oneapi/dnnl/dnnl.h>
#endif

namespace gesture::train {
namespace {

#ifdef GESTURE_HAVE_DNNL
// Row-major C [m x n] = op(A) op(B) (+ C when accumulate), through oneDNN's sgemm (its AVX-512 kernels; libtorch's
// matmul goes through OpenBLAS, which runs its Haswell AVX2 kernels on this machine's Zen 5: about half the rate,
// docs/training.md#throughput). dnnl_sgemm is deterministic for a given thread count (OpenMP, at::set_num_threads).
void Sgemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, const float* a, int64_t lda, const float* b,
           int64_t ldb, float* c, int64_t ldc, bool accumulate, float alpha = 1.0f) {
  const dnnl_status_t status = dnnl_sgemm(trans_a ? 'T' : 'N', trans_b ? 'T' : 'N', m, n, k, alpha, a, lda, b, ldb,
                                          accumulate ? 1.0f : 0.0f, c, ldc);
  TORCH_CHECK(status == dnnl_success, "dnnl_sgemm failed with status ", static_cast<int>(status));
}

// y = x W^T + b over the last dimension of x, with its backward, on oneDNN's sgemm.
struct DnnlLinear : torch::autograd::Function<DnnlLinear> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& w,
                               const torch::Tensor& b) {
    const auto xc = x.contiguous(), wc = w.contiguous();
    const int64_t in = wc.size(1), out = wc.size(0), rows = xc.numel() / in;
    auto sizes = xc.sizes().vec();
    sizes.back() = out;
    auto y = b.expand(sizes).contiguous();  // the bias in every row, then y += x W^T
    Sgemm(false, true, rows, out, in, xc.data_ptr<float>(), in, wc.data_ptr<float>(), in, y.data_ptr<float>(), out,
          true);
    ctx->save_for_backward({xc, wc});
    return y;
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto& x = saved[0];
    const auto& w = saved[1];
    const auto dy = grads[0].contiguous();
    const int64_t in = w.size(1), out = w.size(0), rows = x.numel() / in;
    torch::Tensor dx, dw, db;
    if (ctx->needs_input_grad(0)) {
      dx = torch::empty_like(x);
      Sgemm(false, false, rows, in, out, dy.data_ptr<float>(), out, w.data_ptr<float>(), in, dx.data_ptr<float>(), in,
            false);
    }
    if (ctx->needs_input_grad(1)) {
      dw = torch::empty_like(w);
      Sgemm(true, false, out, in, rows, dy.data_ptr<float>(), out, x.data_ptr<float>(), in, dw.data_ptr<float>(), in,
            false);
    }
    if (ctx->needs_input_grad(2)) db = dy.view({rows, out}).sum(0);
    return {dx, dw, db};
  }
};

// The heads' matrices without transposing copies: head h of a [B x T x I] tensor (heads concatenated in I) is
// the [T x dh] matrix at column h dh with leading dimension I. One small sgemm per (batch, head), spread over
// the threads (each one runs single-threaded inside the parallel region); every output block is written by one
// call, so the result does not depend on the thread count.
template <typename F>
void ForEachBatchHead(int64_t batches, int64_t heads, const F& f) {
  at::parallel_for(0, batches * heads, 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) f(i / heads, i % heads);
  });
}

// scores [B x h x N x T] = scale Q_h K_h^T; q [B|1 x N x I] (batch 1: the same queries for every batch), k [B x T x I].
struct HeadScoresFn : torch::autograd::Function<HeadScoresFn> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& q_in,
                               const torch::Tensor& k_in, int64_t heads, double scale) {
    const auto q = q_in.contiguous(), k = k_in.contiguous();
    const int64_t b = k.size(0), n = q.size(1), t = k.size(1), inner = q.size(2), dh = inner / heads;
    const bool shared = q.size(0) == 1 && b != 1;
    auto s = torch::empty({b, heads, n, t}, q.options());
    const float *qp = q.data_ptr<float>(), *kp = k.data_ptr<float>();
    float* sp = s.data_ptr<float>();
    ForEachBatchHead(b, heads, [&](int64_t i, int64_t h) {
      Sgemm(false, true, n, t, dh, qp + (shared ? 0 : i) * n * inner + h * dh, inner, kp + i * t * inner + h * dh,
            inner, sp + (i * heads + h) * n * t, t, false, static_cast<float>(scale));
    });
    ctx->save_for_backward({q, k});
    ctx->saved_data["heads"] = heads;
    ctx->saved_data["scale"] = scale;
    return s;
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto &q = saved[0], &k = saved[1];
    const int64_t heads = ctx->saved_data["heads"].toInt();
    const float scale = static_cast<float>(ctx->saved_data["scale"].toDouble());
    const auto ds = grads[0].contiguous();
    const int64_t b = k.size(0), n = q.size(1), t = k.size(1), inner = q.size(2), dh = inner / heads;
    const bool shared = q.size(0) == 1 && b != 1;
    const float *qp = q.data_ptr<float>(), *kp = k.data_ptr<float>(), *dsp = ds.data_ptr<float>();
    torch::Tensor dq, dk;
    if (ctx->needs_input_grad(0)) {  // dQ_h = scale dS K_h (summed over the batch when shared)
      dq = torch::empty_like(q);
      float* dqp = dq.data_ptr<float>();
      if (shared) {
        for (int64_t h = 0; h < heads; ++h)
          for (int64_t i = 0; i < b; ++i)
            Sgemm(false, false, n, dh, t, dsp + (i * heads + h) * n * t, t, kp + i * t * inner + h * dh, inner,
                  dqp + h * dh, inner, i > 0, scale);
      } else {
        ForEachBatchHead(b, heads, [&](int64_t i, int64_t h) {
          Sgemm(false, false, n, dh, t, dsp + (i * heads + h) * n * t, t, kp + i * t * inner + h * dh, inner,
                dqp + i * n * inner + h * dh, inner, false, scale);
        });
      }
    }
    if (ctx->needs_input_grad(1)) {  // dK_h = scale dS^T Q_h
      dk = torch::empty_like(k);
      float* dkp = dk.data_ptr<float>();
      ForEachBatchHead(b, heads, [&](int64_t i, int64_t h) {
        Sgemm(true, false, t, dh, n, dsp + (i * heads + h) * n * t, t, qp + (shared ? 0 : i) * n * inner + h * dh,
              inner, dkp + i * t * inner + h * dh, inner, false, scale);
      });
    }
    return {dq, dk, torch::Tensor(), torch::Tensor()};
  }
};

// out [B x N x I] (heads concatenated) = P_h V_h; p [B x h x N x T], v [B x T x I].
struct HeadWeightedSumFn : torch::autograd::Function<HeadWeightedSumFn> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& p_in,
                               const torch::Tensor& v_in) {
    const auto p = p_in.contiguous(), v = v_in.contiguous();
    const int64_t b = p.size(0), heads = p.size(1), n = p.size(2), t = p.size(3), inner = v.size(2), dh = inner / heads;
    auto out = torch::empty({b, n, inner}, v.options());
    const float *pp = p.data_ptr<float>(), *vp = v.data_ptr<float>();
    float* op = out.data_ptr<float>();
    ForEachBatchHead(b, heads, [&](int64_t i, int64_t h) {
      Sgemm(false, false, n, dh, t, pp + (i * heads + h) * n * t, t, vp + i * t * inner + h * dh, inner,
            op + i * n * inner + h * dh, inner, false);
    });
    ctx->save_for_backward({p, v});
    return out;
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto &p = saved[0], &v = saved[1];
    const auto dout = grads[0].contiguous();
    const int64_t b = p.size(0), heads = p.size(1), n = p.size(2), t = p.size(3), inner = v.size(2), dh = inner / heads;
    const float *pp = p.data_ptr<float>(), *vp = v.data_ptr<float>(), *dop = dout.data_ptr<float>();
    torch::Tensor dp, dv;
    if (ctx->needs_input_grad(0)) {  // dP_h = dO_h V_h^T
      dp = torch::empty_like(p);
      float* dpp = dp.data_ptr<float>();
      ForEachBatchHead(b, heads, [&](int64_t i, int64_t h) {
        Sgemm(false, true, n, t, dh, dop + i * n * inner + h * dh, inner, vp + i * t * inner + h * dh, inner,
              dpp + (i * heads + h) * n * t, t, false);
      });
    }
    if (ctx->needs_input_grad(1)) {  // dV_h = P_h^T dO_h
      dv = torch::empty_like(v);
      float* dvp = dv.data_ptr<float>();
      ForEachBatchHead(b, heads, [&](int64_t i, int64_t h) {
        Sgemm(true, false, t, dh, n, pp + (i * heads + h) * n * t, t, dop + i * n * inner + h * dh, inner,
              dvp + i * t * inner + h * dh, inner, false);
      });
    }
    return {dp, dv};
  }
};
#endif

// Heads of [B x T x I] as [B x h x T x dh].
torch::Tensor SplitHeads(const torch::Tensor& t, int64_t heads) {
  return t.view({t.size(0), t.size(1), heads, t.size(2) / heads}).transpose(1, 2);
}

// scale Q_h K_h^T per head: q [B|1 x N x I], k [B x T x I] -> [B x h x N x T].
torch::Tensor HeadScores(const torch::Tensor& q, const torch::Tensor& k, int64_t heads, double scale, bool reference) {
#ifdef GESTURE_HAVE_DNNL
  if (!reference && q.device().is_cpu() && q.scalar_type() == torch::kFloat32)
    return HeadScoresFn::apply(q, k, heads, scale);
#else
  (void)reference;
#endif
  return torch::matmul(SplitHeads(q, heads), SplitHeads(k, heads).transpose(-2, -1)) * scale;
}

// P_h V_h per head, heads concatenated: p [B x h x N x T], v [B x T x I] -> [B x N x I].
torch::Tensor HeadWeightedSum(const torch::Tensor& p, const torch::Tensor& v, bool reference) {
#ifdef GESTURE_HAVE_DNNL
  if (!reference && p.device().is_cpu() && p.scalar_type() == torch::kFloat32) return HeadWeightedSumFn::apply(p, v);
#else
  (void)reference;
#endif
  const int64_t b = p.size(0), n = p.size(2);
  return torch::matmul(p, SplitHeads(v, p.size(1))).transpose(1, 2).reshape({b, n, v.size(2)});
}

}  // namespace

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
  positions_ = TensorFromMatrix(model.position_features()).to(device_);
}

bool TorchPerceiver::HasDnnlKernels() {
#ifdef GESTURE_HAVE_DNNL
  return true;
#else
  return false;
#endif
}

torch::Tensor TorchPerceiver::LayerNorm(const torch::Tensor& x, const std::string& name) const {
  return torch::layer_norm(x, {x.size(-1)}, P(name + ".weight"), P(name + ".bias"), arch_.layer_norm_eps);
}

torch::Tensor TorchPerceiver::Linear(const torch::Tensor& x, const std::string& name) const {
  const auto& w = P(name + ".weight");
  const auto& b = P(name + ".bias");
#ifdef GESTURE_HAVE_DNNL
  if (!reference_ops_ && x.device().is_cpu() && x.scalar_type() == torch::kFloat32 && x.numel() > 0)
    return DnnlLinear::apply(x, w, b);
#endif
  return torch::linear(x, w, b);
}

torch::Tensor TorchPerceiver::Ffn(const torch::Tensor& z, const std::string& name) const {
  return Linear(torch::gelu(Linear(LayerNorm(z, name + ".norm"), name + ".fc1")), name + ".fc2");
}

// softmax(Q_h K_h^T / sqrt(dh)) V_h per head, heads concatenated: q [B x N x I], k, v [B x T x I].
torch::Tensor TorchPerceiver::Attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                                        int heads) const {
  const int64_t dh = q.size(2) / heads;
  auto scores = HeadScores(q, k, heads, 1.0 / std::sqrt(static_cast<double>(dh)), reference_ops_);
  return HeadWeightedSum(torch::softmax(scores, -1), v, reference_ops_);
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

// The first layer's cross-attention with queries shared by every word (they come from the latents only): the
// sentence tokens' part (scores, row max, exp-sum, exp-weighted values) once per sentence, the word tokens' part
// per word, merged per word as softmax over the union: out = (V_s e^{m_s - m} + V_w e^{m_w - m}) /
// (L_s e^{m_s - m} + L_w e^{m_w - m}), m = max(m_s, m_w). The maxima are constants for the gradient (the result
// does not depend on them). q [N x I]; ks, vs [S x sd x I]; kw, vw [W x wd x I] -> [W x N x I]. The parts are kept
// as [B x N x h x ...], the layout of the heads-concatenated output, so the merge needs no transposing copy.
torch::Tensor SharedQueryAttention(const torch::Tensor& q, const torch::Tensor& ks, const torch::Tensor& vs,
                                   const torch::Tensor& kw, const torch::Tensor& vw, const torch::Tensor& sentence_of,
                                   int64_t heads, bool reference) {
  const int64_t n = q.size(0), inner = q.size(1), dh = inner / heads, w = kw.size(0);
  const auto q1 = q.unsqueeze(0);  // [1 N I]: the same queries for every sentence and word
  const double scale = 1.0 / std::sqrt(static_cast<double>(dh));
  // (max, exp-sum) as [B N h 1] and the exp-weighted values as [B N h dh]
  auto part = [&](const torch::Tensor& k, const torch::Tensor& v) {
    auto scores = HeadScores(q1, k, heads, scale, reference);  // [B h N T]
    auto max = std::get<0>(scores.max(-1, true)).detach();
    auto e = torch::exp(scores - max);
    const int64_t b = k.size(0);
    return std::make_tuple(max.transpose(1, 2), e.sum(-1, true).transpose(1, 2),
                           HeadWeightedSum(e, v, reference).view({b, n, heads, dh}));
  };
  auto [ms, ls, vs_sum] = part(ks, vs);
  auto [mw, lw, vw_sum] = part(kw, vw);
  ms = ms.index_select(0, sentence_of);
  ls = ls.index_select(0, sentence_of);
  vs_sum = vs_sum.index_select(0, sentence_of);
  auto m = torch::maximum(ms, mw);
  auto a = torch::exp(ms - m), b = torch::exp(mw - m);
  auto out = (vs_sum * a + vw_sum * b) / (ls * a + lw * b);  // [W N h dh]
  return out.reshape({w, n, inner});
}

}  // namespace

std::pair<torch::Tensor, torch::Tensor> TorchPerceiver::ForwardSentences(const torch::Tensor& sentences,
                                                                         const torch::Tensor& words,
                                                                         const torch::Tensor& sentence_of) const {
  const int64_t s = sentences.size(0), w = words.size(0), sd = arch_.sentence_dim, wd = arch_.word_dim,
                c = positions_.size(1);
  auto sentence_tokens =
      torch::cat({sentences.unsqueeze(-1), positions_.narrow(0, 0, sd).unsqueeze(0).expand({s, sd, c})}, -1);
  auto word_tokens =
      torch::cat({words.unsqueeze(-1), positions_.narrow(0, sd, wd).unsqueeze(0).expand({w, wd, c})}, -1);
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
      auto attn = SharedQueryAttention(q, ks, vs, kw, vw, sentence_of, arch_.cross_heads, reference_ops_);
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

torch::Tensor TensorFromMatrix(const predictor::Matrix& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32).clone();
}

predictor::Matrix ProbabilityRows(const std::pair<torch::Tensor, torch::Tensor>& logits) {
  const torch::Tensor p = torch::sigmoid(logits.first).contiguous().cpu();
  const torch::Tensor q = torch::sigmoid(logits.second).contiguous().cpu();
  predictor::Matrix out(p.numel(), 2);
  for (Eigen::Index r = 0; r < out.rows(); ++r) {
    out(r, 0) = p.data_ptr<float>()[r];
    out(r, 1) = q.data_ptr<float>()[r];
  }
  return out;
}

predictor::PerceiverWeights TrainingInitialWeights(const predictor::ArchitectureConfig& arch, uint64_t seed,
                                                   const TrainingInit& init) {
  predictor::PerceiverWeights w = predictor::RandomWeights(arch, seed);
  if (init.value_gain > 0.0 && init.value_gain != 1.0)
    for (auto& layer : w.layers) layer.cross_attn.v_proj.weight.col(0) *= static_cast<float>(init.value_gain);
  if (init.attention_logit <= 0.0) return w;
  torch::NoGradGuard no_grad;
  auto row = [](const predictor::RowVector& v) {
    return torch::from_blob(const_cast<float*>(v.data()), {v.cols()}, torch::kFloat32).clone();
  };
  auto& x = w.layers[0].cross_attn;
  const int64_t m = arch.input_tokens(), c = arch.token_dim(), heads = arch.cross_heads, dh = arch.cross_head_dim,
                n = arch.num_latents, d = arch.latent_dim;
  // keys of the M positions with input number 0, centred over positions (a common part cancels in the softmax)
  const predictor::PerceiverModel model(arch, w);
  auto tokens = torch::cat({torch::zeros({m, 1}), TensorFromMatrix(model.position_features())}, 1);
  auto normed = torch::layer_norm(tokens, {c}, row(x.norm_inputs.weight), row(x.norm_inputs.bias), arch.layer_norm_eps);
  auto keys = torch::linear(normed, TensorFromMatrix(x.k_proj.weight), row(x.k_proj.bias));
  keys = keys - keys.mean(0, true);
  // wanted queries: head h of latent n scores its position's key at attention_logit (after 1/sqrt(dh))
  auto target = torch::zeros({n, heads * dh});
  // slots j = n heads + h: the first word_slots spread over the word positions, the rest over the sentence's
  const int64_t slots = n * heads, sd = arch.sentence_dim, wd = arch.word_dim;
  const int64_t word_slots = std::clamp<int64_t>(std::llround(init.word_share * static_cast<double>(slots)), 0, slots);
  auto spread = [](int64_t i, int64_t count, int64_t first, int64_t size) {
    return count <= 1 ? first
                      : first + std::llround(static_cast<double>(i) * (size - 1) / static_cast<double>(count - 1));
  };
  for (int64_t j = 0; j < slots; ++j) {
    const int64_t t = j < word_slots ? spread(j, word_slots, sd, wd)
                                     : spread(j - word_slots, slots - word_slots, 0, sd);
    auto key = keys[t].narrow(0, (j % heads) * dh, dh);
    const double norm2 = key.pow(2).sum().item<double>();
    if (norm2 > 0.0)
      target[j / heads]
          .narrow(0, (j % heads) * dh, dh)
          .copy_(key * (init.attention_logit * std::sqrt(double(dh)) / norm2));
  }
  auto latents = torch::layer_norm(TensorFromMatrix(w.latents), {d}, row(x.norm_latents.weight),
                                   row(x.norm_latents.bias),
                                   arch.layer_norm_eps);                                        // [N x d]
  auto wq = torch::matmul(torch::linalg::pinv(latents, 1e-6, false), target).t().contiguous();  // [I x d]
  std::memcpy(x.q_proj.weight.data(), wq.data_ptr<float>(), static_cast<size_t>(wq.numel()) * sizeof(float));
  x.q_proj.bias.setZero();
  return w;
}

}  // namespace gesture::train
