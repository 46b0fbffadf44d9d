// The Perceiver predictor as libtorch tensors: the same math as predictor/perceiver.h, batched over words.
// Internal to gesture_train (torch_*.cc only include it). Parameters are kept under their state_dict names, so
// import from and export to predictor::PerceiverWeights is a copy per tensor in ForEachTensor order.
//
// Two forwards of the same function:
//   Forward(inputs [B x M])                       rows p_n = (h_s, e_n), every word on its own (tests, bench);
//   ForwardSentences(h_s [S x sd], e_n [W x wd], sentence_of [W])
//                                                 words grouped by sentence, as inference runs them: the sentence
//                                                 tokens' keys/values once per sentence, and in the first layer
//                                                 (whose queries come from the latents alone) the whole sentence
//                                                 part of the attention once per sentence, merged per word with
//                                                 the online-softmax rule (exact: the result is the softmax over
//                                                 all M tokens; the training path, docs/training.md#throughput).
//
// Kernels (CPU, float): with oneDNN (GESTURE_HAVE_DNNL) every linear layer and every per-head attention product is
// a dnnl_sgemm with a hand-written backward (the heads read in place from the heads-concatenated [B x T x I]
// tensors, no transposing copies); the softmax, LayerNorm, GELU and the rest are libtorch's ops and autograd.
// UseReferenceOps(true) switches to libtorch's linear/matmul (the test compares the gradients of both).
#pragma once

#include <torch/torch.h>

#include <string>
#include <unordered_map>
#include <vector>

#include "predictor/perceiver.h"
#include "train/trainer.h"  // TrainingInitialWeights

namespace gesture::train {

class TorchPerceiver {
 public:
  TorchPerceiver(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& init,
                 torch::Device device = torch::kCPU);

  // inputs [B x M] -> (placement logits [B], intensity logits [B]).
  std::pair<torch::Tensor, torch::Tensor> Forward(const torch::Tensor& inputs) const;
  // sentences [S x sentence_dim], words [W x word_dim], sentence_of [W] (int64 row of `sentences` of each word)
  // -> (placement logits [W], intensity logits [W]); equal to Forward on the rows (h_s, e_n).
  std::pair<torch::Tensor, torch::Tensor> ForwardSentences(const torch::Tensor& sentences, const torch::Tensor& words,
                                                           const torch::Tensor& sentence_of) const;

  // true: libtorch's own linear/matmul for every product (the reference the oneDNN kernels are tested against);
  // false (default): the oneDNN kernels where the build has them (GESTURE_HAVE_DNNL) and the tensors are CPU float.
  void UseReferenceOps(bool reference) { reference_ops_ = reference; }
  static bool HasDnnlKernels();

  std::vector<torch::Tensor> parameters() const { return parameters_; }
  torch::Device device() const { return device_; }
  predictor::PerceiverWeights ExportWeights() const;
  // Copies of every parameter (for keeping the best epoch) and restoring them.
  std::vector<torch::Tensor> Snapshot() const;
  void Restore(const std::vector<torch::Tensor>& snapshot);

 private:
  const torch::Tensor& P(const std::string& name) const { return by_name_.at(name); }
  torch::Tensor LayerNorm(const torch::Tensor& x, const std::string& name) const;
  torch::Tensor Linear(const torch::Tensor& x, const std::string& name) const;
  torch::Tensor Ffn(const torch::Tensor& z, const std::string& name) const;
  torch::Tensor Attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v, int heads) const;
  // z += SelfAttn(LN(z)) + FFN blocks of layer `l`, then the heads.
  torch::Tensor SelfBlocks(torch::Tensor z, int l) const;
  std::pair<torch::Tensor, torch::Tensor> Heads(const torch::Tensor& z) const;

  predictor::ArchitectureConfig arch_;
  torch::Device device_;
  torch::Tensor positions_;  // [M x (2K+1)] constant
  std::vector<std::string> names_;
  std::vector<torch::Tensor> parameters_;
  std::unordered_map<std::string, torch::Tensor> by_name_;
  bool reference_ops_ = false;
};

// A copy of a row-major predictor matrix as a [rows x cols] float tensor.
torch::Tensor TensorFromMatrix(const predictor::Matrix& m);
// sigmoid(placement), sigmoid(intensity) of a forward's logits as rows [B x 2], the engine's output layout.
predictor::Matrix ProbabilityRows(const std::pair<torch::Tensor, torch::Tensor>& logits);

}  // namespace gesture::train
